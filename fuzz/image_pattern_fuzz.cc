// libFuzzer harness: io::FormatImagePattern on arbitrary bytes (fuzz/CMakeLists.txt).

#include "harness.h"
#include "vantage/io/image_pattern.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vantage::fuzz::Run(data, size, [](const std::string& text) {
    (void)vantage::io::FormatImagePattern(vantage::io::ParseImagePattern(text, "INPUT"), 12345);
  });
}
