#pragma once

/// @file
/// How robots localize themselves, as the paper's Millibots do (Appendix A): dead reckoning from
/// odometry, corrected by ultrasonic ranges to beacons that ping one at a time. The values of a
/// scenario's localization; the simulation of odometry and ranging is in vantage/sim, the
/// maximum-likelihood position of eq. (6) in vantage/localization.

namespace vantage {

/// The noise of a robot's odometry (wheel encoders, or a gyro for the heading). The increments
/// of each step are perturbed independently, with variances proportional to the distance driven
/// and the angle turned, so the error of a path does not depend on how finely it is stepped.
struct OdometryNoise {
  /// Standard deviation of the position error, along each axis of the base, after driving 1 m
  /// (m/sqrt(m); after d metres it is this times sqrt(d)). Wheel slip and encoder resolution;
  /// 0.02 is a small differential-drive robot on a hard floor. >= 0.
  double translation_sigma = 0.02;
  /// Standard deviation of the heading error after driving 1 m (rad/sqrt(m)): unequal wheel
  /// slip turns the robot as it drives. >= 0.
  double heading_sigma_per_metre = 0.01;
  /// Standard deviation of the heading error after turning 1 rad (rad/sqrt(rad)). >= 0.
  double heading_sigma_per_radian = 0.02;
  /// Systematic error of the distance: odometry reads (1 + scale_bias) times the distance driven
  /// (a wheel radius off by that fraction). Unknown to the estimator, so it shows as drift.
  /// In (-1, 1).
  double scale_bias = 0.0;
  /// Systematic heading drift per metre driven (rad/m, counter-clockwise; unequal wheel radii).
  /// Unknown to the estimator. Finite.
  double heading_bias = 0.0;
};

/// The ultrasonic ranging of the paper's localization: a beacon emits an RF pulse and an
/// ultrasonic pulse together; a robot's range to it is the ultrasound's time of flight times the
/// speed of sound, averaged over `pings` pulses. The team leader schedules the pings one at a
/// time (PingScheduleDuration), each in a slot long enough for the farthest echo to arrive.
struct RangingConfig {
  /// Standard deviation of one ping's range (m). Larger: each fix pulls the estimate less. >= 0.
  double sigma = 0.02;
  /// Pings averaged per beacon and period (the paper's k); the mean's standard deviation is
  /// sigma / sqrt(pings). More: better ranges, a longer schedule. >= 1.
  int pings = 3;
  /// The longest range heard (m): beyond it, or with a wall or obstacle between, a beacon gives
  /// no range. It also sets the slot length. > 0.
  double max_range = 8.0;
  /// Speed of sound (m/s): 343 at 20 degrees C. > 0.
  double speed_of_sound = 343.0;
  /// Silence after each slot's farthest echo (s) before the next ping, so late reflections do
  /// not reach the next slot. >= 0.
  double slot_margin = 0.01;
};

/// The length of one ping's slot (s): the time of flight over max_range plus the margin.
double PingSlot(const RangingConfig& config);

/// How long the leader's ping schedule takes for `beacons` beacons (s): each beacon's pings in
/// slots of their own, one after the other (no two pings in the air at once).
double PingScheduleDuration(int beacons, const RangingConfig& config);

/// @throws InputError naming the field and its value when a noise is negative or not finite,
/// or a bias is out of range.
void ValidateOdometryNoise(const OdometryNoise& noise);

/// @throws InputError naming the field and its value (sigma < 0, pings < 1, max_range,
/// speed_of_sound <= 0, slot_margin < 0, not finite), or when the schedule for `beacons` beacons
/// is longer than `period` (s), naming both.
void ValidateRanging(const RangingConfig& config, int beacons, double period);

}  // namespace vantage
