#include "vantage/placement/evaluation.h"

#include <cmath>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vantage/core/error.h"

namespace vantage {
namespace {

using ::testing::HasSubstr;

// The paper's eq. (2) written literally with theta_aim = atan2 and cos, for comparison.
double PaperEFacing(const Vector2& p, const Pose2& t, double alpha) {
  const double theta_aim = std::atan2(t.y - p.y(), t.x - p.x());
  return 0.5 * (1.0 - std::cos(theta_aim - t.theta - alpha));
}

TEST(EDistTest, PeaksAtOptimalDistanceAndFallsLikeAGaussian) {
  const Pose2 target{1.0, -2.0, 0.3};
  const double d_opt = 2.0;
  const double sigma = 0.4;
  for (double angle : {0.0, 1.0, 2.5, -2.0}) {
    const Vector2 dir = UnitVector(angle);
    EXPECT_NEAR(EDist(target.position() + d_opt * dir, target, d_opt, sigma), 1.0, 1e-12);
    EXPECT_NEAR(EDist(target.position() + (d_opt + sigma) * dir, target, d_opt, sigma),
                std::exp(-0.5), 1e-12);
    EXPECT_NEAR(EDist(target.position() + (d_opt - 2 * sigma) * dir, target, d_opt, sigma),
                std::exp(-2.0), 1e-12);
  }
}

TEST(EFacingTest, MatchesThePaperFormulaOnRandomPoints) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> coord(-5.0, 5.0);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (int i = 0; i < 500; ++i) {
    const Vector2 p{coord(rng), coord(rng)};
    const Pose2 t{coord(rng), coord(rng), angle(rng)};
    const double alpha = i % 2 ? angle(rng) : 0.0;
    EXPECT_NEAR(EFacing(p, t, alpha), PaperEFacing(p, t, alpha), 1e-12);
  }
}

TEST(EFacingTest, OneWhenTheTargetFacesTheCameraZeroWhenItFacesAway) {
  const Pose2 target{0.0, 0.0, M_PI / 2};  // faces +y
  EXPECT_NEAR(EFacing({0.0, 2.0}, target), 1.0, 1e-15);
  EXPECT_NEAR(EFacing({0.0, -2.0}, target), 0.0, 1e-15);
  EXPECT_NEAR(EFacing({2.0, 0.0}, target), 0.5, 1e-15);
  EXPECT_EQ(EFacing({0.0, 0.0}, target), 0.0);  // no view direction at the target itself
}

TEST(EFacingTest, ViewAngleMovesTheBestBearing) {
  const Pose2 target{0.0, 0.0, M_PI / 2};
  // Left profile: the camera stands at phi + pi/2 = pi from the target, i.e. on -x.
  EXPECT_NEAR(EFacing({-2.0, 0.0}, target, M_PI / 2), 1.0, 1e-15);
  EXPECT_NEAR(EFacing({0.0, 2.0}, target, M_PI / 2), 0.5, 1e-15);
  EXPECT_NEAR(EFacing({2.0, 0.0}, target, M_PI / 2), 0.0, 1e-15);
}

TEST(ETotalTest, IsTheProductOfEq1AndEq2) {
  const EvaluationParams params;  // d_opt 2, sigma 0.4
  const Pose2 target{0.0, 0.0, M_PI / 2};
  EXPECT_NEAR(ETotal({0.0, 2.0}, target, params), 1.0, 1e-15);  // Fig. 2 optimum
  const Vector2 p(1.0, 1.5);
  EXPECT_NEAR(ETotal(p, target, params), EDist(p, target, 2.0, 0.4) * PaperEFacing(p, target, 0.0),
              1e-12);
}

TEST(AimTest, AimAngleIsTheBearingTowardTheTarget) {
  EXPECT_NEAR(AimAngle({0.0, 2.0}, {0.0, 0.0}), -M_PI / 2, 1e-15);
  EXPECT_NEAR(AimAngle({0.0, 0.0}, {-1.0, 0.0}), M_PI, 1e-15);
}

TEST(AimTest, GroupAimCentresTheSmallestArc) {
  // Bearings 170 and -170 degrees: the smallest arc crosses +-180, centred on 180 degrees.
  const Vector2 p(0.0, 0.0);
  const double a = 170.0 * M_PI / 180.0;
  const std::vector<Pose2> targets = {{std::cos(a), std::sin(a), 0.0},
                                      {std::cos(-a), std::sin(-a), 0.0}};
  const GroupAim aim = AimAtGroup(p, targets);
  EXPECT_NEAR(std::abs(aim.aim), M_PI, 1e-12);
  EXPECT_NEAR(aim.span, 20.0 * M_PI / 180.0, 1e-12);

  const std::vector<Pose2> three = {{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {1.0, 1.0, 0.0}};
  const GroupAim aim3 = AimAtGroup(p, three);
  EXPECT_NEAR(aim3.aim, M_PI / 4, 1e-12);
  EXPECT_NEAR(aim3.span, M_PI / 2, 1e-12);
  EXPECT_NEAR(AimAtGroup(p, {three[0]}).span, 0.0, 0.0);
}

TEST(ECombinedTest, IsTheProductOverTargetsWhenTheFovTermIsOff) {
  const EvaluationParams params;
  const std::vector<Pose2> targets = {{-1.0, 0.0, M_PI / 2}, {1.0, 0.5, 2.0}};
  const Vector2 p(-0.4, 1.9);
  EXPECT_NEAR(ECombined(p, targets, params),
              ETotal(p, targets[0], params) * ETotal(p, targets[1], params), 1e-15);
}

TEST(ECombinedTest, FovTermZeroesPointsThatCannotHoldTheGroup) {
  EvaluationParams params;
  const std::vector<Pose2> targets = {{-1.0, 0.0, M_PI / 2}, {1.0, 0.0, M_PI / 2}};
  const Vector2 p(0.0, 2.0);  // sees the pair across 2 atan(1/2) = 53.13 degrees
  const double span = 2.0 * std::atan(0.5);
  const double paper = ECombined(p, targets, params);
  ASSERT_GT(paper, 0.1);
  params.fov = span + 1e-6;
  EXPECT_DOUBLE_EQ(ECombined(p, targets, params), paper);
  params.fov = span - 1e-6;
  EXPECT_EQ(ECombined(p, targets, params), 0.0);
}

TEST(EvaluateInRegionTest, ZeroWhenBlockedOrNotFree) {
  Region region = MakeBoxRegion(-5, -5, 5, 5);
  region.obstacles.push_back(
      MakeObstacle(Polygon{{{-0.5, 0.8}, {0.5, 0.8}, {0.5, 1.2}, {-0.5, 1.2}}}, 1.0, "wall"));
  const EvaluationParams params;
  const std::vector<Pose2> targets = {{0.0, 0.0, M_PI / 2}};
  EXPECT_EQ(EvaluateInRegion({0.0, 2.0}, targets, params, region), 0.0);  // behind the wall
  EXPECT_EQ(EvaluateInRegion({0.0, 1.0}, targets, params, region), 0.0);  // inside the wall
  EXPECT_EQ(EvaluateInRegion({0.0, 6.0}, targets, params, region), 0.0);  // outside S
  const Vector2 side(1.5, 1.3);
  EXPECT_NEAR(EvaluateInRegion(side, targets, params, region), ETotal(side, targets[0], params),
              1e-15);
}

TEST(ValidateTest, NamesTheParameterAndItsValue) {
  auto message = [](EvaluationParams p) {
    try {
      Validate(p);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EvaluationParams p;
  p.sigma = -1.0;
  EXPECT_THAT(message(p), HasSubstr("sigma is -1"));
  p = {};
  p.d_opt = 0.0;
  EXPECT_THAT(message(p), HasSubstr("d_opt is 0"));
  p = {};
  p.sigma = std::nan("");
  EXPECT_THAT(message(p), HasSubstr("sigma is nan"));
  p = {};
  p.d_opt = INFINITY;
  EXPECT_THAT(message(p), HasSubstr("d_opt is inf"));
  p = {};
  p.fov = -0.1;
  EXPECT_THAT(message(p), HasSubstr("fov is -0.1"));
  p = {};
  p.clearance = -0.3;
  EXPECT_THAT(message(p), HasSubstr("clearance is -0.3"));
  EXPECT_EQ(message({}), "no error");
}

TEST(EvaluateInRegionTest, ZeroWhereTheRobotsBodyDoesNotFit) {
  Region region = MakeBoxRegion(-5, -5, 5, 5);
  region.obstacles.push_back(
      MakeObstacle(Polygon{{{-0.5, 2.2}, {0.5, 2.2}, {0.5, 2.6}, {-0.5, 2.6}}}, 1.0, "box"));
  EvaluationParams params;
  params.clearance = 0.3;
  const std::vector<Pose2> targets = {{0.0, 0.0, M_PI / 2}};
  // (0, 2) is free but 0.2 m from the box; (0, 1.85) is 0.35 m from it; (4.8, 0) 0.2 m from a
  // wall.
  EXPECT_EQ(EvaluateInRegion({0.0, 2.0}, targets, params, region), 0.0);
  EXPECT_GT(EvaluateInRegion({0.0, 1.85}, targets, params, region), 0.5);
  EXPECT_EQ(EvaluateInRegion({4.8, 0.0}, {{4.8, -2.0, M_PI / 2}}, params, region), 0.0);
  params.clearance = 0.0;  // the paper's point camera
  EXPECT_NEAR(EvaluateInRegion({0.0, 2.0}, targets, params, region), 1.0, 1e-12);
}

}  // namespace
}  // namespace vantage
