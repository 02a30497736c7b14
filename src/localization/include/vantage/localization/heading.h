#pragma once

/// @file
/// A robot's heading from its track: between two position fixes the odometry drives the robot
/// along its believed heading, so the displacement it integrated is the true displacement (the
/// two fixes' difference) turned by the heading error. The angle between the two estimates the
/// error, as a GPS receiver's course over ground corrects a drifting compass. The paper takes the
/// heading from odometry alone (Appendix A); its fixes correct only the position.
///
/// Everything is planar in the world frame W; angles in radians, counter-clockwise.

#include <Eigen/Core>

#include "vantage/core/geometry.h"

namespace vantage::localization {

/// A robot's position after a fix, with its covariance. Plain value.
struct PositionFix {
  Vector2 p_W{0.0, 0.0};                                 ///< position in W (m)
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  ///< of p_W (m^2), symmetric PSD
};

/// The heading error the track shows: believed heading minus true heading (rad) with its
/// variance (rad^2). Plain value.
struct HeadingErrorEstimate {
  bool usable = false;    ///< the displacement is long enough, against its noise, to tell an angle
  double error = 0.0;     ///< believed minus true heading (rad), in (-pi, pi]
  double variance = 0.0;  ///< of `error` (rad^2), first order
};

/// The heading error from two consecutive fixes and the odometry's displacement between them.
///   `previous`, `current`: the fixes (their difference is the true displacement, with both
///     covariances, taken as independent, which overstates the variance when the second fix
///     leaned on dead reckoning from the first);
///   `d_W_odometry`: the displacement dead reckoning integrated between them, in the frame the
///     robot believes (m);
///   `odometry_variance`: the variance of that displacement across its direction (m^2), from
///     the odometry's translation noise.
/// The error taken is the mean over the drive; the heading's own drift between the fixes is
/// left in the dead reckoning's covariance. Not usable when either displacement is shorter
/// than 5 of its standard deviations across its direction (the angle would not be linear).
HeadingErrorEstimate HeadingErrorFromFixes(const PositionFix& previous, const PositionFix& current,
                                           const Vector2& d_W_odometry, double odometry_variance);

/// A heading belief corrected by an estimate of its error (a scalar Kalman update): heading
/// (rad) and its variance (rad^2) after. An estimate whose error lies beyond 4 standard
/// deviations of the two variances together is not used (an outlier, e.g. a fix gone wrong).
struct HeadingBelief {
  double theta = 0.0;      ///< rad, in (-pi, pi]
  double variance = 0.0;   ///< rad^2
  bool corrected = false;  ///< the estimate was used
};
HeadingBelief CorrectHeading(double theta, double variance, const HeadingErrorEstimate& estimate);

}  // namespace vantage::localization
