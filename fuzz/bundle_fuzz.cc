// libFuzzer harness: ParseTagBundles on arbitrary bytes (fuzz/CMakeLists.txt).

#include "harness.h"
#include "vantage/io/bundle_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vantage::fuzz::Run(data, size, [](const std::string& text) {
    (void)vantage::ParseTagBundles(text, "fuzz.yaml");
  });
}
