#pragma once

/// @file
/// A robot's pose from a landmark at a surveyed pose, such as an AprilTag on a wall: what the
/// robot's camera sees of the landmark, put into the world with the robot's believed pose, is
/// the surveyed landmark moved by the robot's pose error, so undoing that move on the believed
/// pose gives the robot's pose. The measurement is fused into the belief by a Kalman update on
/// (x, y, heading). Planar, in the world frame W (m, rad).

#include <Eigen/Core>

#include "vantage/core/geometry.h"

namespace vantage::localization {

/// A measurement of a robot's base pose. Plain value.
struct PoseMeasurement {
  Pose2 X_WB;  ///< the base B in W (m, rad)
  /// Covariance of (x, y, theta) (m^2, m rad, rad^2), symmetric positive definite.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
};

/// The base pose a sighting of a landmark V implies. `X_WV_surveyed` is where V is; `X_WV_seen`
/// where the robot's camera put it, with the robot believing its base at `X_WB_believed`, and
/// `seen_covariance` that estimate's covariance of (x, y, phi) (m^2, m rad, rad^2). Since the
/// camera sees V relative to the robot, X_WB = X_WV_surveyed X_WV_seen^-1 X_WB_believed; the
/// covariance is carried through it to first order.
PoseMeasurement BasePoseFromLandmark(const Pose2& X_WV_surveyed, const Pose2& X_WV_seen,
                                     const Eigen::Matrix3d& seen_covariance,
                                     const Pose2& X_WB_believed);

/// A belief of a base pose after a pose measurement. Plain value.
struct PoseBelief {
  Pose2 X_WB;                                            ///< m, rad; heading in (-pi, pi]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< of (x, y, theta)
  bool fused = false;         ///< the measurement passed the gate and was used
  double mahalanobis2 = 0.0;  ///< its squared Mahalanobis distance from the belief
};

/// The Kalman update of the belief (`X_WB`, `covariance`) with `measurement` (the measurement
/// model is the identity, the heading difference wrapped). A measurement farther than `gate`
/// (squared Mahalanobis distance; 16.3 keeps 99.9 % of true ones with 3 degrees of freedom) is
/// not used: a wrong hypothesis of an ambiguous view, or a misread tag.
PoseBelief FusePoseMeasurement(const Pose2& X_WB, const Eigen::Matrix3d& covariance,
                               const PoseMeasurement& measurement, double gate = 16.3);

}  // namespace vantage::localization
