// Tests of the proximity sensor (sim/proximity.h): what it reports (range, walls and obstacles,
// absent targets), its seeded errors, and its configuration check.

#include "vantage/sim/proximity.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/input_error.h"
#include "vantage/io/scenario_io.h"
#include "vantage/model/body_frames.h"
#include "vantage/sim/world.h"

namespace vantage::sim {
namespace {

using ::testing::HasSubstr;

// A 10 m x 10 m room with a box at x in [2, 3], y in [1, 3]; a robot at the origin; target 1 at
// (1, 0) walking +x, target 2 behind the box from the robot at (4, 3.5), target 3 at (-4, 0)
// (out of a 3 m range), target 4 entering later.
Scenario Scene() {
  return ParseScenario(
      "region:\n"
      "  boundary: [[-5, -5], [5, -5], [5, 5], [-5, 5]]\n"
      "  obstacles:\n"
      "    - polygon: [[2, 1], [3, 1], [3, 3], [2, 3]]\n"
      "parameters: {rate: 10, duration: 5, seed: 3}\n"
      "robots:\n"
      "  - {id: 1, start: [0, 0, 0]}\n"
      "targets:\n"
      "  - {id: 1, tags: {front: 0}, trajectory: {type: constant_velocity, start: [1, 0], "
      "velocity: [0.4, 0]}}\n"
      "  - {id: 2, tags: {front: 1}, trajectory: {type: constant_velocity, start: [2.6, 3.5], "
      "velocity: [0, 0]}}\n"
      "  - {id: 3, tags: {front: 2}, trajectory: {type: constant_velocity, start: [-4, 0], "
      "velocity: [0, 0]}}\n"
      "  - {id: 4, tags: {front: 3}, trajectory: {type: constant_velocity, start: [0, 1.5], "
      "velocity: [0, 0], enter_time: 2}}\n",
      "proximity_test.yaml");
}

TEST(Proximity, ReportsTheBodiesInRangeAndInSight) {
  const Scenario s = Scene();
  const GroundTruth truth = MakeGroundTruth(s, StartWorld(s));
  ProximityConfig exact;
  exact.position_sigma = 0.0;
  exact.velocity_sigma = 0.0;
  const std::vector<ProximityDetection> seen = SenseProximity(s, truth, 0, exact, 1);
  // Target 2 is behind the box, 3 is 4 m away, 4 has not entered.
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_NEAR(seen[0].p_W.x(), 1.0, 1e-12);
  EXPECT_NEAR(seen[0].p_W.y(), 0.0, 1e-12);
  EXPECT_NEAR(seen[0].v_W.x(), 0.4, 1e-12);
  EXPECT_NEAR(seen[0].radius, FootprintRadius(s.targets[0].body), 1e-12);

  ProximityConfig far = exact;
  far.range = 4.5;
  EXPECT_EQ(SenseProximity(s, truth, 0, far, 1).size(), 2u);  // target 3 now, never 2
  const GroundTruth later = MakeGroundTruth(s, WorldAt(s, 2.5));
  EXPECT_EQ(SenseProximity(s, later, 0, exact, 1).size(), 2u);  // target 4 has come in
  ProximityConfig off = exact;
  off.range = 0.0;
  EXPECT_TRUE(SenseProximity(s, truth, 0, off, 1).empty());
}

TEST(Proximity, ErrorsAreSeededWithTheStatedSpread) {
  const Scenario s = Scene();
  const GroundTruth truth = MakeGroundTruth(s, StartWorld(s));
  const ProximityConfig config;  // 0.03 m, 0.05 m/s
  const auto a = SenseProximity(s, truth, 0, config, 99);
  const auto b = SenseProximity(s, truth, 0, config, 99);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].p_W, b[0].p_W);
  EXPECT_EQ(a[0].v_W, b[0].v_W);
  double sum = 0.0, sum2 = 0.0, sum_v2 = 0.0;
  const int n = 4000;
  for (int seed = 0; seed < n; ++seed) {
    const ProximityDetection d = SenseProximity(s, truth, 0, config, seed)[0];
    sum += d.p_W.x() - 1.0;
    sum2 += (d.p_W - Vector2(1.0, 0.0)).squaredNorm();
    sum_v2 += (d.v_W - Vector2(0.4, 0.0)).squaredNorm();
  }
  EXPECT_NEAR(sum / n, 0.0, 0.003);
  EXPECT_NEAR(std::sqrt(sum2 / (2 * n)), config.position_sigma, 0.002);
  EXPECT_NEAR(std::sqrt(sum_v2 / (2 * n)), config.velocity_sigma, 0.003);
}

TEST(Proximity, BadConfigurationAndTruthAreNamed) {
  const Scenario s = Scene();
  const GroundTruth truth = MakeGroundTruth(s, StartWorld(s));
  ProximityConfig c;
  c.range = -1.0;
  EXPECT_THAT(test::InputErrorOf([&] { Validate(c); }),
              HasSubstr("proximity range is -1 m, must be >= 0"));
  c = ProximityConfig{};
  c.position_sigma = NAN;
  EXPECT_THAT(test::InputErrorOf([&] { Validate(c); }), HasSubstr("position_sigma is nan"));
  EXPECT_THAT(test::InputErrorOf([&] { SenseProximity(s, truth, 3, ProximityConfig{}, 1); }),
              HasSubstr("no robot at index 3"));
  GroundTruth other = truth;
  other.targets.pop_back();
  EXPECT_THAT(test::InputErrorOf([&] { SenseProximity(s, other, 0, ProximityConfig{}, 1); }),
              HasSubstr("the truth has 1 robots and 3 targets"));
}

}  // namespace
}  // namespace vantage::sim
