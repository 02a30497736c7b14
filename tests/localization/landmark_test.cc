// Tests of a robot's pose from a surveyed landmark (localization/landmark.cc): a sighting made
// from a wrong belief gives the true pose, the covariance is the map's first-order one, and the
// fusion is a gated Kalman update on (x, y, heading).

#include "vantage/localization/landmark.h"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

namespace vantage::localization {
namespace {

Eigen::Isometry2d Iso(const Pose2& X) {
  Eigen::Isometry2d out = Eigen::Isometry2d::Identity();
  out.linear() = Eigen::Rotation2Dd(X.theta).toRotationMatrix();
  out.translation() = X.position();
  return out;
}
Pose2 AsPose(const Eigen::Isometry2d& X) {
  return Pose2{X.translation().x(), X.translation().y(),
               std::atan2(X.linear()(1, 0), X.linear()(0, 0))};
}

// A robot believes it is 0.3 m and 0.1 rad off: its camera sees the landmark where the belief
// puts it (X_WB_believed X_BV, X_BV measured from the true pose), and the measurement undoes
// that: the true pose, to rounding.
TEST(LandmarkTest, ASightingFromAWrongBeliefGivesTheTruePose) {
  const Pose2 X_WV{2.0, -1.98, M_PI / 2};
  for (const Pose2& X_WB_true : {Pose2{-1.0, 3.0, -M_PI / 2}, Pose2{4.0, 1.0, 2.5}}) {
    const Pose2 X_WB_believed{X_WB_true.x + 0.3, X_WB_true.y - 0.2, X_WB_true.theta + 0.1};
    const Eigen::Isometry2d X_BV = Iso(X_WB_true).inverse() * Iso(X_WV);
    const Pose2 seen = AsPose(Iso(X_WB_believed) * X_BV);
    const PoseMeasurement m =
        BasePoseFromLandmark(X_WV, seen, Eigen::Matrix3d::Identity() * 1e-4, X_WB_believed);
    EXPECT_NEAR(m.X_WB.x, X_WB_true.x, 1e-12);
    EXPECT_NEAR(m.X_WB.y, X_WB_true.y, 1e-12);
    EXPECT_NEAR(WrapAngle(m.X_WB.theta - X_WB_true.theta), 0.0, 1e-12);
  }
}

// The covariance is J C J^T with J the numerical derivative of the map in the seen pose.
TEST(LandmarkTest, TheCovarianceIsTheMapsFirstOrderOne) {
  const Pose2 X_WV{2.0, -1.98, M_PI / 2}, X_WB{-1.0, 2.5, -1.4};
  const Pose2 seen{2.05, -2.1, M_PI / 2 + 0.03};
  Eigen::Matrix3d C;
  C << 4e-4, 1e-4, 2e-5, 1e-4, 9e-4, -3e-5, 2e-5, -3e-5, 1e-4;
  const PoseMeasurement m = BasePoseFromLandmark(X_WV, seen, C, X_WB);
  Eigen::Matrix3d J;
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    // A perturbation of the seen pose in W, the heading turning it about its own place.
    Pose2 plus = seen, minus = seen;
    (k == 0 ? plus.x : k == 1 ? plus.y : plus.theta) += h;
    (k == 0 ? minus.x : k == 1 ? minus.y : minus.theta) -= h;
    const Pose2 a = BasePoseFromLandmark(X_WV, plus, C, X_WB).X_WB;
    const Pose2 b = BasePoseFromLandmark(X_WV, minus, C, X_WB).X_WB;
    J.col(k) = Eigen::Vector3d(a.x - b.x, a.y - b.y, WrapAngle(a.theta - b.theta)) / (2 * h);
  }
  const Eigen::Matrix3d expected = J * C * J.transpose();
  EXPECT_LT((m.covariance - expected).cwiseAbs().maxCoeff(), 1e-6 * expected.norm());
}

// A Kalman update with equal covariances lands half way; one 5 sigma off is not used.
TEST(LandmarkTest, FusionIsAGatedKalmanUpdate) {
  const Eigen::Matrix3d P = Eigen::Vector3d(0.01, 0.04, 0.0025).asDiagonal();
  PoseMeasurement m;
  m.X_WB = Pose2{1.1, 2.2, M_PI - 0.02};
  m.covariance = P;
  const PoseBelief b = FusePoseMeasurement(Pose2{1.0, 2.0, -M_PI + 0.02}, P, m);
  ASSERT_TRUE(b.fused);
  EXPECT_NEAR(b.X_WB.x, 1.05, 1e-12);
  EXPECT_NEAR(b.X_WB.y, 2.1, 1e-12);
  EXPECT_NEAR(std::abs(b.X_WB.theta), M_PI, 1e-12);  // half way across +-pi
  EXPECT_LT((b.covariance - 0.5 * P).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(b.mahalanobis2, 0.01 / 0.02 + 0.04 / 0.08 + 0.0016 / 0.005, 1e-9);
  m.X_WB = Pose2{1.0 + 5.0 * std::sqrt(0.02), 2.0, -M_PI + 0.02};
  const PoseBelief far = FusePoseMeasurement(Pose2{1.0, 2.0, -M_PI + 0.02}, P, m);
  EXPECT_FALSE(far.fused);
  EXPECT_EQ(far.X_WB.x, 1.0);
  EXPECT_NEAR(far.mahalanobis2, 25.0, 1e-9);
}

}  // namespace
}  // namespace vantage::localization
