#include "vantage/core/camera.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "vantage/core/error.h"
#include "vantage/core/limits.h"

namespace vantage {

void ValidateIntrinsics(const CameraIntrinsics& k, const char* name) {
  VANTAGE_THROW_UNLESS(k.width > 0 && k.width <= kMaxImageSide,
                       name << " width is " << k.width << " px, expected 1 to " << kMaxImageSide);
  VANTAGE_THROW_UNLESS(k.height > 0 && k.height <= kMaxImageSide,
                       name << " height is " << k.height << " px, expected 1 to " << kMaxImageSide);
  VANTAGE_THROW_UNLESS(static_cast<long>(k.width) * k.height <= kMaxImagePixels,
                       name << " is " << k.width << " x " << k.height << " px, more than "
                            << kMaxImagePixels << " pixels");
  VANTAGE_THROW_UNLESS(std::isfinite(k.fx) && k.fx > 0.0, name << " fx is " << k.fx << " px");
  VANTAGE_THROW_UNLESS(std::isfinite(k.fy) && k.fy > 0.0, name << " fy is " << k.fy << " px");
  VANTAGE_THROW_UNLESS(std::isfinite(k.cx) && k.cx > -0.5 && k.cx < k.width - 0.5,
                       name << " cx is " << k.cx << " px for width " << k.width);
  VANTAGE_THROW_UNLESS(std::isfinite(k.cy) && k.cy > -0.5 && k.cy < k.height - 0.5,
                       name << " cy is " << k.cy << " px for height " << k.height);
}

double HorizontalFov(const CameraIntrinsics& k) {
  const double left = std::atan((k.cx + 0.5) / k.fx);
  const double right = std::atan((k.width - 0.5 - k.cx) / k.fx);
  return 2.0 * std::min(left, right);
}

void ValidateCameraModel(const CameraModel& camera, const std::string& name) {
  ValidateIntrinsics(camera.intrinsics, name.c_str());
  const std::size_t n = camera.distortion.size();
  VANTAGE_THROW_UNLESS(
      n == 0 || n == 4 || n == 5 || n == 8 || n == 12 || n == 14,
      name << " has " << n << " distortion coefficients, not 0, 4, 5, 8, 12 or 14");
  for (std::size_t i = 0; i < n; ++i) {
    VANTAGE_THROW_UNLESS(std::isfinite(camera.distortion[i]),
                         name << " distortion coefficient " << i << " is " << camera.distortion[i]);
  }
}

CameraModel CameraModelFromIntrinsics(const CameraIntrinsics& intrinsics) {
  ValidateIntrinsics(intrinsics, "camera");
  return CameraModel{intrinsics, {}};
}

Eigen::Vector2d Project(const CameraModel& camera, const Eigen::Vector3d& p_C) {
  VANTAGE_THROW_UNLESS(p_C.allFinite() && p_C.z() > 0.0,
                       "point to project is (" << p_C.transpose() << ") m in the camera frame");
  ValidateCameraModel(camera, "camera");
  const CameraIntrinsics& k = camera.intrinsics;
  const cv::Matx33d K(k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0);
  const std::vector<cv::Point3d> points{{p_C.x(), p_C.y(), p_C.z()}};
  std::vector<cv::Point2d> pixels;
  cv::projectPoints(points, cv::Vec3d::zeros(), cv::Vec3d::zeros(), K,
                    cv::Mat(camera.distortion, /*copyData=*/true), pixels);
  return {pixels[0].x, pixels[0].y};
}

}  // namespace vantage
