#pragma once

/// @file
/// A tracker per target fusing the pose estimates of every camera: a Kalman filter on the planar
/// state (x, y, vx, vy, phi, omega) with a white-acceleration motion model (Bar-Shalom, Li and
/// Kirubarajan, "Estimation with Applications to Tracking and Navigation", 2001, sec. 6.2), the
/// facing angle wrapped. An image may explain a target by several pose hypotheses (the planar
/// ambiguity, target_pose.h); the tracker weighs each by its image likelihood times its agreement
/// with the prediction and collapses the weighted per-hypothesis updates into one Gaussian
/// (a Gaussian-sum update, as in probabilistic data association: the same book, sec. 3.4). A
/// tracked target therefore does not flip to the wrong hypothesis of an ambiguous frame, and an
/// ambiguous frame moves the estimate less. Measurements far outside the prediction are gated
/// out; a track predicts through missed frames and reports its uncertainty.
///
/// A camera on a robot that localizes itself sees every target through its own pose error. That
/// error persists from frame to frame, so it is kept apart from the image noise (a Schmidt or
/// "consider" treatment: Bar-Shalom et al., sec. 5.6; Simon, "Optimal State Estimation", 2006,
/// sec. 7.5): a track carries the pose covariance of the camera whose frame it follows, which
/// widens its reported covariance and its gate but does not slow the filter on that camera's
/// next frames, since the error there cancels. A measurement from another camera is weighed
/// against the track with both cameras' pose covariances, so the better-localized robot counts
/// more.
///
/// Pure functions over a plain state, like the world (sim/world.h): the same state and
/// measurements always give the same result. Frames: W world; phi is G's x axis in W.

#include <vector>

#include <Eigen/Core>

#include "vantage/core/geometry.h"
#include "vantage/vision/target_pose.h"

