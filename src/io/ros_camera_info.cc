// sensor_msgs/msg/CameraInfo as vantage's camera model (camera_info_manager's conventions:
// the same pinhole and distortion as OpenCV's, which calibration_io.h describes).

#include <algorithm>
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

// The pixels an image of this CameraInfo holds, in the full sensor's pixels (REP 104): the
// region of interest cut out of the full image, then binned. Binned pixel u covers sensor pixels
// b u + x0 .. b u + x0 + b - 1, so with centred pixels u_sensor = b u + x0 + (b - 1) / 2.
// image_geometry's PinholeCameraModel leaves out the (b - 1) / 2, which puts its principal point
// a quarter pixel off at binning 2.
struct PixelWindow {
  double x0 = 0.0, y0 = 0.0;            // sensor column and row of the window's first pixel
  double bx = 1.0, by = 1.0;            // sensor pixels per image pixel
  std::uint32_t width = 0, height = 0;  // image pixels
};

PixelWindow WindowOf(const RosCameraInfo& info, const std::string& source) {
  VANTAGE_THROW_UNLESS(info.binning_x <= 64 && info.binning_y <= 64,
                       source << ": CameraInfo binning " << info.binning_x << " x "
                              << info.binning_y << " is more than 64");
  const RosRegionOfInterest& roi = info.roi;
  // An all-zero roi is the whole image (sensor_msgs/msg/RegionOfInterest).
  const bool whole = roi.width == 0 && roi.height == 0;
  const std::uint64_t x = roi.x_offset, y = roi.y_offset;
  const std::uint64_t w = whole ? info.width : roi.width;
  const std::uint64_t h = whole ? info.height : roi.height;
  VANTAGE_THROW_UNLESS((!whole || (x == 0 && y == 0)) && w > 0 && h > 0 && x + w <= info.width &&
                           y + h <= info.height,
                       source << ": CameraInfo roi " << roi.width << "x" << roi.height << " at ("
                              << roi.x_offset << ", " << roi.y_offset << ") is not inside the "
                              << info.width << "x" << info.height << " image");
  PixelWindow window;
  window.bx = std::max<std::uint32_t>(info.binning_x, 1);
  window.by = std::max<std::uint32_t>(info.binning_y, 1);
  window.x0 = static_cast<double>(x);
  window.y0 = static_cast<double>(y);
  window.width = static_cast<std::uint32_t>(w / static_cast<std::uint64_t>(window.bx));
  window.height = static_cast<std::uint32_t>(h / static_cast<std::uint64_t>(window.by));
  VANTAGE_THROW_UNLESS(window.width > 0 && window.height > 0,
                       source << ": CameraInfo binning " << info.binning_x << " x "
                              << info.binning_y << " leaves no pixel of the " << w << "x" << h
                              << " region");
  return window;
}

// The intrinsics of the window's pixels from the sensor's: u = (u_sensor - x0 - (b - 1) / 2) / b.
// Distortion acts before the intrinsics, on normalised coordinates, so it is unchanged.
void ToWindow(const PixelWindow& w, CameraIntrinsics& k) {
  k.fx /= w.bx;
  k.fy /= w.by;
  k.cx = (k.cx - w.x0 - 0.5 * (w.bx - 1.0)) / w.bx;
  k.cy = (k.cy - w.y0 - 0.5 * (w.by - 1.0)) / w.by;
  k.width = static_cast<int>(w.width);
  k.height = static_cast<int>(w.height);
}

}  // namespace

CameraModel CameraModelFromCameraInfo(const RosCameraInfo& info, const std::string& source,
                                      bool rectified) {
  CheckDistortion(info, source);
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
  // P maps into the same sensor pixels as K (image_geometry bins and offsets both alike).
  ToWindow(WindowOf(info, source), camera.intrinsics);
  ValidateCameraModel(camera, source + ": CameraInfo");
  return camera;
}

}  // namespace vantage
