#include "vantage/core/camera.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "vantage/core/error.h"
#include "vantage/core/limits.h"

namespace vantage {
namespace {

// OpenCV's undistortion is a fixed-point iteration; its default of 5 steps left 7e-3 px at
// r = 0.64 with k1 = -0.28 (measured), 20 reached 1e-13 px. These run it to convergence (a few
// dozen steps for usual lenses), so noise-free corners give exact poses.
constexpr int kUndistortIterations = 100;
constexpr double kUndistortEpsilon = 1e-12;

cv::Matx33d Matrix(const CameraIntrinsics& k) {
  return {k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0};
}

}  // namespace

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
  if (camera.distortion_model == DistortionModel::kEquidistant) {
    VANTAGE_THROW_UNLESS(
        n == 4, name << " has " << n << " equidistant (fisheye) distortion coefficients, not 4");
  } else {
    VANTAGE_THROW_UNLESS(
        n == 0 || n == 4 || n == 5 || n == 8 || n == 12 || n == 14,
        name << " has " << n << " distortion coefficients, not 0, 4, 5, 8, 12 or 14");
  }
  for (std::size_t i = 0; i < n; ++i) {
    VANTAGE_THROW_UNLESS(std::isfinite(camera.distortion[i]),
                         name << " distortion coefficient " << i << " is " << camera.distortion[i]);
  }
}

CameraModel CameraModelFromIntrinsics(const CameraIntrinsics& intrinsics) {
  ValidateIntrinsics(intrinsics, "camera");
  CameraModel model;
  model.intrinsics = intrinsics;
  return model;
}

Eigen::Vector2d Project(const CameraModel& camera, const Eigen::Vector3d& p_C) {
  return ProjectAll(camera, {p_C}).front();
}

std::vector<Eigen::Vector2d> ProjectAll(const CameraModel& camera,
                                        const std::vector<Eigen::Vector3d>& p_C) {
  for (const Eigen::Vector3d& p : p_C) {
    VANTAGE_THROW_UNLESS(p.allFinite() && p.z() > 0.0,
                         "point to project is (" << p.transpose() << ") m in the camera frame");
  }
  ValidateCameraModel(camera, "camera");
  if (p_C.empty()) return {};
  std::vector<cv::Point3d> points;
  for (const Eigen::Vector3d& p : p_C) points.emplace_back(p.x(), p.y(), p.z());
  const cv::Matx33d K = Matrix(camera.intrinsics);
  const cv::Mat distortion(camera.distortion, /*copyData=*/true);
  std::vector<cv::Point2d> pixels;
  if (camera.distortion_model == DistortionModel::kEquidistant) {
    cv::fisheye::projectPoints(points, pixels, cv::Vec3d::zeros(), cv::Vec3d::zeros(), K,
                               distortion);
  } else {
    cv::projectPoints(points, cv::Vec3d::zeros(), cv::Vec3d::zeros(), K, distortion, pixels);
  }
  std::vector<Eigen::Vector2d> out;
  for (const cv::Point2d& q : pixels) out.emplace_back(q.x, q.y);
  return out;
}

std::vector<Eigen::Vector2d> Undistort(const CameraModel& camera,
                                       const std::vector<Eigen::Vector2d>& distorted_px) {
  for (const Eigen::Vector2d& q : distorted_px) {
    VANTAGE_THROW_UNLESS(q.allFinite(), "pixel to undistort is (" << q.transpose() << ") px");
  }
  ValidateCameraModel(camera, "camera");
  if (camera.distortion.empty() || distorted_px.empty()) return distorted_px;
  std::vector<cv::Point2d> in, out;
  for (const Eigen::Vector2d& q : distorted_px) in.emplace_back(q.x(), q.y());
  const cv::Matx33d K = Matrix(camera.intrinsics);
  const cv::Mat distortion(camera.distortion, /*copyData=*/true);
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                  kUndistortIterations, kUndistortEpsilon);
  if (camera.distortion_model == DistortionModel::kEquidistant) {
    cv::fisheye::undistortPoints(in, out, K, distortion, cv::noArray(), K, criteria);
  } else {
    cv::undistortPoints(in, out, K, distortion, cv::noArray(), K, criteria);
  }
  std::vector<Eigen::Vector2d> result;
  for (const cv::Point2d& q : out) result.emplace_back(q.x, q.y);
  return result;
}

}  // namespace vantage
