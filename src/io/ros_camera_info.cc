// sensor_msgs/msg/CameraInfo as vantage's camera model (camera_info_manager's conventions:
// the same pinhole and distortion as OpenCV's, which calibration_io.h describes).

#include <cstdint>
#include <string>

#include "vantage/core/error.h"
#include "vantage/core/limits.h"
#include "vantage/io/ros_messages.h"

namespace vantage {
namespace {

void CheckDistortion(const RosCameraInfo& info, const std::string& source) {
  const std::string& model = info.distortion_model;
  const std::size_t n = info.d.size();
  if (model == "plumb_bob") {
    VANTAGE_THROW_UNLESS(
        n == 0 || n == 4 || n == 5,
        source << ": CameraInfo d has " << n << " values, plumb_bob has 5 (k1 k2 p1 p2 k3) or 4");
  } else if (model == "rational_polynomial") {
    VANTAGE_THROW_UNLESS(n == 0 || n == 8, source << ": CameraInfo d has " << n
                                                  << " values, rational_polynomial "
                                                  << "has 8 (k1 k2 p1 p2 k3 k4 k5 k6)");
  } else if (model == "equidistant") {
    VANTAGE_THROW_UNLESS(
        n == 4, source << ": CameraInfo d has " << n << " values, equidistant has 4 (k1 k2 k3 k4)");
  } else {
    VANTAGE_THROW_UNLESS(model.empty() && n == 0,
                         source << ": CameraInfo distortion_model '" << model
                                << "' is not supported (plumb_bob, rational_polynomial or "
                                << "equidistant)");
  }
}

// Binning and a region of interest change which pixels an image holds; vantage would need the
// calibration of those pixels, so only the full, unbinned image is taken.
void CheckFullImage(const RosCameraInfo& info, const std::string& source) {
  VANTAGE_THROW_UNLESS(info.binning_x <= 1 && info.binning_y <= 1,
                       source << ": CameraInfo binning " << info.binning_x << " x "
                              << info.binning_y << " is not supported (0 or 1)");
  const RosRegionOfInterest& roi = info.roi;
  const bool whole = roi.x_offset == 0 && roi.y_offset == 0 &&
                     ((roi.width == 0 && roi.height == 0) ||
                      (roi.width == info.width && roi.height == info.height));
  VANTAGE_THROW_UNLESS(whole, source << ": CameraInfo roi " << roi.width << "x" << roi.height
                                     << " at (" << roi.x_offset << ", " << roi.y_offset
                                     << ") is not the whole " << info.width << "x" << info.height
                                     << " image (not supported)");
}

}  // namespace

CameraModel CameraModelFromCameraInfo(const RosCameraInfo& info, const std::string& source,
                                      bool rectified) {
  CheckDistortion(info, source);
  CheckFullImage(info, source);
  const auto& k = info.k;
  VANTAGE_THROW_UNLESS(k[1] == 0.0, source << ": CameraInfo k[1] (skew) is " << k[1]
                                           << ", vantage's cameras have none");
  VANTAGE_THROW_UNLESS(k[3] == 0.0 && k[6] == 0.0 && k[7] == 0.0 && k[8] == 1.0,
                       source << ": CameraInfo k is not an intrinsic matrix: its rows 2 and 3 "
                              << "are " << k[3] << " " << k[4] << " " << k[5] << ", " << k[6] << " "
                              << k[7] << " " << k[8] << " (want 0 fy cy, 0 0 1)");
  VANTAGE_THROW_UNLESS(info.width <= kMaxImageSide && info.height <= kMaxImageSide,
                       source << ": CameraInfo image is " << info.width << "x" << info.height
                              << ", more than " << kMaxImageSide << " px a side (docs/limits.md)");
  CameraModel camera;
  camera.intrinsics.width = static_cast<int>(info.width);
  camera.intrinsics.height = static_cast<int>(info.height);
  camera.intrinsics.fx = k[0];
  camera.intrinsics.fy = k[4];
  camera.intrinsics.cx = k[2];
  camera.intrinsics.cy = k[5];
  camera.distortion = info.d;
  if (info.distortion_model == "equidistant") {
    camera.distortion_model = DistortionModel::kEquidistant;
  }
  if (rectified) {
    // P = [fx' 0 cx' Tx; 0 fy' cy' Ty; 0 0 1 0]; Tx, Ty place a stereo pair's second camera in
    // the first one's frame, and poses here are in the camera's own frame.
    const auto& p = info.p;
    VANTAGE_THROW_UNLESS(p[0] > 0.0 && p[5] > 0.0,
                         source << ": CameraInfo p has fx " << p[0] << ", fy " << p[5]
                                << "; rectified images need the projection matrix P");
    VANTAGE_THROW_UNLESS(
        p[1] == 0.0 && p[4] == 0.0 && p[8] == 0.0 && p[9] == 0.0 && p[10] == 1.0 && p[11] == 0.0,
        source << ": CameraInfo p is not a projection [fx 0 cx Tx; 0 fy cy Ty; "
                  "0 0 1 0]");
    camera.intrinsics.fx = p[0];
    camera.intrinsics.cx = p[2];
    camera.intrinsics.fy = p[5];
    camera.intrinsics.cy = p[6];
    camera.distortion.clear();
    camera.distortion_model = DistortionModel::kRadialTangential;
  }
  ValidateCameraModel(camera, source + ": CameraInfo");
  return camera;
}

}  // namespace vantage
