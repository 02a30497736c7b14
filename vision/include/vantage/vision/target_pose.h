#pragma once

/// @file
/// A target's pose from every visible tag of its bundle at once: one Levenberg-Marquardt
/// reprojection fit over all their (undistorted) corners, started from each IPPE
/// solution of each visible tag,
/// so the planar ambiguity of a single tag (pose.h) shows up as two distinct local minima and
/// disappears when tags in different planes are seen. Each hypothesis carries its fit, its
/// likelihood under a stated corner noise and the covariance of its pose (Gauss-Newton, sigma^2
/// (J^T J)^-1), which is what lets the tracker (tracker.h) weigh an ambiguous head-on view less
/// than a clear one. Frames (docs/notation.md): C camera optical, G target (x along its facing, z
/// up), T tag, W world.

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vantage/core/camera.h"
#include "vantage/core/geometry.h"
#include "vantage/model/tag_bundle.h"
#include "vantage/vision/detector.h"

namespace vantage::vision {

/// Settings of the joint fit. Plain copyable value.
struct TargetPoseConfig {
  /// Standard deviation (px) of a detected corner, assumed per image coordinate. Sets the
  /// hypotheses' likelihoods and covariances: too small makes the fit overconfident and a wrong
  /// hypothesis can beat a tracked prior; too large lets the prior override the image. libapriltag
  /// corners on clean renders err by 0.15 px on average, 0.34 px at worst (docs/benchmarks.md).
  double corner_sigma_px = 0.3;
  /// Hypotheses whose RMS corner error (px) exceeds this are dropped (a corner on the wrong
  /// place, a misread id). > 0. Large values keep bad fits; small ones drop true fits of blurred
  /// or distorted tags.
  double max_reprojection_error_px = 4.0;
  /// Two refined hypotheses whose rotations differ by less than this (rad) and positions by less
  /// than 1 cm are one local minimum. > 0.
  double distinct_angle = 0.002;
  /// Levenberg-Marquardt iterations per hypothesis, >= 1 (the fit also stops at a minimum). A
  /// start in the wrong basin needs more than 5 to reach its own minimum (with fewer it stays a
  /// spurious, half-way hypothesis); 20 cost ~15 us for four corners. Not refining at all (IPPE
  /// alone) let the tracker follow the mirrored solution near head-on (eval-facing).
  int max_iterations = 20;
};

/// One pose hypothesis of a target. Plain value.
struct TargetPoseHypothesis {
  Eigen::Isometry3d X_CG = Eigen::Isometry3d::Identity();  ///< target pose in C (m)
  /// RMS over all corners used of the distance between detected and reprojected corner (px),
  /// measured in the undistorted image when the camera has distortion.
  double reprojection_error_px = 0.0;
  /// log p(corners | pose) up to a constant shared by all hypotheses of the observation:
  /// -sum of squared corner residuals / (2 corner_sigma_px^2) (dimensionless).
  double log_likelihood = 0.0;
  /// Covariance of the pose as a left perturbation [w (rad); v (m)] in C, X_CG' = (exp(w) R_CG,
  /// exp(w) p_CG + v), from sigma^2 (J^T J)^-1 at the fit. Large (not infinite) along directions
  /// the corners barely constrain, such as the tilt of a single tag seen head-on.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

/// What one image says about one target. Plain value.
struct TargetObservation {
  int target_id = 0;         ///< TagBundle::target_id
  std::vector<int> tag_ids;  ///< the bundle's tags seen, in increasing id order
  /// Whether the tags seen lie in one plane (a two-fold ambiguity is then possible).
  bool coplanar = true;
  /// The distinct local minima of the joint fit, best (lowest reprojection error) first; at least
  /// one. Head-on views of coplanar tags give two, a few degrees of tilt apart.
  std::vector<TargetPoseHypothesis> hypotheses;
};

/// The targets seen in one image: for each bundle of `family` with at least one of its tags among
/// `detections`, the hypotheses of its pose. Detections of ids no bundle holds are ignored; if a
/// tag id is detected twice, the one with the higher decision margin is used. Sorted by target
/// id. A target whose every hypothesis exceeds max_reprojection_error_px is left out.
/// @throws InputError for a config out of range (naming the field), as ValidateCameraModel, or
/// when two bundles of `family` share a tag id.
std::vector<TargetObservation> EstimateTargetPoses(const std::vector<TagDetection>& detections,
                                                   const std::string& family,
                                                   const std::vector<TagBundle>& bundles,
                                                   const CameraModel& camera,
                                                   const TargetPoseConfig& config = {});

/// A planar pose (x, y, phi) with its covariance. Plain value.
struct PlanarEstimate {
  Pose2 X_WG;  ///< position (m) and facing phi (rad) in W
  /// Covariance of (x, y, phi) (m^2, m rad, rad^2), propagated from the hypothesis' covariance.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// The target's facing phi in W (rad, (-pi, pi]): the angle of G's x axis on the floor, for a
/// camera at X_WC seeing the target at X_CG.
/// @throws InputError when G's x axis is vertical in W.
double FacingFromTarget(const Eigen::Isometry3d& X_WC, const Eigen::Isometry3d& X_CG);

/// The observation with only the hypotheses in which the target stands: G's z axis within
/// `max_tilt` (rad) of W's vertical, for a camera at X_WC. A small or distant tag's fit can put
/// the body on its side (its x axis then has no direction on the floor, and no facing); such a
/// hypothesis is no evidence of where a standing person is. No hypotheses when none stands.
/// The default tolerates an error of a camera's mounting tilt far beyond any calibration's.
TargetObservation UprightHypotheses(const TargetObservation& observation,
                                    const Eigen::Isometry3d& X_WC, double max_tilt = M_PI / 3);

/// The hypothesis as a planar pose in W: the target origin's (x, y) and its facing, with the
/// covariance propagated through the exact map (numerical Jacobian).
/// @throws InputError as FacingFromTarget.
PlanarEstimate PlanarPoseInWorld(const Eigen::Isometry3d& X_WC,
                                 const TargetPoseHypothesis& hypothesis);

}  // namespace vantage::vision
