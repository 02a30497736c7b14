// libFuzzer harness: the MCAP bag reader on arbitrary bytes (fuzz/CMakeLists.txt). The reader
// takes a path, so each input is written to a file of this process first; every message is read
// and decoded as a string.

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "harness.h"
#include "vantage/io/ros_messages.h"
#include "vantage/io/rosbag.h"

namespace {

// The file each input is written to, removed when the fuzzer exits.
struct InputFile {
  std::string path;
  InputFile() {
    const char* tmp = std::getenv("TMPDIR");
    path = std::string(tmp && *tmp ? tmp : "/tmp") + "/vantage_mcap_fuzz_" +
           std::to_string(::getpid()) + ".mcap";
  }
  ~InputFile() { std::remove(path.c_str()); }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const InputFile file;
  return vantage::fuzz::Run(data, size, [](const std::string& bytes) {
    std::ofstream(file.path, std::ios::binary | std::ios::trunc) << bytes;
    vantage::BagReader reader(file.path);
    while (auto message = reader.Next()) {
      try {
        (void)vantage::DecodeString(message->data, "fuzz");
      } catch (const vantage::InputError&) {
        // Not a string: fine, the container is what is fuzzed here.
      }
    }
  });
}
