#include "vantage/schedule/transit_density.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vantage/core/error.h"
#include "vantage/schedule/scheduler.h"

namespace vantage {
namespace {

using ::testing::HasSubstr;

double Total(const TransitDensity& d) {
  double sum = 0.0;
  for (double w : d.weight) sum += w;
  return sum;
}

TEST(TransitDensityTest, EntrancesStartWithThePriorAndVisitsFadeWithTheHalfLife) {
  const Region room = MakeBoxRegion(0, 0, 10, 6);
  TransitDensityConfig config;  // 1 m cells, 60 s half-life, prior 2
  const TransitDensity empty = MakeTransitDensity(room, {}, config);
  EXPECT_EQ(empty.nx, 10);
  EXPECT_EQ(empty.ny, 6);
  EXPECT_DOUBLE_EQ(Total(empty), 0.0);

  // A door on the right wall, y in [2, 4]: the prior sits in the last column, rows 2 and 3.
  const TransitDensity door = MakeTransitDensity(room, {{{10, 2}, {10, 4}}}, config);
  EXPECT_NEAR(Total(door), 2.0, 1e-12);
  EXPECT_NEAR(door.weight[2 * 10 + 9] + door.weight[3 * 10 + 9], 2.0, 1e-12);

  // Two targets seen for 0.5 s in cell (3, 1); one more outside the grid is ignored.
  TransitDensity seen = UpdateTransitDensity(door, {{3.5, 1.5}, {3.2, 1.9}, {20, 20}}, 0.5, config);
  EXPECT_NEAR(seen.weight[1 * 10 + 3], 1.0, 1e-12);
  EXPECT_NEAR(Total(seen), 2.0 * std::exp2(-0.5 / 60.0) + 1.0, 1e-12);
  // One half-life later, everything has halved.
  const TransitDensity later = UpdateTransitDensity(seen, {}, 60.0, config);
  EXPECT_NEAR(Total(later), 0.5 * Total(seen), 1e-12);

  config.half_life = 0.0;
  try {
    MakeTransitDensity(room, {}, config);
    FAIL() << "no error for a half-life of 0";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("density half_life is 0 s"));
  }
  EXPECT_THROW(UpdateTransitDensity(seen, {}, 0.0, TransitDensityConfig{}), InputError);
}

TEST(TransitDensityTest, StandbyPointsWatchTheBusyPlacesFromAGoodDistance) {
  // Targets have walked along y = 5 near x = 2 only; a waiting robot covers cells it sees from
  // between d_opt / 2 and d_opt + 2 sigma.
  const Region room = MakeBoxRegion(0, 0, 20, 10);
  TransitDensityConfig config;
  config.entrance_prior = 0.0;
  TransitDensity d = MakeTransitDensity(room, {}, config);
  d = UpdateTransitDensity(d, {{2.5, 5.5}}, 10.0, config);
  EvaluationParams params;  // d_opt 2 m, sigma 0.4 m
  const std::vector<Vector2> points = StandbyPoints(d, room, params, 3, {});
  ASSERT_EQ(points.size(), 1u);  // nothing else is worth a robot
  const double distance = (points[0] - Vector2(2.5, 5.5)).norm();
  EXPECT_GE(distance, 1.0);
  EXPECT_LE(distance, 2.8);
  EXPECT_NEAR(CoveredDensity(d, room, params, points[0]), 10.0, 1e-9);
  EXPECT_DOUBLE_EQ(CoveredDensity(d, room, params, {15.5, 5.5}), 0.0);
  // A camera already watching there leaves nothing to cover.
  EXPECT_TRUE(StandbyPoints(d, room, params, 3, {points[0]}).empty());
}

TEST(TransitDensityTest, BalancedReleasedCamerasWatchSpacedApart) {
  // Six released robots 2 m apart on a line; with a spacing of 6 m, two or three keep watching,
  // never two closer than 6 m.
  const Region hall = MakeBoxRegion(-8, -2, 10, 4);
  TransitDensityConfig dc;
  const TransitDensity density = MakeTransitDensity(hall, {{{-8, -1}, {-8, 1}}}, dc);
  std::vector<RobotState> robots;
  for (int i = 0; i < 6; ++i) {
    RobotState r;
    r.id = i + 1;
    r.pose = {-6.0 + 2.0 * i, 3.0, -M_PI / 2};
    robots.push_back(r);
  }
  TargetEstimate t;
  t.id = 1;
  t.pose = {-6.0, 1.0, 0.0};
  SchedulerConfig config;
  config.policy = Policy::kBalanced;
  const Decision d = Schedule(robots, {t}, hall, config, {}, &density).decision;
  ASSERT_EQ(d.assignments.size(), 1u);
  ASSERT_EQ(d.standby.size(), d.released.size());
  std::vector<Vector2> watching;
  for (const Standby& s : d.standby) {
    EXPECT_FALSE(s.move);  // prepositioning is off by default: they stay where they are
    if (s.watching) watching.push_back(s.p_W);
  }
  ASSERT_GE(watching.size(), 1u);
  EXPECT_LT(watching.size(), d.standby.size());
  for (size_t a = 0; a < watching.size(); ++a) {
    for (size_t b = a + 1; b < watching.size(); ++b) {
      EXPECT_GE((watching[a] - watching[b]).norm(), config.sentinel_spacing);
    }
  }
  // Without a density (the paper, or `vantage schedule`), no standby entries.
  EXPECT_TRUE(Schedule(robots, {t}, hall, config).decision.standby.empty());
  // With prepositioning, a robot far from everything moves toward the door.
  config.preposition = true;
  const Decision moved = Schedule(robots, {t}, hall, config, {}, &density).decision;
  bool any = false;
  for (const Standby& s : moved.standby) any = any || s.move;
  EXPECT_TRUE(any);
}

}  // namespace
}  // namespace vantage