namespace vantage::vision {

/// Tracker settings. Plain copyable value; checked by every tracker function.
struct TrackerConfig {
  /// Standard deviation of the targets' random acceleration, as white noise (m s^-2 per
  /// sqrt(Hz)). Larger follows sharp manoeuvres faster and smooths noise less; people walking
  /// and turning: 0.5-2. > 0.
  double acceleration_noise = 1.0;
  /// The same for the facing angle (rad s^-2 per sqrt(Hz)). Larger follows quick turns, smooths
  /// the facing less. > 0.
  double angular_acceleration_noise = 2.0;
  /// Standard deviations added to every measurement (m, rad), for what the image fit's covariance
  /// leaves out (libapriltag's corner bias, calibration error, a body that is not rigid). Larger
  /// trusts single frames less. >= 0.
  double position_floor = 0.01;
  double facing_floor = 0.005;  ///< see position_floor (rad). >= 0.
  /// A measurement whose every hypothesis lies beyond this squared Mahalanobis distance of the
  /// prediction is rejected (chi-square, 3 degrees of freedom: 16.3 keeps 99.9 % of true ones).
  /// Smaller rejects more outliers and more true measurements after a surprise. > 0.
  double gate = 16.3;
  /// After this many consecutive rejected measurements the track restarts from the next one (the
  /// target really moved, e.g. after an occlusion). >= 1.
  int restart_after_rejections = 3;
  /// A track not updated for this long (s) is lost: it keeps predicting, and the next
  /// measurement restarts it instead of being gated. > 0.
  double lost_after = 1.0;
  /// Standard deviations of a new track's velocity (m/s) and facing rate (rad/s), which one
  /// measurement does not observe. > 0.
  double initial_speed_sigma = 1.0;
  double initial_rate_sigma = 1.0;  ///< see initial_speed_sigma (rad/s). > 0.
};

/// The filter of one target. Plain value.
struct TargetTrack {
  int target_id = 0;  ///< the target
  double time = 0.0;  ///< time of the state (s)
  /// State (x, y, vx, vy, phi, omega) in W (m, m/s, rad, rad/s); phi in (-pi, pi].
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
  /// Covariance of x (SI units squared).
  Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Identity();
  double last_update_time = 0.0;  ///< time of the last accepted measurement (s)
  /// The camera of the last accepted measurement, whose pose error the track shares.
  int camera_id = 0;
  /// Covariance of (x, y, phi) (m^2, m rad, rad^2) that the cameras' pose errors put into the
  /// state, on top of P: persistent, so no later frame of the same camera averages it away.
  /// Zero when every camera knows its pose.
  Eigen::Matrix3d pose_covariance = Eigen::Matrix3d::Zero();
  int updates = 0;            ///< accepted measurements since the track (re)started
  int rejections_in_row = 0;  ///< consecutive rejected measurements
};

/// All tracks, in increasing target id. Plain value.
struct TrackerState {
  std::vector<TargetTrack> tracks;  ///< one per target ever measured
};

/// One pose hypothesis of a measurement in W. Plain value.
struct PlanarHypothesis {
  PlanarEstimate estimate;      ///< (x, y, phi) in W with covariance
  double log_likelihood = 0.0;  ///< image log-likelihood, comparable within one measurement
};

/// One camera's estimate of one target at one time. Plain value.
struct TargetMeasurement {
  int target_id = 0;  ///< the target
  int camera_id = 0;  ///< the camera (robot) that saw it, for the outcome report
  double time = 0.0;  ///< capture time (s)
  std::vector<PlanarHypothesis> hypotheses;  ///< at least one
  /// Covariance of (x, y, phi) in W (m^2, m rad, rad^2) that the camera's own pose uncertainty
  /// adds to every hypothesis (its robot's localization carried to the target, e.g. by
  /// CameraPoseCovariance). Unlike the hypotheses' covariances it persists over the camera's
  /// frames. Zero when the camera knows its pose. Symmetric positive semi-definite.
  Eigen::Matrix3d pose_covariance = Eigen::Matrix3d::Zero();
};

/// The covariance of (x, y, phi) in W that a robot's uncertain base pose puts into what its
/// camera sees at p_WG: p_WG = p_WB + R(theta_B) p_BG and phi_W = theta_B + phi_B carried to
/// first order in the base's (x, y, theta). `X_WB` is where the robot believes it is (m, rad),
/// `covariance_B` the covariance of that belief (m^2, m rad, rad^2); the pan encoder is exact.
Eigen::Matrix3d CameraPoseCovariance(const Pose2& X_WB, const Eigen::Matrix3d& covariance_B,
                                     const Vector2& p_WG);

/// A measurement from an image's observation of a target, seen by a camera at X_WC.
/// @throws InputError as PlanarPoseInWorld, or when the observation has no hypothesis.
TargetMeasurement MeasurementFromObservation(const TargetObservation& observation,
                                             const Eigen::Isometry3d& X_WC, double time,
                                             int camera_id = 0);

/// What the tracker did with one measurement.
struct MeasurementOutcome {
  int target_id = 0;          ///< TargetMeasurement::target_id
  int camera_id = 0;          ///< TargetMeasurement::camera_id
  bool accepted = false;      ///< used to update (or start) the track
  bool started = false;       ///< started or restarted the track
  double mahalanobis2 = 0.0;  ///< squared distance of the likeliest hypothesis (0 on start)
  int best_hypothesis = 0;    ///< index of the hypothesis with the largest weight
  double best_weight = 1.0;   ///< its weight in [0, 1]
};

/// The next tracker state and what happened to each measurement, in their order.
struct TrackerUpdateResult {
  TrackerState state;                        ///< tracks after the measurements
  std::vector<MeasurementOutcome> outcomes;  ///< one per measurement
};

/// The track predicted to `time` (s) with no measurement.
/// @throws InputError when time is before the track's time, or for a bad config.
TargetTrack PredictTrack(const TargetTrack& track, double time, const TrackerConfig& config);

/// Applies measurements in their order (measurements of one time from several cameras may come
/// in any order; times must not decrease per target): each one's target is predicted to the
/// measurement time, then updated (or started, restarted, or the measurement rejected).
/// @throws InputError for a bad config, a measurement without hypotheses or with a non-finite or
/// non-positive-definite covariance, or a time before its track's.
TrackerUpdateResult UpdateTracker(const TrackerState& state,
                                  const std::vector<TargetMeasurement>& measurements,
                                  const TrackerConfig& config);

/// A target's tracked estimate at one time. Plain value.
struct TrackedTarget {
  int target_id = 0;           ///< the target
  Pose2 pose;                  ///< position (m) and facing phi (rad) in W
  Vector2 velocity{0.0, 0.0};  ///< m/s in W
  double facing_rate = 0.0;    ///< rad/s
  /// Covariance of (x, y, phi) (m^2, m rad, rad^2), the cameras' pose errors included.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double since_update = 0.0;  ///< time since the last accepted measurement (s)
  bool lost = false;          ///< not updated for TrackerConfig::lost_after
};

/// Every track predicted to `time` (s), in increasing target id.
/// @throws InputError as PredictTrack.
std::vector<TrackedTarget> TrackedTargets(const TrackerState& state, double time,
                                          const TrackerConfig& config);

}  // namespace vantage::vision
