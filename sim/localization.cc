#include "vantage/sim/localization.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "vantage/core/error.h"
#include "vantage/core/random.h"

namespace vantage::sim {

DeadReckoning StartDeadReckoning(const Pose2& X_WB, std::uint64_t seed) {
  DeadReckoning state;
  state.X_WB = X_WB;
  state.rng_state = Mix64(seed ^ 0x6F646F6D65747279ull);  // "odometry": apart from other streams
  return state;
}

DeadReckoning IntegrateOdometry(const DeadReckoning& state, const Pose2& X_WB_before,
                                const Pose2& X_WB_after, const OdometryNoise& noise) {
  ValidateOdometryNoise(noise);
  DeadReckoning next = state;
  // The true increment, in the base frame at the step's start.
  const Eigen::Rotation2Dd R_BW(-X_WB_before.theta);
  const Vector2 d_B = R_BW * (X_WB_after.position() - X_WB_before.position());
  const double turn = WrapAngle(X_WB_after.theta - X_WB_before.theta);
  const double s = d_B.norm();
  // Independent increments with variances in proportion to distance and angle: a path's error
  // is the same however finely it is stepped.
  const double sigma_t = noise.translation_sigma * std::sqrt(s);
  const double sigma_r =
      std::sqrt(noise.heading_sigma_per_metre * noise.heading_sigma_per_metre * s +
                noise.heading_sigma_per_radian * noise.heading_sigma_per_radian * std::abs(turn));
  const double n1 = NextGaussian(next.rng_state);
  const double n2 = NextGaussian(next.rng_state);
  const double n3 = NextGaussian(next.rng_state);
  const Vector2 measured_B = (1.0 + noise.scale_bias) * d_B + sigma_t * Vector2(n1, n2);
  const double measured_turn = turn + noise.heading_bias * s + sigma_r * n3;
  // Composed onto the dead-reckoned pose.
  const double theta = state.X_WB.theta;
  const Eigen::Rotation2Dd R_WB(theta);
  const Vector2 d_W = R_WB * measured_B;
  next.X_WB = {state.X_WB.x + d_W.x(), state.X_WB.y + d_W.y(), WrapAngle(theta + measured_turn)};
  // P <- F P F^T + G Q G^T, F the Jacobian in the pose, G in the increment.
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = -d_W.y();
  F(1, 2) = d_W.x();
  Eigen::Matrix3d G = Eigen::Matrix3d::Identity();
  G.topLeftCorner<2, 2>() = R_WB.toRotationMatrix();
  const Eigen::Vector3d q(sigma_t * sigma_t, sigma_t * sigma_t, sigma_r * sigma_r);
  next.covariance = F * state.covariance * F.transpose() + G * q.asDiagonal() * G.transpose();
  return next;
}

std::vector<RangeReading> MeasureRanges(const Vector2& p_WR, const std::vector<Vector2>& beacons,
                                        const Region& region, const RangingConfig& config,
                                        std::uint64_t& rng_state) {
  ValidateRanging(config, 0, std::numeric_limits<double>::infinity());
  std::vector<RangeReading> readings;
  for (size_t b = 0; b < beacons.size(); ++b) {
    const double distance = (beacons[b] - p_WR).norm();
    if (distance > config.max_range || !HasLineOfSight(region, p_WR, beacons[b])) continue;
    // The time of flight, with its noise, times the speed of sound: the range's noise in m.
    const double time_of_flight = distance / config.speed_of_sound;
    double sum = 0.0;
    for (int k = 0; k < config.pings; ++k) {
      const double heard =
          time_of_flight + config.sigma / config.speed_of_sound * NextGaussian(rng_state);
      sum += std::max(0.0, heard * config.speed_of_sound);
    }
    readings.push_back(
        RangeReading{static_cast<int>(b), beacons[b], sum / config.pings, config.pings});
  }
  return readings;
}

}  // namespace vantage::sim
