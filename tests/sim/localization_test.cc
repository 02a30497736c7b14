// Tests of the robots' own sensors (sim/localization.h): dead reckoning that drifts as its noise
// model says (exact without noise, consistent with its covariance, independent of the step
// size, biased as configured) and ranges to beacons (exact without noise, averaged, blocked by
// walls and obstacles, limited in range), and the validation of both configurations.

#include "vantage/sim/localization.h"

#include <cmath>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vantage/core/error.h"

namespace vantage::sim {
namespace {

using ::testing::HasSubstr;

// A path of `steps` poses through a square with rounded corners, turning 2 pi in all: 4 legs
// of 2.5 m and 4 turns of pi/2, each stretch cut into steps of equal length.
std::vector<Pose2> SquarePath(int steps_per_stretch) {
  std::vector<Pose2> path{{0.0, 0.0, 0.0}};
  for (int leg = 0; leg < 4; ++leg) {
    for (int k = 0; k < steps_per_stretch; ++k) {
      Pose2 p = path.back();
      p.x += 2.5 / steps_per_stretch * std::cos(p.theta);
      p.y += 2.5 / steps_per_stretch * std::sin(p.theta);
      path.push_back(p);
    }
    for (int k = 0; k < steps_per_stretch; ++k) {
      Pose2 p = path.back();
      p.theta = WrapAngle(p.theta + 0.5 * M_PI / steps_per_stretch);
      path.push_back(p);
    }
  }
  return path;
}

DeadReckoning Drive(const std::vector<Pose2>& path, const OdometryNoise& noise,
                    std::uint64_t seed) {
  DeadReckoning dr = StartDeadReckoning(path.front(), seed);
  for (size_t k = 1; k < path.size(); ++k) dr = IntegrateOdometry(dr, path[k - 1], path[k], noise);
  return dr;
}

Eigen::Vector3d ErrorOf(const DeadReckoning& dr, const Pose2& truth) {
  return {dr.X_WB.x - truth.x, dr.X_WB.y - truth.y, WrapAngle(dr.X_WB.theta - truth.theta)};
}

TEST(DeadReckoningTest, WithoutNoiseItIsTheTruth) {
  OdometryNoise none;
  none.translation_sigma = none.heading_sigma_per_metre = none.heading_sigma_per_radian = 0.0;
  const std::vector<Pose2> path = SquarePath(7);
  DeadReckoning dr = StartDeadReckoning(path.front(), 3);
  for (size_t k = 1; k < path.size(); ++k) {
    dr = IntegrateOdometry(dr, path[k - 1], path[k], none);
    EXPECT_LT(ErrorOf(dr, path[k]).norm(), 1e-12) << k;
  }
  EXPECT_EQ(dr.covariance, Eigen::Matrix3d::Zero());
  // A holonomic base moves sideways without turning: measured in its own frame, the same.
  const Pose2 a{1.0, 2.0, 0.7}, b{1.0 - 0.3 * std::sin(0.7), 2.0 + 0.3 * std::cos(0.7), 0.7};
  EXPECT_LT(ErrorOf(IntegrateOdometry(StartDeadReckoning(a, 1), a, b, none), b).norm(), 1e-12);
}

// The errors of many seeded robots on the same path have the covariance the dead reckoning
// propagates: the mean NEES of the 3-D error is 3.
TEST(DeadReckoningTest, ItsCovarianceIsTheSpreadOfItsErrors) {
  const OdometryNoise noise;
  const std::vector<Pose2> path = SquarePath(10);
  constexpr int kRuns = 2000;
  double nees = 0.0;
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d covariance;
  for (int run = 0; run < kRuns; ++run) {
    const DeadReckoning dr = Drive(path, noise, 1000 + run);
    const Eigen::Vector3d e = ErrorOf(dr, path.back());
    nees += e.dot(dr.covariance.ldlt().solve(e)) / kRuns;
    spread += e * e.transpose() / kRuns;
    covariance = dr.covariance;
  }
  EXPECT_NEAR(nees, 3.0, 0.25);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(spread(i, i) / covariance(i, i), 1.0, 0.12) << i;
  // The 10 m path drifts by centimetres, as the noise says.
  EXPECT_GT(std::sqrt(covariance(0, 0)), 0.03);
  EXPECT_LT(std::sqrt(covariance(0, 0)), 0.5);
}

// Variances in proportion to distance: the same path in 5 or 100 steps a stretch drifts alike,
// and a straight drive's position variance grows as the distance.
TEST(DeadReckoningTest, TheDriftDoesNotDependOnTheStepSize) {
  const OdometryNoise noise;
  const Eigen::Matrix3d coarse = Drive(SquarePath(5), noise, 1).covariance;
  const Eigen::Matrix3d fine = Drive(SquarePath(100), noise, 1).covariance;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(fine(i, i) / coarse(i, i), 1.0, 0.05) << i;
  OdometryNoise straight;
  straight.heading_sigma_per_metre = straight.heading_sigma_per_radian = 0.0;
  const auto along = [&](double metres) {
    std::vector<Pose2> path;
    for (int k = 0; k <= 50; ++k) path.push_back({metres * k / 50.0, 0.0, 0.0});
    return Drive(path, straight, 7).covariance(0, 0);
  };
  EXPECT_NEAR(along(1.0), 0.02 * 0.02, 1e-12);
  EXPECT_NEAR(along(4.0) / along(1.0), 4.0, 1e-9);
}

TEST(DeadReckoningTest, BiasesDrift) {
  OdometryNoise biased;
  biased.translation_sigma = biased.heading_sigma_per_metre = biased.heading_sigma_per_radian = 0.0;
  biased.scale_bias = 0.05;
  std::vector<Pose2> path;
  for (int k = 0; k <= 20; ++k) path.push_back({0.5 * k, 0.0, 0.0});
  EXPECT_NEAR(Drive(path, biased, 1).X_WB.x, 10.5, 1e-9);  // 10 m read as 10.5
  biased.scale_bias = 0.0;
  biased.heading_bias = 0.01;  // rad/m
  const DeadReckoning dr = Drive(path, biased, 1);
  EXPECT_NEAR(dr.X_WB.theta, 0.1, 1e-9);
  // It turned left as it drove: about 10 m x 0.1 rad / 2 to the side.
  EXPECT_NEAR(dr.X_WB.y, 0.5 * 10.0 * 0.1, 0.03);
}

TEST(RangingTest, RangesAreExactWithoutNoiseAndAveragedWithIt) {
  const Region room = MakeBoxRegion(-5, -5, 5, 5);
  RangingConfig exact;
  exact.sigma = 0.0;
  std::uint64_t rng = 5;
  const std::vector<RangeReading> readings =
      MeasureRanges({1.0, 1.0}, {{4.0, 5.0}, {-2.0, 1.0}}, room, exact, rng);
  ASSERT_EQ(readings.size(), 2u);
  EXPECT_NEAR(readings[0].range, 5.0, 1e-12);
  EXPECT_NEAR(readings[1].range, 3.0, 1e-12);
  EXPECT_EQ(readings[1].beacon, 1);
  EXPECT_EQ(readings[1].samples, 3);
  // The mean of k pings has sigma / sqrt(k).
  RangingConfig noisy;
  noisy.sigma = 0.05;
  noisy.pings = 4;
  double sum = 0.0, squares = 0.0;
  constexpr int kTrials = 20000;
  for (int i = 0; i < kTrials; ++i) {
    const double r = MeasureRanges({0.0, 0.0}, {{3.0, 0.0}}, room, noisy, rng)[0].range;
    sum += r;
    squares += r * r;
  }
  const double mean = sum / kTrials;
  EXPECT_NEAR(mean, 3.0, 0.001);
  EXPECT_NEAR(std::sqrt(squares / kTrials - mean * mean), 0.05 / 2.0, 0.001);
}

TEST(RangingTest, WallsObstaclesAndDistanceSilenceABeacon) {
  const Region room = MakeRegion(
      Polygon{{{-5, -5}, {5, -5}, {5, 5}, {-5, 5}}},
      {MakeObstacle(Polygon{{{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}}}, 1.0, "pillar")});
  RangingConfig config;
  config.max_range = 6.0;
  std::uint64_t rng = 9;
  const std::vector<RangeReading> readings = MeasureRanges(
      {-3.0, 0.0}, {{3.0, 0.0}, {-3.0, 4.0}, {2.9, 4.9}, {0.0, 3.0}}, room, config, rng);
  // Behind the pillar; in view; 6.9 m away; in view.
  ASSERT_EQ(readings.size(), 2u);
  EXPECT_EQ(readings[0].beacon, 1);
  EXPECT_EQ(readings[1].beacon, 3);
}

TEST(LocalizationConfigTest, BadValuesAreNamed) {
  const auto error_of = [](auto f) -> std::string {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  OdometryNoise noise;
  noise.translation_sigma = -0.1;
  EXPECT_THAT(error_of([&] { ValidateOdometryNoise(noise); }),
              HasSubstr("translation_sigma is -0.1 m/sqrt(m)"));
  noise = {};
  noise.scale_bias = 1.5;
  EXPECT_THAT(error_of([&] { ValidateOdometryNoise(noise); }), HasSubstr("scale_bias is 1.5"));
  RangingConfig ranging;
  ranging.pings = 0;
  EXPECT_THAT(error_of([&] { ValidateRanging(ranging, 2, 1.0); }), HasSubstr("pings is 0 (>= 1)"));
  ranging = {};
  ranging.sigma = -1.0;
  EXPECT_THAT(error_of([&] { ValidateRanging(ranging, 2, 1.0); }), HasSubstr("sigma is -1 m"));
  // 8 m / 343 m/s + 10 ms = 33.3 ms a slot; 12 beacons x 3 pings = 1.2 s, more than 1 s.
  ranging = {};
  EXPECT_NEAR(PingSlot(ranging), 8.0 / 343.0 + 0.01, 1e-12);
  EXPECT_THAT(error_of([&] { ValidateRanging(ranging, 12, 1.0); }),
              HasSubstr("the ping schedule (12 beacons x 3 pings x 0.0333236 s slots = 1.19965 s) "
                        "is longer than the period, 1 s"));
  EXPECT_EQ(error_of([&] { ValidateRanging(ranging, 10, 1.0); }), "no error");
}

}  // namespace
}  // namespace vantage::sim
