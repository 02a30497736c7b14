#pragma once

/// @file
/// Pinhole camera intrinsics shared by every module. Image convention (docs/notation.md): x right,
/// y down, z forward in the camera frame C; pixel (0, 0) is the centre of the top-left pixel, so
/// the image spans u in [-0.5, width - 0.5] and v in [-0.5, height - 0.5].

#include <string>
#include <vector>

#include <Eigen/Core>

namespace vantage {

/// Pinhole intrinsics (no distortion; the vision module adds distortion on top).
struct CameraIntrinsics {
  int width = 640;    ///< image width (px)
  int height = 480;   ///< image height (px)
  double fx = 600.0;  ///< focal length along u (px)
  double fy = 600.0;  ///< focal length along v (px)
  double cx = 319.5;  ///< principal point u (px), pixel-centre convention
  double cy = 239.5;  ///< principal point v (px), pixel-centre convention
};

/// Throws InputError unless width and height are 1 to kMaxImageSide with at most kMaxImagePixels
/// pixels (vantage/core/limits.h), fx, fy > 0 and the principal point is finite and inside the
/// image. `name` (e.g. "camera") starts the message.
/// @throws InputError naming the field and its value.
void ValidateIntrinsics(const CameraIntrinsics& intrinsics, const char* name);

/// The horizontal field of view (rad) symmetric about the optical axis that the image covers:
/// 2 * min(atan((cx + 0.5) / fx), atan((width - 0.5 - cx) / fx)). With the principal point at the
/// image centre this is 2 * atan(width / (2 fx)).
double HorizontalFov(const CameraIntrinsics& intrinsics);

/// Which lens model `CameraModel::distortion` belongs to.
enum class DistortionModel {
  /// OpenCV's pinhole model with radial, tangential, thin-prism and tilt terms (cv::projectPoints):
  /// ROS's plumb_bob and rational_polynomial, Kalibr's radtan, ViSP's
  /// perspectiveProjWithDistortion.
  kRadialTangential,
  /// The equidistant fisheye model of cv::fisheye (Kannala and Brandt, PAMI 2006): a ray at angle
  /// theta from the optical axis lands at radius theta_d = theta (1 + k1 theta^2 + k2 theta^4 +
  /// k3 theta^6 + k4 theta^8) in normalised coordinates. ROS's and Kalibr's "equidistant" and
  /// ViSP's ProjWithKannalaBrandtDistortion (vpMeterPixelConversion, ViSP 3.5) are this model.
  kEquidistant,
};

/// A calibrated camera: pinhole intrinsics and the lens distortion. Plain value.
struct CameraModel {
  /// Image size (px), focal lengths (px) and principal point (px, pixel-centre convention).
  CameraIntrinsics intrinsics;
  /// The distortion coefficients (dimensionless) of `distortion_model`, in OpenCV's order. Radial-
  /// tangential: k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4 [tx ty]]]], so empty, 4, 5, 8, 12 or 14
  /// values, empty meaning no distortion. Equidistant: exactly k1 k2 k3 k4.
  std::vector<double> distortion;
  /// The lens model the coefficients belong to.
  DistortionModel distortion_model = DistortionModel::kRadialTangential;
};

/// Throws unless `camera.intrinsics` is valid (ValidateIntrinsics) and `camera.distortion` has 0,
/// 4, 5, 8, 12 or 14 finite values (radial-tangential) or exactly 4 (equidistant). `name` (e.g.
/// "camera") starts the message.
/// @throws InputError naming the field and its value.
void ValidateCameraModel(const CameraModel& camera, const std::string& name);

/// A distortion-free model from pinhole intrinsics, e.g. a scenario's `camera` (which the
/// renderer draws exactly, without distortion).
/// @throws InputError as ValidateIntrinsics (names "camera").
CameraModel CameraModelFromIntrinsics(const CameraIntrinsics& intrinsics);

/// Projects a point p_C (m) given in the camera frame C (x right, y down, z forward) to pixels
/// (px, pixel-centre convention) through the pinhole and the distortion (OpenCV's projectPoints,
/// or cv::fisheye::projectPoints for the equidistant model).
/// @throws InputError unless p_C is finite with z > 0, or as ValidateCameraModel.
Eigen::Vector2d Project(const CameraModel& camera, const Eigen::Vector3d& p_C);

/// Projects points p_C (m, camera frame C) to pixels as Project does, all at once.
/// @throws InputError unless every point is finite with z > 0, or as ValidateCameraModel.
std::vector<Eigen::Vector2d> ProjectAll(const CameraModel& camera,
                                        const std::vector<Eigen::Vector3d>& p_C);

/// Where the pixels `distorted_px` (px, pixel-centre convention) of `camera` would be in the
/// distortion-free pinhole image with the same intrinsics: the inverse of the distortion, by
/// OpenCV's fixed-point iteration (cv::undistortPoints, cv::fisheye::undistortPoints) run to
/// convergence. A camera without distortion returns the pixels unchanged.
/// @throws InputError unless every pixel is finite, or as ValidateCameraModel.
std::vector<Eigen::Vector2d> Undistort(const CameraModel& camera,
                                       const std::vector<Eigen::Vector2d>& distorted_px);

}  // namespace vantage
