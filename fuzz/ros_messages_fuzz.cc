// libFuzzer harness: the CDR decoders of every ROS message vantage reads on arbitrary bytes, and
// the conversions of what they decode (fuzz/CMakeLists.txt). CompressedImage's data is left to
// OpenCV's decoders, which are not vantage's to fuzz.

#include <vector>

#include "harness.h"
#include "vantage/io/ros_messages.h"

namespace {

template <typename F>
void Try(F&& f) {
  try {
    f();
  } catch (const vantage::InputError&) {
    // Bad input, reported as such.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vantage::fuzz::Run(data, size, [](const std::string& text) {
    const std::vector<std::uint8_t> cdr(text.begin(), text.end());
    Try([&] { (void)vantage::DecodeString(cdr, "fuzz"); });
    Try([&] { (void)vantage::DecodeHeader(cdr, "fuzz"); });
    Try([&] { (void)vantage::ImageToGrey(vantage::DecodeImage(cdr, "fuzz"), "fuzz"); });
    Try([&] { (void)vantage::DecodeCompressedImage(cdr, "fuzz"); });
    Try([&] {
      (void)vantage::CameraModelFromCameraInfo(vantage::DecodeCameraInfo(cdr, "fuzz"), "fuzz");
    });
    for (const char* type : {"nav_msgs/msg/Odometry", "geometry_msgs/msg/PoseStamped",
                             "geometry_msgs/msg/PoseWithCovarianceStamped",
                             "geometry_msgs/msg/TransformStamped", "tf2_msgs/msg/TFMessage"}) {
      Try([&] { (void)vantage::DecodeFramePoses(cdr, type, "fuzz"); });
    }
  });
}
