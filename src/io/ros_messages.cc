// The ROS 2 message types vantage reads, field by field in their .msg order (sensor_msgs,
// std_msgs, geometry_msgs, nav_msgs and tf2_msgs of ROS 2 Humble and later; these types have not
// changed since Foxy).

#include "vantage/io/ros_messages.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cdr.h"
#include "vantage/core/error.h"
#include "vantage/core/limits.h"

namespace vantage {
namespace {

using detail::CdrReader;

RosHeader ReadHeader(CdrReader& r) {
  RosHeader header;
  header.stamp.sec = r.I32("header.stamp.sec");
  header.stamp.nanosec = r.U32("header.stamp.nanosec");
  header.frame_id = r.String("header.frame_id");
  return header;
}

// Bytes per pixel of the encodings ImageToMat takes, 0 for any other.
int BytesPerPixel(const std::string& encoding) {
  if (encoding == "mono8") return 1;
  if (encoding == "mono16") return 2;
  if (encoding == "rgb8" || encoding == "bgr8") return 3;
  if (encoding == "rgba8" || encoding == "bgra8") return 4;
  return 0;
}

void CheckImageSize(std::uint64_t width, std::uint64_t height, const std::string& source) {
  VANTAGE_THROW_UNLESS(
      width >= 1 && height >= 1 && width <= kMaxImageSide && height <= kMaxImageSide,
      source << ": image is " << width << "x" << height << ", each side must be 1 to "
             << kMaxImageSide << " px (docs/limits.md)");
  VANTAGE_THROW_UNLESS(width * height <= static_cast<std::uint64_t>(kMaxImagePixels),
                       source << ": image is " << width << "x" << height << ", more than "
                              << kMaxImagePixels << " pixels (docs/limits.md)");
}

bool HostIsBigEndian() {
  const std::uint16_t one = 1;
  std::uint8_t first = 0;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

// 8-bit grey from what ImageToMat or cv::imdecode give: as `vantage footage` converts frames.
cv::Mat Grey(const cv::Mat& image) {
  cv::Mat eight = image;
  if (image.depth() == CV_16U) image.convertTo(eight, CV_8U, 1.0 / 257.0);
  if (eight.channels() == 1) return eight;
  cv::Mat grey;
  cv::cvtColor(eight, grey, eight.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
  return grey;
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

constexpr const char* kPoseTypes[] = {"nav_msgs/msg/Odometry", "geometry_msgs/msg/PoseStamped",
                                      "geometry_msgs/msg/PoseWithCovarianceStamped",
                                      "geometry_msgs/msg/TransformStamped",
                                      "tf2_msgs/msg/TFMessage"};

// A geometry_msgs Point or Vector3 and then a Quaternion (x y z w), as Pose and Transform lay
// them out, checked and made an isometry.
Eigen::Isometry3d ReadPose(CdrReader& r, const std::string& source, const char* what) {
  Eigen::Vector3d p;
  p.x() = r.F64("position.x");
  p.y() = r.F64("position.y");
  p.z() = r.F64("position.z");
  Eigen::Quaterniond q;
  q.x() = r.F64("orientation.x");
  q.y() = r.F64("orientation.y");
  q.z() = r.F64("orientation.z");
  q.w() = r.F64("orientation.w");
  VANTAGE_THROW_UNLESS(p.allFinite(), source << ": " << what << " translation (" << p.x() << ", "
                                             << p.y() << ", " << p.z() << ") is not finite");
  VANTAGE_THROW_UNLESS(
      q.coeffs().allFinite() && std::abs(q.norm() - 1.0) <= kQuaternionNormTolerance,
      source << ": " << what << " quaternion (x " << q.x() << ", y " << q.y() << ", z " << q.z()
             << ", w " << q.w() << ") has norm " << q.norm() << ", not 1 (to "
             << kQuaternionNormTolerance << ")");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.normalized().toRotationMatrix();
  X.translation() = p;
  return X;
}

RosFramePose ReadTransformStamped(CdrReader& r, const std::string& source) {
  RosFramePose pose;
  pose.header = ReadHeader(r);
  pose.child_frame_id = r.String("child_frame_id");
  pose.X_PB = ReadPose(r, source, "transform");
  return pose;
}

}  // namespace

bool IsFramePoseType(const std::string& type) {
  return std::find(std::begin(kPoseTypes), std::end(kPoseTypes), type) != std::end(kPoseTypes);
}

std::vector<RosFramePose> DecodeFramePoses(const std::vector<std::uint8_t>& cdr,
                                           const std::string& type, const std::string& source) {
  if (!IsFramePoseType(type)) {
    std::string known;
    for (const char* t : kPoseTypes) known += (known.empty() ? "" : ", ") + std::string(t);
    VANTAGE_THROW(source << ": message type '" << type << "' is not a pose type (" << known << ")");
  }
  CdrReader r(cdr, source);
  std::vector<RosFramePose> poses;
  if (type == "tf2_msgs/msg/TFMessage") {
    const std::uint32_t count = r.U32("transforms");
    // A TransformStamped is at least 68 bytes (an empty frame_id and child_frame_id, 7 doubles),
    // so a count beyond the bytes left is caught before anything is reserved for it.
    VANTAGE_THROW_UNLESS(count <= cdr.size() / 68, source << ": transforms declares " << count
                                                          << " transforms in a message of "
                                                          << cdr.size() << " bytes");
    for (std::uint32_t i = 0; i < count; ++i) poses.push_back(ReadTransformStamped(r, source));
    return poses;
  }
  if (type == "geometry_msgs/msg/TransformStamped") {
    poses.push_back(ReadTransformStamped(r, source));
    return poses;
  }
  RosFramePose pose;
  pose.header = ReadHeader(r);
  if (type == "nav_msgs/msg/Odometry") pose.child_frame_id = r.String("child_frame_id");
  pose.X_PB = ReadPose(r, source, "pose");
  // PoseWithCovariance's double[36] and Odometry's twist follow; nothing of them is needed.
  poses.push_back(pose);
  return poses;
}

double TimeSeconds(const RosTime& time) { return time.sec + time.nanosec * 1e-9; }

std::int64_t TimeNanoseconds(const RosTime& time) {
  return static_cast<std::int64_t>(time.sec) * 1'000'000'000 + time.nanosec;
}

std::string DecodeString(const std::vector<std::uint8_t>& cdr, const std::string& source) {
  CdrReader r(cdr, source);
  return r.String("data");
}

RosHeader DecodeHeader(const std::vector<std::uint8_t>& cdr, const std::string& source) {
  CdrReader r(cdr, source);
  return ReadHeader(r);
}

RosImage DecodeImage(const std::vector<std::uint8_t>& cdr, const std::string& source) {
  CdrReader r(cdr, source);
  RosImage image;
  image.header = ReadHeader(r);
  image.height = r.U32("height");
  image.width = r.U32("width");
  image.encoding = r.String("encoding");
  image.is_bigendian = r.U8("is_bigendian");
  image.step = r.U32("step");
  image.data = r.Bytes("data");
  return image;
}

RosCompressedImage DecodeCompressedImage(const std::vector<std::uint8_t>& cdr,
                                         const std::string& source) {
  CdrReader r(cdr, source);
  RosCompressedImage image;
  image.header = ReadHeader(r);
  image.format = r.String("format");
  image.data = r.Bytes("data");
  return image;
}

RosCameraInfo DecodeCameraInfo(const std::vector<std::uint8_t>& cdr, const std::string& source) {
  CdrReader r(cdr, source);
  RosCameraInfo info;
  info.header = ReadHeader(r);
  info.height = r.U32("height");
  info.width = r.U32("width");
  info.distortion_model = r.String("distortion_model");
  info.d = r.Doubles("d");
  r.Doubles(info.k.data(), info.k.size(), "k");
  r.Doubles(info.r.data(), info.r.size(), "r");
  r.Doubles(info.p.data(), info.p.size(), "p");
  info.binning_x = r.U32("binning_x");
  info.binning_y = r.U32("binning_y");
  info.roi.x_offset = r.U32("roi.x_offset");
  info.roi.y_offset = r.U32("roi.y_offset");
  info.roi.height = r.U32("roi.height");
  info.roi.width = r.U32("roi.width");
  info.roi.do_rectify = r.Bool("roi.do_rectify");
  return info;
}

cv::Mat ImageToMat(const RosImage& image, const std::string& source) {
  const int bpp = BytesPerPixel(image.encoding);
  VANTAGE_THROW_UNLESS(bpp > 0, source << ": image encoding '" << image.encoding
                                       << "' is not supported (mono8, mono16, rgb8, bgr8, "
                                       << "rgba8, bgra8)");
  CheckImageSize(image.width, image.height, source);
  const std::uint64_t row = std::uint64_t{image.width} * bpp;
  VANTAGE_THROW_UNLESS(image.step >= row, source << ": image step " << image.step
                                                 << " bytes is shorter than a row of "
                                                 << image.width << " " << image.encoding
                                                 << " pixels (" << row << " bytes)");
  VANTAGE_THROW_UNLESS(image.data.size() >= std::uint64_t{image.step} * image.height,
                       source << ": image data is " << image.data.size() << " bytes, step "
                              << image.step << " x height " << image.height << " is "
                              << std::uint64_t{image.step} * image.height);
  static const int kTypes[] = {0, CV_8UC1, CV_16UC1, CV_8UC3, CV_8UC4};
  cv::Mat mat(static_cast<int>(image.height), static_cast<int>(image.width), kTypes[bpp]);
  // Row by row: `step` may hold padding, and need not be a multiple of 2 for mono16.
  for (int y = 0; y < mat.rows; ++y) {
    std::memcpy(mat.ptr(y), image.data.data() + std::uint64_t{image.step} * y, row);
  }
  if (image.encoding == "mono16" && (image.is_bigendian != 0) != HostIsBigEndian()) {
    for (int y = 0; y < mat.rows; ++y) {
      auto* p = mat.ptr<std::uint16_t>(y);
      for (int x = 0; x < mat.cols; ++x) p[x] = static_cast<std::uint16_t>(p[x] << 8 | p[x] >> 8);
    }
  }
  if (image.encoding == "rgb8") cv::cvtColor(mat, mat, cv::COLOR_RGB2BGR);
  if (image.encoding == "rgba8") cv::cvtColor(mat, mat, cv::COLOR_RGBA2BGRA);
  return mat;
}

cv::Mat ImageToGrey(const RosImage& image, const std::string& source) {
  return Grey(ImageToMat(image, source));
}

cv::Mat CompressedImageToMat(const RosCompressedImage& image, const std::string& source) {
  const std::string format = Lower(image.format);
  // compressed_image_transport writes "jpeg", "png" or "<encoding>; jpeg compressed <encoding>";
  // compressed_depth_image_transport's "compressedDepth" prefixes its PNG with a header of its
  // own.
  const bool depth = format.find("compresseddepth") != std::string::npos;
  const bool known = format.find("jpeg") != std::string::npos ||
                     format.find("jpg") != std::string::npos ||
                     format.find("png") != std::string::npos;
  VANTAGE_THROW_UNLESS(known && !depth, source << ": compressed image format '" << image.format
                                               << "' is not supported (jpeg or png)");
  cv::Mat decoded;
  if (!image.data.empty()) decoded = cv::imdecode(image.data, cv::IMREAD_UNCHANGED);
  VANTAGE_THROW_UNLESS(!decoded.empty(), source << ": the " << image.format << " data ("
                                                << image.data.size() << " bytes) does not decode");
  CheckImageSize(static_cast<std::uint64_t>(decoded.cols), static_cast<std::uint64_t>(decoded.rows),
                 source);
  return decoded;
}

cv::Mat CompressedImageToGrey(const RosCompressedImage& image, const std::string& source) {
  return Grey(CompressedImageToMat(image, source));
}

}  // namespace vantage
