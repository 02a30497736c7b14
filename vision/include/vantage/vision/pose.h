#pragma once

/// @file
/// The pose of a square tag from its four image corners: both solutions of the planar pose
/// problem, by IPPE (Collins and Bartoli, "Infinitesimal Plane-Based Pose Estimation", IJCV 2014)
/// as OpenCV implements it (solvePnPGeneric with SOLVEPNP_IPPE_SQUARE).
///
/// A small or distant square seen nearly head-on has two poses that explain its corners almost
/// equally well, mirrored about the line of sight (the tag tilted one way or the other); the
/// true one may come second under image noise, so both are returned. Measured (pose_test): a
/// 60 px wide tag seen head-on with 0.2 px corner noise gives two solutions 7.5 degrees of yaw
/// apart, the better-fitting one is the closer to the truth only 76 % of the time, and its yaw
/// RMS is 4.3 degrees; turned 15 degrees or more, the better-fitting one is right every time
/// (yaw RMS 1.0 degree at 15, 0.33 at 45). Frames (docs/notation.md):
/// C camera optical (x right, y down, z forward); T tag, libapriltag's convention: origin at the
/// tag centre, x right, y down, z into the tag.

#include <array>
#include <vector>

#include <Eigen/Geometry>

#include "vantage/core/camera.h"
#include "vantage/core/frames.h"
#include "vantage/vision/detector.h"

namespace vantage::vision {

/// One pose hypothesis of a tag. Plain value.
struct TagPose {
  /// The tag's pose in the camera, X_CT (translation in m): maps points in T to points in C.
  Eigen::Isometry3d X_CT = Eigen::Isometry3d::Identity();
  /// Root mean square over the four corners of the distance between the detected corner and the
  /// corner projected with X_CT through the camera model (px). (OpenCV's solvePnPGeneric reports
  /// this divided by sqrt(2), an RMS per coordinate.)
  double reprojection_error_px = 0.0;
};

/// Both planar pose solutions of a square tag of `tag_size` (m, across the black border,
/// libapriltag's "tagsize") whose corners, in TagCornersInTag's order, were seen at `corners_px`
/// (px, pixel-centre convention, distorted as the camera images them), sorted by
/// reprojection_error_px, best first. Lens distortion is handled by OpenCV (it undistorts the
/// corners before IPPE and distorts the reprojection). Usually two solutions; one when OpenCV
/// returns one. When IPPE_SQUARE returns a non-finite pose (OpenCV 4.6 does for some exact
/// squares), general IPPE (SOLVEPNP_IPPE) solves it instead; poses are always finite. Noise-free
/// corners give the true pose as the best solution, to 1e-13 rad in general and to ~3e-7 rad
/// exactly head-on (where the reprojection error is flat in the tilt).
/// @throws InputError unless tag_size > 0 and finite, every corner is finite and the four corners
/// form a convex quadrilateral of non-zero area; or as ValidateCameraModel (names "camera").
std::vector<TagPose> EstimateTagPoses(const std::array<Eigen::Vector2d, 4>& corners_px,
                                      double tag_size, const CameraModel& camera);

/// EstimateTagPoses of a detection's corners.
/// @throws InputError as the corner overload.
std::vector<TagPose> EstimateTagPoses(const TagDetection& detection, double tag_size,
                                      const CameraModel& camera);

}  // namespace vantage::vision
