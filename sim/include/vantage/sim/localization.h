#pragma once

/// @file
/// What a robot's own sensors tell it about where it is (the paper's Appendix A): odometry
/// integrated into a dead-reckoned pose that drifts, and ultrasonic ranges to beacons. Pure
/// functions over plain states that carry their random generator, so runs repeat from a seed.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "vantage/core/geometry.h"
#include "vantage/model/localization.h"

namespace vantage::sim {

/// A robot's dead-reckoned base pose, its uncertainty and its odometry's random state.
struct DeadReckoning {
  /// X_WB as odometry has it: the last fix (or the start) composed with every measured
  /// increment since (m, rad).
  Pose2 X_WB;
  /// Covariance of (x, y, theta) of X_WB against the truth (m^2, m rad, rad^2), propagated with
  /// each increment's noise (first order in the heading). The biases are not in it.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  std::uint64_t rng_state = 0;  ///< the odometry noise's generator (splitmix64)
};

/// Dead reckoning that starts at `X_WB` exactly (a surveyed start), seeded.
DeadReckoning StartDeadReckoning(const Pose2& X_WB, std::uint64_t seed);

/// One step of odometry: the base truly moved from `X_WB_before` to `X_WB_after`; the increment
/// in the base frame (dx, dy, dtheta) is measured with `noise` (each axis of the translation
/// with variance translation_sigma^2 |d|, the heading with heading_sigma_per_metre^2 |d| +
/// heading_sigma_per_radian^2 |dtheta|, the biases added) and composed onto the dead-reckoned
/// pose; the covariance is propagated by the composition's Jacobians. A robot that does not
/// move measures no motion.
/// @throws InputError as ValidateOdometryNoise.
DeadReckoning IntegrateOdometry(const DeadReckoning& state, const Pose2& X_WB_before,
                                const Pose2& X_WB_after, const OdometryNoise& noise);

/// The averaged range from a robot to one beacon.
struct RangeReading {
  int beacon = 0;          ///< index into the beacons measured
  Vector2 p_WU{0.0, 0.0};  ///< where the beacon is (m, W)
  double range = 0.0;      ///< mean of the pings' ranges (m)
  int samples = 0;         ///< pings averaged (RangingConfig::pings)
};

/// The ranges a robot truly at `p_WR` measures to `beacons`: for each beacon within max_range
/// with a clear line of sight (HasLineOfSight: walls and obstacles block ultrasound), the mean of
/// `pings` ranges, each the time of flight times the speed of sound with Gaussian noise of
/// `sigma`, clipped at 0. Advances `rng_state`.
/// @throws InputError as ValidateRanging (with no period limit).
std::vector<RangeReading> MeasureRanges(const Vector2& p_WR, const std::vector<Vector2>& beacons,
                                        const Region& region, const RangingConfig& config,
                                        std::uint64_t& rng_state);

}  // namespace vantage::sim
