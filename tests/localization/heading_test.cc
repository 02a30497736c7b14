// Tests of the heading from the track between fixes (localization/heading.cc): exact fixes and
// odometry give the heading error exactly, the stated variance is the estimate's over seeded
// noise, short drives give nothing, and the correction is a scalar Kalman update with a gate.

#include "vantage/localization/heading.h"

#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>

#include "vantage/core/random.h"

namespace vantage::localization {
namespace {

Vector2 Rotated(double angle, const Vector2& v) { return Eigen::Rotation2Dd(angle) * v; }

// A robot whose believed heading is `error` off drives 2 m in any direction: its odometry's
// displacement is the true one turned by the error, and the estimate is the error itself.
TEST(HeadingTest, ExactFixesGiveTheHeadingError) {
  for (double error : {-0.3, -0.01, 0.0, 0.002, 0.2}) {
    for (double direction : {0.0, 1.0, -2.5, 3.1}) {
      const PositionFix from{{1.0, -2.0}, Eigen::Matrix2d::Identity() * 1e-8};
      const Vector2 d_W = 2.0 * Vector2(std::cos(direction), std::sin(direction));
      const PositionFix to{from.p_W + d_W, Eigen::Matrix2d::Identity() * 1e-8};
      const HeadingErrorEstimate e = HeadingErrorFromFixes(from, to, Rotated(error, d_W), 0.0);
      ASSERT_TRUE(e.usable);
      EXPECT_NEAR(e.error, error, 1e-12) << direction;
      EXPECT_NEAR(e.variance, 2e-8 / 4.0, 1e-15);  // across-track 2e-8 m^2 over 2 m squared
    }
  }
}

// Fixes with 5 cm and 3 cm of noise (correlated), odometry with 2 cm across the track, over a
// 1.5 m drive: over 20000 seeded trials the estimates' spread is the stated variance (within
// 5 %) and their mean the true error (within 3 standard errors).
TEST(HeadingTest, TheVarianceIsTheEstimatesSpread) {
  Eigen::Matrix2d C1, C2;
  C1 << 0.0025, 0.0006, 0.0006, 0.0016;
  C2 << 0.0009, -0.0003, -0.0003, 0.0025;
  const Eigen::Matrix2d L1 = C1.llt().matrixL(), L2 = C2.llt().matrixL();
  const double odometry_variance = 0.02 * 0.02, error = 0.05;
  const Vector2 p1(0.0, 0.0), d_W = 1.5 * Vector2(std::cos(0.7), std::sin(0.7));
  std::uint64_t rng = Mix64(31);
  double sum = 0.0, sum2 = 0.0, stated = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const PositionFix from{p1 + L1 * Vector2(NextGaussian(rng), NextGaussian(rng)), C1};
    const PositionFix to{p1 + d_W + L2 * Vector2(NextGaussian(rng), NextGaussian(rng)), C2};
    const Vector2 across = Vector2(-d_W.y(), d_W.x()).normalized();
    const Vector2 odometry =
        Rotated(error, d_W + std::sqrt(odometry_variance) * NextGaussian(rng) * across);
    const HeadingErrorEstimate e = HeadingErrorFromFixes(from, to, odometry, odometry_variance);
    ASSERT_TRUE(e.usable);
    sum += e.error;
    sum2 += e.error * e.error;
    stated += e.variance;
  }
  const double mean = sum / n, variance = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, error, 3.0 * std::sqrt(variance / n));
  EXPECT_NEAR(variance, stated / n, 0.05 * stated / n);
}

// A drive shorter than 5 standard deviations of its across-track noise tells no angle.
TEST(HeadingTest, AShortDriveTellsNothing) {
  const PositionFix from{{0.0, 0.0}, Eigen::Matrix2d::Identity() * 0.01};  // 10 cm
  const PositionFix to{{0.6, 0.0}, Eigen::Matrix2d::Identity() * 0.01};
  // sqrt(0.02) = 0.141 m across: 0.6 m is 4.2 sigma.
  EXPECT_FALSE(HeadingErrorFromFixes(from, to, {0.6, 0.0}, 0.0).usable);
  const PositionFix farther{{0.8, 0.0}, Eigen::Matrix2d::Identity() * 0.01};
  EXPECT_TRUE(HeadingErrorFromFixes(from, farther, {0.8, 0.0}, 0.0).usable);
  EXPECT_FALSE(HeadingErrorFromFixes(from, from, {0.0, 0.0}, 0.0).usable);
}

// The update weighs belief and estimate by their variances, and rejects an estimate 4 sigma out.
TEST(HeadingTest, TheCorrectionIsAKalmanUpdateWithAGate) {
  HeadingErrorEstimate e;
  e.usable = true;
  e.error = 0.03;
  e.variance = 0.0003;
  const HeadingBelief b = CorrectHeading(1.0, 0.0001, e);
  EXPECT_TRUE(b.corrected);
  EXPECT_NEAR(b.theta, 1.0 - 0.25 * 0.03, 1e-15);
  EXPECT_NEAR(b.variance, 0.75 * 0.0001, 1e-15);
  // Across +-pi the heading wraps.
  EXPECT_NEAR(CorrectHeading(-M_PI + 0.001, 0.0001, e).theta, M_PI - 0.0065, 1e-12);
  e.error = 0.081;  // 4.05 sigma of sqrt(0.0004) = 0.02
  const HeadingBelief gated = CorrectHeading(1.0, 0.0001, e);
  EXPECT_FALSE(gated.corrected);
  EXPECT_EQ(gated.theta, 1.0);
  EXPECT_EQ(gated.variance, 0.0001);
  e.usable = false;
  EXPECT_FALSE(CorrectHeading(1.0, 0.0001, e).corrected);
}

}  // namespace
}  // namespace vantage::localization
