#pragma once

/// @file
/// Pinhole camera intrinsics shared by every module. Image convention (docs/notation.md): x right,
/// y down, z forward in the camera frame C; pixel (0, 0) is the centre of the top-left pixel, so
/// the image spans u in [-0.5, width - 0.5] and v in [-0.5, height - 0.5].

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

/// Throws InputError unless width, height > 0, fx, fy > 0 and the principal point is finite and
/// inside the image. `name` (e.g. "camera") starts the message.
/// @throws InputError naming the field and its value.
void ValidateIntrinsics(const CameraIntrinsics& intrinsics, const char* name);

/// The horizontal field of view (rad) symmetric about the optical axis that the image covers:
/// 2 * min(atan((cx + 0.5) / fx), atan((width - 0.5 - cx) / fx)). With the principal point at the
/// image centre this is 2 * atan(width / (2 fx)).
double HorizontalFov(const CameraIntrinsics& intrinsics);

}  // namespace vantage
