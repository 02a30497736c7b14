#pragma once

/// @file
/// The ROS 2 messages vantage reads from bags (rosbag.h), decoded from their CDR payload
/// (docs/rosbag.md): std_msgs/msg/String and Header, sensor_msgs/msg/Image, CompressedImage and
/// CameraInfo, into plain structs with the messages' own field names, and the images into the
/// cv::Mat the vision pipeline takes. Both CDR encapsulations ROS 2 writes are read: CDR_LE
/// (header bytes 00 01 00 00) and CDR_BE (00 00 00 00).
///
/// Each decoder takes the payload and `source`, which names the message in errors (e.g.
/// "bag.mcap /camera/image_raw message 12"). Every count in the payload is checked against the
/// bytes that remain before anything is allocated for it.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "vantage/core/camera.h"

namespace vantage {

/// builtin_interfaces/msg/Time: a time since the epoch the publisher's clock counts from.
struct RosTime {
  std::int32_t sec = 0;       ///< whole seconds (s)
  std::uint32_t nanosec = 0;  ///< the rest (ns), below 1e9 when the publisher follows ROS
};

/// The time in seconds: sec + nanosec * 1e-9 (s; a double keeps about 0.2 us near 2020).
double TimeSeconds(const RosTime& time);
/// The time in nanoseconds: sec * 1e9 + nanosec (ns, exact).
std::int64_t TimeNanoseconds(const RosTime& time);

/// std_msgs/msg/Header.
struct RosHeader {
  RosTime stamp;         ///< when the data was acquired (a camera: the frame's capture time)
  std::string frame_id;  ///< the frame the data is in (a camera: its optical frame)
};

/// sensor_msgs/msg/Image: an uncompressed image, rows top to bottom.
struct RosImage {
  RosHeader header;
  std::uint32_t height = 0;  ///< rows (px)
  std::uint32_t width = 0;   ///< columns (px)
  std::string encoding;      ///< pixel layout: "mono8", "rgb8", ... (sensor_msgs image_encodings)
  std::uint8_t is_bigendian = 0;   ///< 1 when multi-byte channels are big-endian
  std::uint32_t step = 0;          ///< bytes from one row's start to the next's
  std::vector<std::uint8_t> data;  ///< step * height bytes
};

/// sensor_msgs/msg/CompressedImage: one encoded image file.
struct RosCompressedImage {
  RosHeader header;
  std::string format;  ///< "jpeg", "png", or image_transport's "bgr8; jpeg compressed bgr8"
  std::vector<std::uint8_t> data;  ///< the encoded file
};

/// sensor_msgs/msg/RegionOfInterest: the part of the sensor an image covers.
struct RosRegionOfInterest {
  std::uint32_t x_offset = 0;  ///< leftmost column (px)
  std::uint32_t y_offset = 0;  ///< topmost row (px)
  std::uint32_t height = 0;    ///< rows (px); 0 with width 0: the whole image
  std::uint32_t width = 0;     ///< columns (px)
  bool do_rectify = false;     ///< whether the region is to be rectified
};

/// sensor_msgs/msg/CameraInfo: a camera's calibration, as published beside its images.
struct RosCameraInfo {
  RosHeader header;
  std::uint32_t height = 0;      ///< calibrated image rows (px)
  std::uint32_t width = 0;       ///< calibrated image columns (px)
  std::string distortion_model;  ///< "plumb_bob", "rational_polynomial", "equidistant", ...
  std::vector<double> d;         ///< distortion coefficients (plumb_bob: k1 k2 p1 p2 k3)
  std::array<double, 9> k{};     ///< intrinsic matrix, row-major (px): fx 0 cx, 0 fy cy, 0 0 1
  std::array<double, 9> r{};     ///< rectification rotation, row-major
  std::array<double, 12> p{};    ///< projection matrix of the rectified image, row-major (px)
  std::uint32_t binning_x = 0;   ///< horizontal binning; 0 and 1 mean none
  std::uint32_t binning_y = 0;   ///< vertical binning; 0 and 1 mean none
  RosRegionOfInterest roi;       ///< the region the images cover
};

/// A frame's pose in another frame at one time, as odometry and tf publish it: the pose of child
/// frame B in the header's frame P (X_PB; translation in m). tf2's convention: a transform from
/// frame_id to child_frame_id maps points in B to points in P.
struct RosFramePose {
  RosHeader header;            ///< stamp: when; frame_id: the parent frame P
  std::string child_frame_id;  ///< the frame B; empty for PoseStamped, PoseWithCovarianceStamped
  Eigen::Isometry3d X_PB = Eigen::Isometry3d::Identity();  ///< B in P (m, unit rotation)
};

/// Largest norm error of a pose's quaternion that is taken as a rotation (and normalised):
/// publishers that store floats or round their output stay well within it, a quaternion that is
/// not meant as one (zeros, a forgotten w) does not.
constexpr double kQuaternionNormTolerance = 1e-3;

/// Whether DecodeFramePoses reads `type`: nav_msgs/msg/Odometry, geometry_msgs/msg/PoseStamped,
/// geometry_msgs/msg/PoseWithCovarianceStamped, geometry_msgs/msg/TransformStamped or
/// tf2_msgs/msg/TFMessage.
bool IsFramePoseType(const std::string& type);

/// Decodes the poses of a message of `type` (IsFramePoseType): one for Odometry (its pose, the
/// twist and covariances ignored), PoseStamped, PoseWithCovarianceStamped and TransformStamped,
/// each of a TFMessage's transforms (possibly none). Quaternions are normalised.
/// @throws InputError naming `source`: a type that is not a pose type (listing those that are),
/// a quaternion that is not finite or whose norm is off 1 by more than
/// kQuaternionNormTolerance (naming its values), a translation that is not finite, or as
/// DecodeString.
std::vector<RosFramePose> DecodeFramePoses(const std::vector<std::uint8_t>& cdr,
                                           const std::string& type, const std::string& source);

/// Decodes std_msgs/msg/String.
/// @throws InputError naming `source`: a bad encapsulation, or a payload shorter than it declares.
std::string DecodeString(const std::vector<std::uint8_t>& cdr, const std::string& source);

/// Decodes a message whose first field is a std_msgs/msg/Header (Image, CompressedImage,
/// CameraInfo and most sensor messages), reading only the header.
/// @throws InputError as DecodeString.
RosHeader DecodeHeader(const std::vector<std::uint8_t>& cdr, const std::string& source);

/// Decodes sensor_msgs/msg/Image.
/// @throws InputError as DecodeString.
RosImage DecodeImage(const std::vector<std::uint8_t>& cdr, const std::string& source);

/// Decodes sensor_msgs/msg/CompressedImage.
/// @throws InputError as DecodeString.
RosCompressedImage DecodeCompressedImage(const std::vector<std::uint8_t>& cdr,
                                         const std::string& source);

/// Decodes sensor_msgs/msg/CameraInfo.
/// @throws InputError as DecodeString.
RosCameraInfo DecodeCameraInfo(const std::vector<std::uint8_t>& cdr, const std::string& source);

/// The image's pixels in OpenCV's layout (rows copied, so `step` padding is dropped): mono8
/// CV_8UC1, mono16 CV_16UC1 (in the host's byte order whatever is_bigendian says), rgb8 and
/// bgr8 CV_8UC3 in BGR order, rgba8 and bgra8 CV_8UC4 in BGRA order.
/// @throws InputError naming `source`: another encoding, a side of 0 or above kMaxImageSide,
/// more than kMaxImagePixels pixels (docs/limits.md), a step shorter than a row, or data shorter
/// than step * height.
cv::Mat ImageToMat(const RosImage& image, const std::string& source);

/// The image as the vision pipeline takes it, 8-bit grey (CV_8UC1): mono8 as it is; mono16
/// scaled by 255 / 65535 (value / 257, rounded: 65535 is 255); colour through OpenCV's
/// BGR-to-grey weights (0.299 R + 0.587 G + 0.114 B, alpha ignored), as `vantage footage`
/// converts the files it reads.
/// @throws InputError as ImageToMat.
cv::Mat ImageToGrey(const RosImage& image, const std::string& source);

/// The compressed image decoded (cv::imdecode, unchanged: grey, BGR or BGRA, 8 or 16 bits).
/// @throws InputError naming `source` and the format: a format that is neither jpeg nor png
/// (compressedDepth included), data that does not decode, or more than kMaxImagePixels pixels.
cv::Mat CompressedImageToMat(const RosCompressedImage& image, const std::string& source);

/// The compressed image decoded to 8-bit grey (CV_8UC1), converted as ImageToGrey.
/// @throws InputError as CompressedImageToMat.
cv::Mat CompressedImageToGrey(const RosCompressedImage& image, const std::string& source);

/// The camera model of a CameraInfo: the raw (unrectified) camera, K's fx, fy, cx, cy (ROS puts
/// the principal point in the pixel-centre convention, as vantage does) and `d` as OpenCV's
/// coefficients. `plumb_bob` (0, 4 or 5 values: k1 k2 p1 p2 [k3]) and `rational_polynomial`
/// (0 or 8: k1 k2 p1 p2 k3 k4 k5 k6) are OpenCV's pinhole models, `equidistant` (4: k1 k2 k3 k4)
/// the fisheye model (DistortionModel::kEquidistant); an empty model is taken as no distortion
/// when `d` is empty. For `rectified` images (image_proc's image_rect) the camera is P's fx, fy,
/// cx, cy with no distortion instead (the rule of CalibrationOptions::rectified); Tx and Ty are
/// not used, poses being in the camera's own frame. R is not used. K and P are the full sensor's
/// (REP 104); an image cut to `roi` and binned by `binning_x` x `binning_y` holds other pixels, so
/// the camera returned is that image's: width roi.width / binning_x (rounded down), fx / bx and,
/// pixels being centred, cx' = (cx - x_offset - (bx - 1) / 2) / bx (likewise in y; distortion,
/// applied to normalised coordinates, is unchanged). image_geometry leaves out the (bx - 1) / 2.
/// @throws InputError naming `source` and the field: another distortion model, a count of `d`
/// the model does not have, K with skew or a last row other than (0, 0, 1), for rectified images
/// a P that is not a projection, a region of interest outside the image, binning above 64 or
/// leaving no pixel, or values that fail ValidateCameraModel
/// (an uncalibrated, all-zero CameraInfo among them).
CameraModel CameraModelFromCameraInfo(const RosCameraInfo& info, const std::string& source,
                                      bool rectified = false);

}  // namespace vantage
