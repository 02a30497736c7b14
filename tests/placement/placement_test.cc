#include "vantage/placement/placement.h"

#include <cmath>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vantage/core/error.h"

namespace vantage {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::vector<Pose2>& targets, const EvaluationParams& params,
                    const Region& region) {
  try {
    OptimalPlacement(targets, params, region);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

Obstacle Square(double cx, double cy, double half) {
  return MakeObstacle(Polygon{{{cx - half, cy - half},
                               {cx + half, cy - half},
                               {cx + half, cy + half},
                               {cx - half, cy + half}}},
                      1.0, "square");
}

// The reference of the property test: a dense grid, then a local polish of its best few nodes
// that are local maxima of the grid.
LocalMaximum DenseReference(const std::vector<Pose2>& targets, const EvaluationParams& params,
                            const Region& region, double step) {
  const EvaluationGrid grid =
      SampleEvaluation(targets, params, region, BoundingBox(region.boundary), step);
  std::vector<std::pair<double, int>> peaks;
  for (int j = 0; j < grid.ny; ++j) {
    for (int i = 0; i < grid.nx; ++i) {
      const double v = grid.values[j * grid.nx + i];
      bool peak = v > 0.0;
      for (int dj = -1; dj <= 1 && peak; ++dj) {
        for (int di = -1; di <= 1 && peak; ++di) {
          const int a = i + di;
          const int b = j + dj;
          if (a < 0 || b < 0 || a >= grid.nx || b >= grid.ny) continue;
          peak = grid.values[b * grid.nx + a] <= v;
        }
      }
      if (peak) peaks.emplace_back(v, j * grid.nx + i);
    }
  }
  std::sort(peaks.rbegin(), peaks.rend());
  LocalMaximum best{{0.0, 0.0}, 0.0, -1.0};
  for (size_t k = 0; k < std::min<size_t>(peaks.size(), 4); ++k) {
    const Vector2 start = grid.Node(peaks[k].second % grid.nx, peaks[k].second / grid.nx);
    const LocalMaximum m = RefineLocally(start, step, targets, params, region);
    if (m.value > best.value) best = m;
  }
  return best;
}

TEST(PlacementTest, Fig2TargetAtOriginFacingPlusY) {
  const EvaluationParams params{2.0, 0.4, 0.0, 0.0};
  const Placement p = OptimalPlacement({{0.0, 0.0, M_PI / 2}}, params, MakeBoxRegion(-4, -4, 4, 4));
  EXPECT_NEAR(p.p_WC.x(), 0.0, 1e-12);
  EXPECT_NEAR(p.p_WC.y(), 2.0, 1e-12);
  EXPECT_NEAR(p.value, 1.0, 1e-12);
  EXPECT_NEAR(p.aim, -M_PI / 2, 1e-12);  // looking back at the target, along -y
  EXPECT_TRUE(p.unique);
  EXPECT_TRUE(p.closed_form);
  ASSERT_EQ(p.maxima.size(), 1u);
}

TEST(PlacementTest, TheOptimumLeavesRoomForTheRobotsBody) {
  // The closed-form point (0, 2) lies 0.1 m from a box; with a 0.3 m clearance the optimum is
  // the best point at least 0.3 m from it, beside the box's corners (mirror images, so not
  // unique), better than straight in front at (0, 1.8).
  Region region = MakeBoxRegion(-4, -4, 4, 4);
  region.obstacles.push_back(Square(0.0, 2.6, 0.5));
  EvaluationParams params;
  params.clearance = 0.3;
  const std::vector<Pose2> target = {{0.0, 0.0, M_PI / 2}};
  const Placement p = OptimalPlacement(target, params, region);
  EXPECT_FALSE(p.closed_form);
  EXPECT_GE(PointClearance(region, p.p_WC), 0.3 - 1e-6);
  EXPECT_GT(p.value, EvaluateInRegion({0.0, 1.8}, target, params, region));
  EXPECT_LT(p.value, 1.0);
  EXPECT_FALSE(p.unique);
  ASSERT_GE(p.maxima.size(), 2u);
  EXPECT_NEAR(p.maxima[0].p_WC.x(), -p.maxima[1].p_WC.x(), 0.03);
  EXPECT_NEAR(p.maxima[0].p_WC.y(), p.maxima[1].p_WC.y(), 0.03);
}

TEST(PlacementTest, ProfileViewAngleMovesTheOptimumToTheSide) {
  EvaluationParams params;
  params.view_angle = M_PI / 2;
  const Placement p = OptimalPlacement({{1.0, 1.0, M_PI / 2}}, params, MakeBoxRegion(-5, -5, 5, 5));
  EXPECT_NEAR(p.p_WC.x(), 1.0 - 2.0, 1e-12);
  EXPECT_NEAR(p.p_WC.y(), 1.0, 1e-12);
  EXPECT_NEAR(p.value, 1.0, 1e-12);
}

TEST(PlacementTest, Fig3LikeTwoTargetsCombineBelowOne) {
  const EvaluationParams params;
  const std::vector<Pose2> targets = {{-1.0, 0.0, M_PI / 2}, {1.0, 0.5, 2.0}};
  const Region region = MakeBoxRegion(-5, -5, 5, 5);
  const Placement p = OptimalPlacement(targets, params, region);
  EXPECT_TRUE(p.unique);
  EXPECT_FALSE(p.closed_form);
  EXPECT_GT(p.value, 0.5);
  EXPECT_LT(p.value, 0.99);
  // Both targets in front of the camera, on the +y side.
  EXPECT_GT(p.p_WC.y(), 1.0);
  const LocalMaximum reference = DenseReference(targets, params, region, 0.02);
  EXPECT_NEAR(p.value, reference.value, 1e-4);
  EXPECT_NEAR((p.p_WC - reference.p_WC).norm(), 0.0, 1e-2);
  EXPECT_NEAR(p.value, ECombined(p.p_WC, targets, params), 1e-15);
}

TEST(PlacementTest, SymmetricBackToBackTargetsHaveNoSingleMaximum) {
  // One faces +y, one -y: a camera can face neither fully, and the two sides are mirror images.
  const std::vector<Pose2> targets = {{0.0, 0.5, M_PI / 2}, {0.0, -0.5, -M_PI / 2}};
  const Placement p = OptimalPlacement(targets, {}, MakeBoxRegion(-5, -5, 5, 5));
  EXPECT_FALSE(p.unique);
  ASSERT_EQ(p.maxima.size(), 2u);
  EXPECT_NEAR(p.maxima[0].value, p.maxima[1].value, 1e-6);
  EXPECT_NEAR(p.maxima[0].p_WC.x(), -p.maxima[1].p_WC.x(), 1e-3);
  EXPECT_NEAR(std::abs(p.maxima[0].p_WC.x()), 1.963, 2e-3);
  EXPECT_NEAR(p.maxima[0].p_WC.y(), 0.0, 1e-3);
}

TEST(PlacementTest, AsymmetryRestoresUniqueness) {
  const std::vector<Pose2> targets = {{0.0, 0.5, M_PI / 2 + 0.3}, {0.0, -0.5, -M_PI / 2}};
  const Placement p = OptimalPlacement(targets, {}, MakeBoxRegion(-5, -5, 5, 5));
  EXPECT_TRUE(p.unique);
  EXPECT_EQ(p.maxima.size(), 1u);
}

TEST(PlacementTest, ObstacleInFrontForcesASideViewAndBreaksUniqueness) {
  Region region = MakeBoxRegion(-5, -5, 5, 5);
  region.obstacles.push_back(Square(0.0, 2.0, 0.5));
  const std::vector<Pose2> targets = {{0.0, 0.0, M_PI / 2}};
  const Placement p = OptimalPlacement(targets, {}, region);
  EXPECT_FALSE(p.closed_form);
  EXPECT_LT(p.value, 1.0);
  EXPECT_GT(p.value, 0.9);
  EXPECT_TRUE(HasLineOfSight(region, p.p_WC, targets[0].position()));
  // The pillar is centred on the frontal axis: either side is as good.
  EXPECT_FALSE(p.unique);
  ASSERT_EQ(p.maxima.size(), 2u);
  EXPECT_NEAR(p.maxima[0].p_WC.x(), -p.maxima[1].p_WC.x(), 1e-3);
  const LocalMaximum reference = DenseReference(targets, {}, region, 0.02);
  EXPECT_NEAR(p.value, reference.value, 1e-4);
}

TEST(PlacementTest, AHiddenTargetEvaluatesZeroAndTheOptimumLooksThroughTheGap) {
  // The target sits in a walled bay open only to +x.
  Region region = MakeBoxRegion(-5, -5, 5, 5);
  region.obstacles.push_back(
      MakeObstacle(Polygon{{{-1.0, 0.6}, {1.0, 0.6}, {1.0, 0.8}, {-1.0, 0.8}}}, 1.0, "north"));
  region.obstacles.push_back(
      MakeObstacle(Polygon{{{-1.0, -0.8}, {1.0, -0.8}, {1.0, -0.6}, {-1.0, -0.6}}}, 1.0, "south"));
  region.obstacles.push_back(
      MakeObstacle(Polygon{{{-1.2, -0.8}, {-1.0, -0.8}, {-1.0, 0.8}, {-1.2, 0.8}}}, 1.0, "west"));
  const std::vector<Pose2> targets = {{0.0, 0.0, M_PI / 2}};
  EXPECT_EQ(EvaluateInRegion({0.0, 2.0}, targets, {}, region), 0.0);
  const Placement p = OptimalPlacement(targets, {}, region);
  EXPECT_GT(p.p_WC.x(), 1.0);
  EXPECT_TRUE(HasLineOfSight(region, p.p_WC, targets[0].position()));
  EXPECT_GT(p.value, 0.0);
  EXPECT_LT(p.value, 0.9);
  EXPECT_NEAR(p.value, DenseReference(targets, {}, region, 0.02).value, 1e-4);
}

TEST(PlacementTest, FovTermKeepsTheGroupInView) {
  const std::vector<Pose2> targets = {{-1.0, 0.0, M_PI / 2}, {1.0, 0.5, 2.0}};
  const Region region = MakeBoxRegion(-6, -6, 6, 6);
  EvaluationParams params;
  const Placement free_view = OptimalPlacement(targets, params, region);
  const double free_span = AimAtGroup(free_view.p_WC, targets).span;
  params.fov = 0.6 * free_span;
  const Placement p = OptimalPlacement(targets, params, region);
  EXPECT_LE(AimAtGroup(p.p_WC, targets).span, params.fov + 1e-9);
  EXPECT_LT(p.value, free_view.value);
  EXPECT_GT(p.value, 0.0);
  // Farther away, so the pair fits in the narrower view.
  EXPECT_GT((p.p_WC - Vector2(0.0, 0.25)).norm(), (free_view.p_WC - Vector2(0.0, 0.25)).norm());
  EXPECT_NEAR(p.value, DenseReference(targets, params, region, 0.02).value, 1e-4);
}

TEST(PlacementTest, RejectsBadInput) {
  const Region region = MakeBoxRegion(-5, -5, 5, 5);
  EXPECT_THAT(ErrorOf({}, {}, region), HasSubstr("target list is empty"));
  EXPECT_THAT(ErrorOf({{0.0, std::nan(""), 0.0}}, {}, region), HasSubstr("target 1 is (0, nan"));
  EXPECT_THAT(ErrorOf({{0.0, 0.0, 0.0}, {9.0, 0.0, 0.0}}, {}, region),
              HasSubstr("target 2 at (9, 0) is outside the region"));
  Region with_pillar = region;
  with_pillar.obstacles.push_back(Square(2.0, 2.0, 0.5));
  EXPECT_THAT(ErrorOf({{2.1, 1.9, 0.0}}, {}, with_pillar),
              HasSubstr("target 1 at (2.1, 1.9) is inside obstacle 1"));
  EvaluationParams bad;
  bad.sigma = 0.0;
  EXPECT_THAT(ErrorOf({{0.0, 0.0, 0.0}}, bad, region), HasSubstr("sigma is 0"));
  bad = {};
  bad.d_opt = -2.0;
  EXPECT_THAT(ErrorOf({{0.0, 0.0, 0.0}}, bad, region), HasSubstr("d_opt is -2"));
}

TEST(PlacementTest, SampleEvaluationRejectsABadStep) {
  EXPECT_THROW(
      SampleEvaluation({{0, 0, 0}}, {}, MakeBoxRegion(-1, -1, 1, 1), Box2{{-1, -1}, {1, 1}}, 0.0),
      InputError);
}

// A few hundred seeded random cases: the search must find the dense grid's optimum.
TEST(PlacementPropertyTest, MatchesARefinedDenseGrid) {
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> coord(-1.5, 1.5);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::uniform_real_distribution<double> d_opt(1.0, 3.0);
  std::uniform_real_distribution<double> sigma(0.25, 1.0);
  std::uniform_int_distribution<int> count(1, 3);
  const int kCases = 300;
  int non_unique = 0;
  for (int c = 0; c < kCases; ++c) {
    EvaluationParams params;
    params.d_opt = d_opt(rng);
    params.sigma = sigma(rng);
    std::vector<Pose2> targets(count(rng));
    for (Pose2& t : targets) t = {coord(rng), coord(rng), angle(rng)};
    const double half = 1.5 + params.d_opt + 2.0 * params.sigma;
    const Region region = MakeBoxRegion(-half, -half, half, half);
    const Placement p = OptimalPlacement(targets, params, region);
    const LocalMaximum reference = DenseReference(targets, params, region, params.sigma / 8.0);
    SCOPED_TRACE(::testing::Message()
                 << "case " << c << ": " << targets.size() << " targets, d_opt " << params.d_opt
                 << ", sigma " << params.sigma);
    ASSERT_NEAR(p.value, reference.value, 1e-4);
    ASSERT_NEAR(p.value, EvaluateInRegion(p.p_WC, targets, params, region), 1e-15);
    non_unique += !p.unique;
  }
  // Random cases are almost never symmetric.
  EXPECT_LT(non_unique, kCases / 10);
}

}  // namespace
}  // namespace vantage
