// Tests of the simulated world (sim/world.h): the trajectory models, robots within their limits,
// obstacles and walls, energy bookkeeping, determinism, ground truth and the conversions.

#include "vantage/sim/world.h"

#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vantage/core/error.h"
#include "vantage/core/geometry.h"
#include "vantage/io/scenario_io.h"
#include "vantage/model/energy.h"
#include "vantage/sim/render_scene.h"

namespace vantage::sim {
namespace {

using ::testing::HasSubstr;

// A 10 m x 10 m room with a 1 m x 2 m box at x in [2, 3], y in [1, 3].
const char* const kRoom =
    "region:\n"
    "  boundary: [[-5, -5], [5, -5], [5, 5], [-5, 5]]\n"
    "  obstacles:\n"
    "    - polygon: [[2, 1], [3, 1], [3, 3], [2, 3]]\n";

Scenario Make(const std::string& sections,
              const std::string& parameters = "parameters: {rate: 10, duration: 20, seed: 3}\n") {
  return ParseScenario(std::string(kRoom) + parameters + sections, "world_test.yaml");
}

// One target with the given trajectory (flow mapping) and optional extra target keys.
Scenario OneTarget(
    const std::string& trajectory, const std::string& extra = "",
    const std::string& parameters = "parameters: {rate: 10, duration: 20, seed: 3}\n") {
  return Make(
      "targets:\n  - id: 7\n    tags: {front: 0}\n    trajectory: " + trajectory + "\n" + extra,
      parameters);
}

// One robot with the given extra keys (flow mapping entries after start).
Scenario OneRobot(const std::string& start, const std::string& keys = "") {
  return Make("robots:\n  - {id: 1, start: " + start + (keys.empty() ? "" : ", " + keys) + "}\n");
}

RobotCommand Velocity(double vx, double vy) {
  RobotCommand c;
  c.robot_id = 1;
  c.velocity_W = {vx, vy};
  return c;
}

// Steps `n` times with the same commands.
WorldState StepMany(WorldState state, const Scenario& s, const std::vector<RobotCommand>& commands,
                    double dt, int n) {
  for (int i = 0; i < n; ++i) state = StepWorld(state, s, commands, dt).first;
  return state;
}

void ExpectSameState(const WorldState& a, const WorldState& b) {
  EXPECT_EQ(a.time, b.time);
  ASSERT_EQ(a.robots.size(), b.robots.size());
  ASSERT_EQ(a.targets.size(), b.targets.size());
  for (size_t i = 0; i < a.robots.size(); ++i) {
    const RobotWorldState& x = a.robots[i];
    const RobotWorldState& y = b.robots[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.base.x, y.base.x);
    EXPECT_EQ(x.base.y, y.base.y);
    EXPECT_EQ(x.base.theta, y.base.theta);
    EXPECT_EQ(x.pan, y.pan);
    EXPECT_EQ(x.velocity_W, y.velocity_W);
    EXPECT_EQ(x.forward_speed, y.forward_speed);
    EXPECT_EQ(x.charge, y.charge);
    EXPECT_EQ(x.distance, y.distance);
    EXPECT_EQ(x.energy, y.energy);
  }
  for (size_t i = 0; i < a.targets.size(); ++i) {
    const TargetState& x = a.targets[i];
    const TargetState& y = b.targets[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.X_WG.x, y.X_WG.x);
    EXPECT_EQ(x.X_WG.y, y.X_WG.y);
    EXPECT_EQ(x.X_WG.theta, y.X_WG.theta);
    EXPECT_EQ(x.velocity, y.velocity);
    EXPECT_EQ(x.leg, y.leg);
    EXPECT_EQ(x.heading, y.heading);
    EXPECT_EQ(x.rng_state, y.rng_state);
  }
}

// --- Targets -------------------------------------------------------------------------------

TEST(WorldTargetTest, ConstantVelocityIsExactAtEveryTime) {
  const Scenario s =
      OneTarget("{type: constant_velocity, start: [-1, 0.5], velocity: [0.3, -0.2]}");
  const Vector2 start(-1.0, 0.5);
  const Vector2 v(0.3, -0.2);
  for (double t : {0.0, 0.1, 2.5, 7.33, 19.0}) {
    const WorldState w = WorldAt(s, t);
    EXPECT_NEAR(w.time, t, 1e-9);
    const TargetState& target = w.targets.at(0);
    EXPECT_EQ(target.id, 7);
    const Vector2 expected = start + w.time * v;
    EXPECT_NEAR(target.X_WG.x, expected.x(), 1e-12) << "t = " << t;
    EXPECT_NEAR(target.X_WG.y, expected.y(), 1e-12) << "t = " << t;
    EXPECT_NEAR(target.X_WG.theta, std::atan2(-0.2, 0.3), 1e-12);
    EXPECT_NEAR((target.velocity - v).norm(), 0.0, 1e-15);
  }
  // Any step length gives the exact position, not an integrated one.
  WorldState w = StartWorld(s);
  for (int i = 0; i < 13; ++i) w = StepWorld(w, s, {}, 0.37).first;
  EXPECT_NEAR(w.targets[0].X_WG.x, start.x() + w.time * v.x(), 1e-12);
  EXPECT_NEAR(w.targets[0].X_WG.y, start.y() + w.time * v.y(), 1e-12);
}

TEST(WorldTargetTest, FixedFacingAndStationaryTargets) {
  const Scenario fixed = OneTarget("{type: constant_velocity, start: [0, 0], velocity: [0.2, 0]}",
                                   "    facing: 1.0\n");
  EXPECT_NEAR(StartWorld(fixed).targets[0].X_WG.theta, 1.0, 1e-15);
  EXPECT_NEAR(WorldAt(fixed, 3.0).targets[0].X_WG.theta, 1.0, 1e-15);
  EXPECT_NEAR(WorldAt(fixed, 3.0).targets[0].X_WG.x, 0.6, 1e-12);
  // A target that does not move faces +x, or its fixed facing.
  const Scenario still = OneTarget("{type: constant_velocity, start: [1, 1], velocity: [0, 0]}");
  const WorldState w = WorldAt(still, 2.0);
  EXPECT_EQ(w.targets[0].X_WG.theta, 0.0);
  EXPECT_EQ(w.targets[0].X_WG.x, 1.0);
  EXPECT_EQ(w.targets[0].velocity.norm(), 0.0);
}

TEST(WorldTargetTest, WaypointsFollowLegsAtTheirSpeedsAndStopAtTheEnd) {
  // Leg 0: (0, 0) -> (2, 0) at 1 m/s (2 s); leg 1: (2, 0) -> (2, -2) at 0.5 m/s (4 s).
  const Scenario s =
      OneTarget("{type: waypoints, start: [0, 0], points: [[2, 0], [2, -2]], speeds: [1.0, 0.5]}");
  const WorldState start = StartWorld(s);
  EXPECT_EQ(start.targets[0].X_WG.theta, 0.0);  // faces its first leg
  EXPECT_NEAR((start.targets[0].velocity - Vector2(1.0, 0.0)).norm(), 0.0, 1e-15);

  const WorldState at1 = WorldAt(s, 1.0);
  EXPECT_NEAR(at1.targets[0].X_WG.x, 1.0, 1e-9);
  EXPECT_NEAR(at1.targets[0].X_WG.y, 0.0, 1e-12);
  EXPECT_NEAR(at1.targets[0].X_WG.theta, 0.0, 1e-12);
  EXPECT_EQ(at1.targets[0].leg, 0);

  const WorldState at3 = WorldAt(s, 3.0);
  EXPECT_NEAR(at3.targets[0].X_WG.x, 2.0, 1e-12);
  EXPECT_NEAR(at3.targets[0].X_WG.y, -0.5, 1e-9);
  EXPECT_NEAR(at3.targets[0].X_WG.theta, -M_PI / 2, 1e-12);
  EXPECT_NEAR((at3.targets[0].velocity - Vector2(0.0, -0.5)).norm(), 0.0, 1e-12);
  EXPECT_EQ(at3.targets[0].leg, 1);

  // At t = 6 it reaches the end and stays there, still facing its last leg.
  for (double t : {6.0, 6.5, 15.0}) {
    const WorldState w = WorldAt(s, t);
    EXPECT_NEAR(w.targets[0].X_WG.x, 2.0, 1e-12) << "t = " << t;
    EXPECT_NEAR(w.targets[0].X_WG.y, -2.0, 1e-9) << "t = " << t;
    EXPECT_NEAR(w.targets[0].X_WG.theta, -M_PI / 2, 1e-12) << "t = " << t;
    EXPECT_EQ(w.targets[0].velocity.norm(), 0.0) << "t = " << t;
    EXPECT_EQ(w.targets[0].leg, 2) << "t = " << t;
  }

  // A step across a waypoint carries the time left into the next leg at its speed:
  // from x = 1.9 at t = 1.9, 0.1 s to the corner, then 0.2 s at 0.5 m/s.
  const auto [after, truth] = StepWorld(WorldAt(s, 1.9), s, {}, 0.3);
  EXPECT_NEAR(after.targets[0].X_WG.x, 2.0, 1e-12);
  EXPECT_NEAR(after.targets[0].X_WG.y, -0.1, 1e-9);
  EXPECT_NEAR(after.targets[0].X_WG.theta, -M_PI / 2, 1e-12);
  EXPECT_NEAR(truth.targets[0].pose.y, -0.1, 1e-9);
}

TEST(WorldTargetTest, WaypointsWithOneSpeedForAllLegs) {
  const Scenario s =
      OneTarget("{type: waypoints, start: [-4, -4], points: [[-4, -1], [-1, -1]], speed: 0.75}");
  const WorldState w = WorldAt(s, 6.0);  // 3 m up in 4 s, then 1.5 m right in 2 s
  EXPECT_NEAR(w.targets[0].X_WG.x, -2.5, 1e-9);
  EXPECT_NEAR(w.targets[0].X_WG.y, -1.0, 1e-12);
  EXPECT_NEAR(w.targets[0].X_WG.theta, 0.0, 1e-12);
  EXPECT_NEAR(w.targets[0].velocity.x(), 0.75, 1e-12);
}

// Positions of a random target at every step for `seconds`.
std::vector<Vector2> RandomPath(const Scenario& s, double seconds, size_t index = 0) {
  std::vector<Vector2> path;
  WorldState w = StartWorld(s);
  const double dt = 1.0 / s.parameters.rate;
  const int steps = static_cast<int>(std::lround(seconds * s.parameters.rate));
  for (int i = 0; i < steps; ++i) {
    w = StepWorld(w, s, {}, dt).first;
    path.push_back(w.targets.at(index).X_WG.position());
  }
  return path;
}

std::string RandomTarget(double manoeuvre, double speed = 0.5) {
  return "{type: random, start: [-3, -3], speed: " + std::to_string(speed) +
         ", heading: 0.3, manoeuvre_index: " + std::to_string(manoeuvre) + "}";
}

TEST(WorldTargetTest, RandomIsReproducibleFromTheSeed) {
  const std::string seed3 = "parameters: {rate: 30, duration: 20, seed: 3}\n";
  const std::string seed4 = "parameters: {rate: 30, duration: 20, seed: 4}\n";
  const Scenario a = OneTarget(RandomTarget(0.5), "", seed3);
  const Scenario b = OneTarget(RandomTarget(0.5), "", seed3);
  const Scenario c = OneTarget(RandomTarget(0.5), "", seed4);
  const std::vector<Vector2> pa = RandomPath(a, 20.0);
  const std::vector<Vector2> pb = RandomPath(b, 20.0);
  const std::vector<Vector2> pc = RandomPath(c, 20.0);
  ASSERT_EQ(pa.size(), 600u);
  for (size_t i = 0; i < pa.size(); ++i) ASSERT_EQ(pa[i], pb[i]) << "step " << i;
  EXPECT_GT((pa.back() - pc.back()).norm(), 0.1);
  // Two identical random targets with different ids walk differently.
  const Scenario two = Make(
      "targets:\n"
      "  - {id: 1, tags: {front: 0}, trajectory: " +
          RandomTarget(0.5) +
          "}\n"
          "  - {id: 2, tags: {front: 1}, trajectory: " +
          RandomTarget(0.5) + "}\n",
      seed3);
  EXPECT_GT((RandomPath(two, 20.0, 0).back() - RandomPath(two, 20.0, 1).back()).norm(), 0.1);
}

TEST(WorldTargetTest, RandomStaysInsideTheRegionAndOutOfObstacles) {
  // Fast and agile, so it meets walls and the box many times in two minutes.
  const Scenario s =
      OneTarget(RandomTarget(1.5, 1.0), "", "parameters: {rate: 30, duration: 120, seed: 11}\n");
  const std::vector<Vector2> path = RandomPath(s, 120.0);
  Box2 seen{path[0], path[0]};
  for (size_t i = 0; i < path.size(); ++i) {
    ASSERT_TRUE(IsFree(s.region, path[i]))
        << "step " << i << " at (" << path[i].x() << ", " << path[i].y() << ")";
    seen.min = seen.min.cwiseMin(path[i]);
    seen.max = seen.max.cwiseMax(path[i]);
  }
  EXPECT_GT(seen.width(), 3.0);  // it does move about
  EXPECT_GT(seen.height(), 3.0);
}

TEST(WorldTargetTest, RandomWithManoeuvreZeroIsAStraightLine) {
  const Scenario s = OneTarget(RandomTarget(0.0), "", "parameters: {rate: 30, seed: 5}\n");
  const std::vector<Vector2> path = RandomPath(s, 4.0);  // 2 m, far from any wall
  const Vector2 start(-3.0, -3.0);
  const Vector2 direction = UnitVector(0.3);
  for (size_t i = 0; i < path.size(); ++i) {
    const Vector2 d = path[i] - start;
    EXPECT_NEAR(Cross(direction, d), 0.0, 1e-12) << "step " << i;
    EXPECT_NEAR(direction.dot(d), 0.5 * (i + 1) / 30.0, 1e-12) << "step " << i;
  }
  const WorldState w = WorldAt(s, 4.0);
  EXPECT_NEAR(w.targets[0].X_WG.theta, 0.3, 1e-15);  // faces its heading
}

// A 10 m x 10 m room without obstacles and a door in the middle of each of its left and right
// walls, for targets that enter and leave.
Scenario DoorRoom(const std::string& targets) {
  return ParseScenario(
      "region:\n"
      "  boundary: [[-5, -5], [5, -5], [5, 5], [-5, 5]]\n"
      "  entrances:\n"
      "    - [[-5, -1], [-5, 1]]\n"
      "    - [[5, -1], [5, 1]]\n"
      "parameters: {rate: 10, duration: 20, seed: 3}\n"
      "targets:\n" +
          targets,
      "door_room.yaml");
}

TEST(WorldTargetTest, EnterTimeKeepsATargetAbsentThenStartsItsMotion) {
  const Scenario s = DoorRoom(
      "  - {id: 7, tags: {front: 0}, trajectory: {type: constant_velocity, start: [-5, 0], "
      "velocity: [0.5, 0.25], enter_time: 2}}\n");
  ASSERT_EQ(s.targets[0].trajectory.enter_time, 2.0);
  const Vector2 start(-5.0, 0.0);  // on the left door
  const Vector2 v(0.5, 0.25);
  EXPECT_FALSE(StartWorld(s).targets[0].present);
  for (double t : {0.1, 1.0, 1.9}) {
    const WorldState w = WorldAt(s, t);
    const TargetState& target = w.targets[0];
    EXPECT_FALSE(target.present) << "t = " << t;
    EXPECT_FALSE(target.left) << "t = " << t;
    // It waits, standing still, where it will enter.
    EXPECT_EQ(target.X_WG.x, start.x()) << "t = " << t;
    EXPECT_EQ(target.X_WG.y, start.y()) << "t = " << t;
    EXPECT_EQ(target.velocity.norm(), 0.0) << "t = " << t;
    EXPECT_FALSE(MakeGroundTruth(s, w).targets[0].present) << "t = " << t;
    EXPECT_TRUE(MakeRenderScene(s, w).targets.empty()) << "t = " << t;
  }
  // From 2 s it moves with the time since entering: start + v (t - 2), exactly.
  for (double t : {2.0, 2.1, 3.5, 10.0, 19.0}) {
    const WorldState w = WorldAt(s, t);
    const TargetState& target = w.targets[0];
    EXPECT_TRUE(target.present) << "t = " << t;
    const Vector2 expected = start + (w.time - 2.0) * v;
    EXPECT_NEAR(target.X_WG.x, expected.x(), 1e-12) << "t = " << t;
    EXPECT_NEAR(target.X_WG.y, expected.y(), 1e-12) << "t = " << t;
    EXPECT_NEAR(target.X_WG.theta, std::atan2(0.25, 0.5), 1e-12) << "t = " << t;
    EXPECT_TRUE(MakeGroundTruth(s, w).targets[0].present) << "t = " << t;
    const RenderScene scene = MakeRenderScene(s, w);
    ASSERT_EQ(scene.targets.size(), 1u) << "t = " << t;
    EXPECT_EQ(scene.targets[0].id, 7);
  }
  // A step that straddles the entry (1.95 s to 2.25 s) moves it only for the 0.25 s after it.
  const auto [after, truth] = StepWorld(StepWorld(WorldAt(s, 1.9), s, {}, 0.05).first, s, {}, 0.3);
  EXPECT_NEAR(after.time, 2.25, 1e-12);
  EXPECT_TRUE(after.targets[0].present);
  EXPECT_TRUE(truth.targets[0].present);
  EXPECT_NEAR(after.targets[0].X_WG.x, start.x() + 0.25 * v.x(), 1e-12);
  EXPECT_NEAR(after.targets[0].X_WG.y, start.y() + 0.25 * v.y(), 1e-12);
}

TEST(WorldTargetTest, WaypointsStartTheirFirstLegAtEnterTime) {
  // 2 m right at 1 m/s from 3 s: at 4 s half way, from 5 s stopped at the point.
  const Scenario s = DoorRoom(
      "  - {id: 7, tags: {front: 0}, trajectory: {type: waypoints, start: [-5, 0], "
      "points: [[-3, 0]], speed: 1, enter_time: 3}}\n");
  const WorldState waiting = WorldAt(s, 2.9);
  EXPECT_FALSE(waiting.targets[0].present);
  EXPECT_EQ(waiting.targets[0].X_WG.x, -5.0);
  EXPECT_EQ(waiting.targets[0].leg, 0);
  const WorldState at4 = WorldAt(s, 4.0);
  EXPECT_TRUE(at4.targets[0].present);
  EXPECT_NEAR(at4.targets[0].X_WG.x, -4.0, 1e-9);
  const WorldState at8 = WorldAt(s, 8.0);
  EXPECT_TRUE(at8.targets[0].present);
  EXPECT_NEAR(at8.targets[0].X_WG.x, -3.0, 1e-12);
  EXPECT_EQ(at8.targets[0].leg, 1);
}

TEST(WorldTargetTest, ATargetThatWalksOutThroughADoorIsGoneForGood) {
  // Reaches the right door (x = 5) at t = 2.96 s and is outside from the step after, at 3 s.
  const Scenario s = DoorRoom(
      "  - {id: 7, tags: {front: 0}, trajectory: {type: constant_velocity, start: [3.52, 0.5], "
      "velocity: [0.5, 0]}}\n"
      "  - {id: 8, tags: {front: 1}, trajectory: {type: constant_velocity, start: [0, -3], "
      "velocity: [0, 0.1]}}\n");
  WorldState w = StartWorld(s);
  ASSERT_TRUE(w.targets[0].present);
  bool gone = false;
  Pose2 where_left;
  for (int k = 1; k <= 200; ++k) {  // to t = 20 s
    w = StepWorld(w, s, {}, 0.1).first;
    const TargetState& target = w.targets[0];
    if (3.52 + 0.5 * w.time <= 5.0) {
      ASSERT_TRUE(target.present) << "t = " << w.time;
      EXPECT_NEAR(target.X_WG.x, 3.52 + 0.5 * w.time, 1e-12) << "t = " << w.time;
      continue;
    }
    ASSERT_FALSE(target.present) << "t = " << w.time;
    ASSERT_TRUE(target.left) << "t = " << w.time;
    EXPECT_EQ(target.velocity.norm(), 0.0) << "t = " << w.time;
    if (!gone) {
      gone = true;
      where_left = target.X_WG;
      EXPECT_NEAR(w.time, 3.0, 1e-9);  // the first step that ends outside
    }
    // It stands where it left and does not come back.
    EXPECT_EQ(target.X_WG.x, where_left.x) << "t = " << w.time;
    EXPECT_EQ(target.X_WG.y, where_left.y) << "t = " << w.time;
    EXPECT_FALSE(MakeGroundTruth(s, w).targets[0].present) << "t = " << w.time;
    // The other target is unaffected and still drawn; the one that left is not.
    const RenderScene scene = MakeRenderScene(s, w);
    ASSERT_EQ(scene.targets.size(), 1u) << "t = " << w.time;
    EXPECT_EQ(scene.targets[0].id, 8);
  }
  EXPECT_TRUE(gone);
  EXPECT_TRUE(w.targets[1].present);
  EXPECT_NEAR(w.targets[1].X_WG.y, -3.0 + 0.1 * 20.0, 1e-9);
  EXPECT_FALSE(WorldAt(s, 15.0).targets[0].present);
}

TEST(WorldTargetTest, AWaypointsTargetLeavesThroughADoorOnItsLastLeg) {
  // (0, 0) -> (4, 0.5) -> (6, 0.5) at 1 m/s: the last leg crosses the right door at x = 5,
  // 1 m after the corner.
  const Scenario s = DoorRoom(
      "  - {id: 7, tags: {front: 0}, trajectory: {type: waypoints, start: [0, 0], "
      "points: [[4, 0.5], [6, 0.5]], speed: 1}}\n");
  const double at_door = std::hypot(4.0, 0.5) + 1.0;  // 5.03 s
  const double last_inside = std::floor(at_door * 10.0) / 10.0;
  const WorldState before = WorldAt(s, last_inside);
  EXPECT_TRUE(before.targets[0].present);
  EXPECT_LE(before.targets[0].X_WG.x, 5.0);
  const WorldState after = WorldAt(s, last_inside + 0.1);
  EXPECT_FALSE(after.targets[0].present);
  EXPECT_TRUE(after.targets[0].left);
  EXPECT_GT(after.targets[0].X_WG.x, 5.0);
  const WorldState end = WorldAt(s, 20.0);
  EXPECT_FALSE(end.targets[0].present);
  EXPECT_TRUE(end.targets[0].left);
  EXPECT_EQ(end.targets[0].X_WG.x, after.targets[0].X_WG.x);  // stands where it left
  EXPECT_TRUE(MakeRenderScene(s, end).targets.empty());
}

// --- Robots --------------------------------------------------------------------------------

TEST(WorldRobotTest, StartsAtRestWithFullCharge) {
  const Scenario s = OneRobot("[1, -2, 0.5]", "pan: {start: 0.25}, battery: {capacity: 900}");
  const RobotWorldState r = StartWorld(s).robots.at(0);
  EXPECT_EQ(r.id, 1);
  EXPECT_EQ(r.base.x, 1.0);
  EXPECT_EQ(r.base.y, -2.0);
  EXPECT_EQ(r.base.theta, 0.5);
  EXPECT_EQ(r.pan, 0.25);
  EXPECT_EQ(r.charge, 900.0);
  EXPECT_EQ(r.velocity_W.norm(), 0.0);
  EXPECT_EQ(r.energy, 0.0);
}

TEST(WorldRobotTest, HolonomicSpeedAndAccelerationCaps) {
  const Scenario s = OneRobot("[-4, -4, 0]", "max_speed: 0.6, max_acceleration: 1.0");
  const double dt = 0.1;
  WorldState w = StartWorld(s);
  const std::vector<RobotCommand> go = {Velocity(3.0, 4.0)};  // 5 m/s, towards (0.6, 0.8)
  w = StepWorld(w, s, go, dt).first;
  EXPECT_NEAR(w.robots[0].velocity_W.norm(), 0.1, 1e-12);  // a * dt from rest
  EXPECT_NEAR(w.robots[0].base.x, -4.0 + 0.06 * dt, 1e-12);
  EXPECT_NEAR(w.robots[0].base.y, -4.0 + 0.08 * dt, 1e-12);
  for (int i = 2; i <= 10; ++i) {
    const double before = w.robots[0].velocity_W.norm();
    w = StepWorld(w, s, go, dt).first;
    const double speed = w.robots[0].velocity_W.norm();
    EXPECT_LE(speed - before, 1.0 * dt + 1e-12);
    EXPECT_NEAR(speed, std::min(0.1 * i, 0.6), 1e-12) << "step " << i;
  }
  EXPECT_NEAR(w.robots[0].velocity_W.x(), 0.36, 1e-12);  // along the command, capped
  EXPECT_NEAR(w.robots[0].velocity_W.y(), 0.48, 1e-12);
  EXPECT_EQ(w.robots[0].base.theta, 0.0);  // a holonomic base keeps its heading
  // Braking is limited too.
  w = StepWorld(w, s, {Velocity(0.0, 0.0)}, dt).first;
  EXPECT_NEAR(w.robots[0].velocity_W.norm(), 0.5, 1e-12);
  // No command at all is a stop command.
  w = StepMany(w, s, {}, dt, 10);
  EXPECT_EQ(w.robots[0].velocity_W.norm(), 0.0);
}

TEST(WorldRobotTest, PanRateAndLimits) {
  const Scenario s = OneRobot("[0, -3, 0]", "pan: {start: 0, min: -0.5, max: 0.45, max_rate: 1.0}");
  const double dt = 0.1;
  RobotCommand pan;
  pan.robot_id = 1;
  pan.pan_rate = 5.0;
  WorldState w = StepWorld(StartWorld(s), s, {pan}, dt).first;
  EXPECT_NEAR(w.robots[0].pan, 0.1, 1e-12);
  EXPECT_NEAR(w.robots[0].pan_rate, 1.0, 1e-12);
  w = StepMany(w, s, {pan}, dt, 10);
  EXPECT_NEAR(w.robots[0].pan, 0.45, 1e-15);  // held at the limit
  EXPECT_NEAR(w.robots[0].pan_rate, 0.0, 1e-12);
  EXPECT_NEAR(w.robots[0].pan_travel, 0.45, 1e-12);
  pan.pan_rate = -0.3;
  w = StepWorld(w, s, {pan}, dt).first;
  EXPECT_NEAR(w.robots[0].pan, 0.42, 1e-12);
  pan.pan_rate = -100.0;
  w = StepMany(w, s, {pan}, dt, 20);
  EXPECT_NEAR(w.robots[0].pan, -0.5, 1e-15);
  EXPECT_NEAR(w.robots[0].pan_travel, 0.45 + 0.95, 1e-12);
  // The ground truth camera turns with the pan.
  const GroundTruth truth = MakeGroundTruth(s, w);
  const Eigen::Isometry3d expected = CameraPose(w.robots[0].base, -0.5, s.robots[0].mount_height);
  EXPECT_TRUE(truth.robots[0].X_WC.isApprox(expected, 1e-12));
}

TEST(WorldRobotTest, UnicycleTurnRateAccelerationAndHeading) {
  const Scenario s = OneRobot("[-3, -3, 0.5]",
                              "kinematics: unicycle, max_speed: 0.5, max_acceleration: 0.8, "
                              "max_turn_rate: 1.5");
  const double dt = 0.1;
  RobotCommand c;
  c.robot_id = 1;
  c.forward_speed = 1.0;
  c.turn_rate = 10.0;
  c.velocity_W = {0.0, -5.0};  // not a unicycle command: ignored
  WorldState w = StepWorld(StartWorld(s), s, {c}, dt).first;
  EXPECT_NEAR(w.robots[0].base.theta, 0.5 + 0.15, 1e-12);
  EXPECT_NEAR(w.robots[0].turn_rate, 1.5, 1e-15);
  EXPECT_NEAR(w.robots[0].forward_speed, 0.08, 1e-12);
  // Along the arc of radius v / omega: the distance is v * dt.
  EXPECT_NEAR(w.robots[0].distance, 0.008, 1e-12);
  const double r = 0.08 / 1.5;
  EXPECT_NEAR(w.robots[0].base.x, -3.0 + r * (std::sin(0.65) - std::sin(0.5)), 1e-12);
  EXPECT_NEAR(w.robots[0].base.y, -3.0 - r * (std::cos(0.65) - std::cos(0.5)), 1e-12);
  // Straight: it moves only along its heading, at most max_speed.
  c.turn_rate = 0.0;
  w = StepMany(w, s, {c}, dt, 20);
  EXPECT_NEAR(w.robots[0].forward_speed, 0.5, 1e-12);
  const Vector2 before = w.robots[0].base.position();
  w = StepWorld(w, s, {c}, dt).first;
  const Vector2 step = w.robots[0].base.position() - before;
  EXPECT_NEAR(step.norm(), 0.05, 1e-12);
  EXPECT_NEAR(Cross(UnitVector(0.65), step), 0.0, 1e-12);
  EXPECT_NEAR((w.robots[0].velocity_W - 0.5 * UnitVector(0.65)).norm(), 0.0, 1e-12);
  // And in reverse.
  c.forward_speed = -0.5;
  w = StepMany(w, s, {c}, dt, 20);
  EXPECT_NEAR(w.robots[0].forward_speed, -0.5, 1e-12);
}

TEST(WorldRobotTest, HolonomicIgnoresUnicycleCommands) {
  const Scenario s = OneRobot("[0, -3, 0]");
  RobotCommand c;
  c.robot_id = 1;
  c.forward_speed = 0.5;
  c.turn_rate = 1.0;
  const WorldState w = StepMany(StartWorld(s), s, {c}, 0.1, 5);
  EXPECT_EQ(w.robots[0].base.x, 0.0);
  EXPECT_EQ(w.robots[0].base.y, -3.0);
  EXPECT_EQ(w.robots[0].base.theta, 0.0);
}

TEST(WorldRobotTest, CannotEnterAnObstacleOrLeaveTheRegion) {
  // Straight at the box (x in [2, 3], y in [1, 3]) from the left.
  const Scenario s = OneRobot("[0, 2, 0]", "max_speed: 0.6, max_acceleration: 2.0");
  WorldState w = StartWorld(s);
  for (int i = 0; i < 100; ++i) {
    w = StepWorld(w, s, {Velocity(0.6, 0.0)}, 0.1).first;
    ASSERT_TRUE(IsFree(s.region, w.robots[0].base.position())) << "step " << i;
  }
  EXPECT_LT(w.robots[0].base.x, 2.0);
  EXPECT_GT(w.robots[0].base.x, 2.0 - 1e-6);  // stopped at the face
  EXPECT_EQ(w.robots[0].velocity_W.norm(), 0.0);
  // It can still slide away along the face.
  const double x = w.robots[0].base.x;
  w = StepMany(w, s, {Velocity(0.0, -0.5)}, 0.1, 5);
  EXPECT_LT(w.robots[0].base.y, 2.0 - 0.1);
  EXPECT_EQ(w.robots[0].base.x, x);

  // Into the wall at y = -5: it stops on or just inside it.
  const Scenario wall = OneRobot("[-2, -4, 0]", "max_speed: 0.6");
  w = StepMany(StartWorld(wall), wall, {Velocity(0.0, -0.6)}, 0.1, 60);
  EXPECT_GE(w.robots[0].base.y, -5.0);
  EXPECT_LT(w.robots[0].base.y, -5.0 + 1e-6);
  EXPECT_EQ(w.robots[0].base.x, -2.0);
  EXPECT_TRUE(IsFree(wall.region, w.robots[0].base.position()));
  // The distance counts only what it moved.
  EXPECT_NEAR(w.robots[0].distance, 1.0, 1e-6);

  // A unicycle driving into the box stops too.
  const Scenario uni = OneRobot("[2.5, 0, 1.5707963267948966]", "kinematics: unicycle");
  RobotCommand c;
  c.robot_id = 1;
  c.forward_speed = 0.6;
  w = StepMany(StartWorld(uni), uni, {c}, 0.1, 50);
  EXPECT_LT(w.robots[0].base.y, 1.0);
  EXPECT_GT(w.robots[0].base.y, 1.0 - 1e-6);
  EXPECT_EQ(w.robots[0].forward_speed, 0.0);
}

TEST(WorldRobotTest, EnergyIsTheSumOfEnergyDrawn) {
  const Scenario s = OneRobot(
      "[-4, -4, 0]",
      "battery: {capacity: 500, charge: 400, per_metre: 20, per_radian: 2, idle_power: 0.3, "
      "camera_power: 1.5}");
  const EnergyModel& model = s.robots[0].energy;
  WorldState w = StartWorld(s);
  EXPECT_EQ(w.robots[0].charge, 400.0);
  double expected = 0.0;
  double distance = 0.0;
  const double dt = 1.0 / 30.0;
  for (int i = 0; i < 300; ++i) {
    RobotCommand c;
    c.robot_id = 1;
    c.velocity_W = {0.5 * std::cos(0.02 * i), 0.5 * std::sin(0.03 * i)};
    c.pan_rate = 1.5 * std::sin(0.05 * i);
    c.camera_on = (i / 50) % 2 == 0;
    const RobotWorldState before = w.robots[0];
    w = StepWorld(w, s, {c}, dt).first;
    const RobotWorldState& after = w.robots[0];
    const double moved = (after.base.position() - before.base.position()).norm();
    EXPECT_NEAR(after.distance - before.distance, moved, 1e-12);  // straight steps
    expected += EnergyDrawn(model, moved, std::abs(after.pan - before.pan), dt, c.camera_on);
    distance += moved;
    EXPECT_EQ(after.camera_on, c.camera_on);
  }
  EXPECT_NEAR(w.robots[0].energy, expected, 1e-9);
  EXPECT_NEAR(w.robots[0].charge, 400.0 - expected, 1e-9);
  EXPECT_NEAR(w.robots[0].distance, distance, 1e-9);
  EXPECT_GT(expected, 20.0 * distance);  // idle and camera power count too
}

TEST(WorldRobotTest, EmptyBatteryCannotMove) {
  const Scenario s = OneRobot("[0, -3, 0]", "battery: {charge: 0}");
  RobotCommand c = Velocity(0.5, 0.0);
  c.pan_rate = 1.0;
  c.camera_on = true;
  const WorldState w = StepMany(StartWorld(s), s, {c}, 0.1, 20);
  EXPECT_EQ(w.robots[0].base.x, 0.0);
  EXPECT_EQ(w.robots[0].base.y, -3.0);
  EXPECT_EQ(w.robots[0].pan, 0.0);
  EXPECT_EQ(w.robots[0].energy, 0.0);
  EXPECT_EQ(w.robots[0].charge, 0.0);
  EXPECT_FALSE(w.robots[0].camera_on);
  EXPECT_NEAR(w.time, 2.0, 1e-12);

  // A robot that runs out on the way stops after the step that empties it.
  const Scenario low = OneRobot("[0, -3, 0]", "max_acceleration: 10, battery: {charge: 2}");
  WorldState v = StepMany(StartWorld(low), low, {Velocity(0.5, 0.0)}, 0.1, 3);
  EXPECT_LE(v.robots[0].charge, 0.0);
  const double x = v.robots[0].base.x;
  EXPECT_GT(x, 0.0);
  v = StepMany(v, low, {Velocity(0.5, 0.0)}, 0.1, 5);
  EXPECT_EQ(v.robots[0].base.x, x);
  EXPECT_NEAR(v.robots[0].energy, 2.0 - v.robots[0].charge, 1e-12);
}

TEST(WorldRobotTest, TheStepThatEmptiesTheBatteryDrawsOnlyWhatIsLeft) {
  // Default model: 20 J/m and 0.2 W idle. Accelerating at 1 m/s^2 in 0.1 s steps draws
  // 0.22 J, 0.42 J, then 0.62 J, more than the 0.36 J left: the third step empties it.
  const Scenario s = OneRobot("[0, -3, 0]", "max_acceleration: 1, battery: {charge: 1}");
  WorldState w = StartWorld(s);
  ASSERT_EQ(w.robots[0].charge, 1.0);
  for (int k = 1; k <= 3; ++k) {
    w = StepWorld(w, s, {Velocity(0.5, 0.0)}, 0.1).first;
    ASSERT_GE(w.robots[0].charge, 0.0) << "step " << k;
    if (k < 3) {
      ASSERT_GT(w.robots[0].charge, 0.0) << "step " << k;
    }
  }
  EXPECT_NEAR(w.robots[0].base.x, 0.01 + 0.02 + 0.03, 1e-12);  // it made the whole third step
  EXPECT_EQ(w.robots[0].charge, 0.0);                          // exactly: never below
  EXPECT_NEAR(w.robots[0].energy, 1.0, 1e-12);
  // Dead: commanded to drive, pan and observe, it does nothing and draws nothing.
  const RobotWorldState dead = w.robots[0];
  RobotCommand c = Velocity(0.5, 0.0);
  c.pan_rate = 1.0;
  c.camera_on = true;
  for (int k = 0; k < 20; ++k) {
    w = StepWorld(w, s, {c}, 0.1).first;
    EXPECT_EQ(w.robots[0].charge, 0.0) << "step " << k;
  }
  EXPECT_EQ(w.robots[0].base.x, dead.base.x);
  EXPECT_EQ(w.robots[0].base.y, dead.base.y);
  EXPECT_EQ(w.robots[0].pan, dead.pan);
  EXPECT_EQ(w.robots[0].energy, dead.energy);
  EXPECT_EQ(w.robots[0].distance, dead.distance);
  EXPECT_EQ(w.robots[0].velocity_W.norm(), 0.0);
  EXPECT_FALSE(w.robots[0].camera_on);
}

// --- The whole world -----------------------------------------------------------------------

Scenario FourTargets() {
  return LoadScenario(VANTAGE_SOURCE_DIR "/data/scenarios/obstacles_four_targets.yaml");
}

// Commands that exercise every robot: a slow circle, panning, camera on and off.
std::vector<RobotCommand> Commands(const Scenario& s, int step) {
  std::vector<RobotCommand> commands;
  for (const RobotSpec& r : s.robots) {
    RobotCommand c;
    c.robot_id = r.id;
    c.velocity_W = 0.4 * UnitVector(0.01 * step + r.id);
    c.forward_speed = 0.3;
    c.turn_rate = 0.2;
    c.pan_rate = std::sin(0.02 * step + r.id);
    c.camera_on = (step + r.id) % 3 != 0;
    commands.push_back(c);
  }
  return commands;
}

TEST(WorldTest, StepWorldIsDeterministic) {
  const Scenario s = FourTargets();
  const double dt = 1.0 / s.parameters.rate;
  WorldState a = StartWorld(s);
  WorldState b = StartWorld(s);
  for (int i = 0; i < 300; ++i) {
    a = StepWorld(a, s, Commands(s, i), dt).first;
    b = StepWorld(b, s, Commands(s, i), dt).first;
  }
  ExpectSameState(a, b);
  // The same state stepped twice gives the same result (no hidden state).
  const auto [c1, t1] = StepWorld(a, s, Commands(s, 5), dt);
  const auto [c2, t2] = StepWorld(a, s, Commands(s, 5), dt);
  ExpectSameState(c1, c2);
  EXPECT_TRUE(t1.robots[2].X_WC.isApprox(t2.robots[2].X_WC, 0.0));
}

TEST(WorldTest, WorldAtStepsTargetsAtTheScenarioRate) {
  const Scenario s = FourTargets();
  WorldState stepped = StartWorld(s);
  for (int k = 1; k <= 90; ++k) {
    stepped = StepWorld(stepped, s, {}, k / s.parameters.rate - stepped.time).first;
  }
  const WorldState at = WorldAt(s, 3.0);
  ExpectSameState(at, stepped);
  // Robots stay where they start.
  for (size_t i = 0; i < s.robots.size(); ++i) {
    EXPECT_EQ(at.robots[i].base.x, s.robots[i].start.x);
    EXPECT_EQ(at.robots[i].base.y, s.robots[i].start.y);
  }
}

TEST(WorldTest, GroundTruthAndConversions) {
  const Scenario s = FourTargets();
  WorldState w = StartWorld(s);
  GroundTruth truth;
  for (int i = 0; i < 45; ++i) std::tie(w, truth) = StepWorld(w, s, Commands(s, i), 1.0 / 30.0);
  EXPECT_EQ(truth.time, w.time);
  ASSERT_EQ(truth.robots.size(), 4u);
  ASSERT_EQ(truth.targets.size(), 4u);
  for (size_t i = 0; i < w.robots.size(); ++i) {
    EXPECT_EQ(truth.robots[i].id, s.robots[i].id);
    EXPECT_EQ(truth.robots[i].pan, w.robots[i].pan);
    EXPECT_TRUE(truth.robots[i].X_WC.isApprox(
        CameraPose(w.robots[i].base, w.robots[i].pan, s.robots[i].mount_height), 1e-12));
    EXPECT_NEAR(truth.robots[i].X_WC.translation().z(), 1.2, 1e-12);
  }
  for (size_t i = 0; i < w.targets.size(); ++i) {
    EXPECT_EQ(truth.targets[i].id, s.targets[i].id);
    EXPECT_EQ(truth.targets[i].pose.x, w.targets[i].X_WG.x);
    EXPECT_TRUE(truth.targets[i].X_WG.isApprox(TargetPose(w.targets[i].X_WG), 1e-12));
  }
  EXPECT_NEAR(truth.targets[3].pose.theta, M_PI, 1e-12);  // the fixed facing

  const RenderScene scene = MakeRenderScene(s, w);
  EXPECT_EQ(scene.wall_height, 2.8);
  EXPECT_EQ(scene.region.obstacles.size(), 4u);
  ASSERT_EQ(scene.targets.size(), 4u);
  EXPECT_EQ(scene.targets[3].id, 4);
  EXPECT_EQ(scene.targets[3].body.shape, BodyShape::kCylinder);
  EXPECT_EQ(scene.targets[3].body.tags.size(), 4u);
  EXPECT_TRUE(scene.targets[2].X_WG.isApprox(TargetPose(w.targets[2].X_WG), 1e-12));
}

TEST(WorldTest, ShippedScenariosRunTheirDuration) {
  for (const char* name : {"paper_fig4", "paper_fig6_hallway", "obstacles_four_targets"}) {
    const Scenario s =
        LoadScenario(std::string(VANTAGE_SOURCE_DIR "/data/scenarios/") + name + ".yaml");
    const WorldState w = WorldAt(s, s.parameters.duration);
    EXPECT_NEAR(w.time, s.parameters.duration, 1e-9) << name;
    for (const TargetState& t : w.targets) {
      EXPECT_TRUE(IsFree(s.region, t.X_WG.position())) << name << " target " << t.id;
    }
  }
  // Fig. 4: target 1 moves 5 m at 1.0 rad in 10 s.
  const Scenario fig4 = LoadScenario(VANTAGE_SOURCE_DIR "/data/scenarios/paper_fig4.yaml");
  const WorldState end = WorldAt(fig4, 10.0);
  EXPECT_NEAR(end.targets[0].X_WG.x, -4.0 + 5.0 * std::cos(1.0), 1e-9);
  EXPECT_NEAR(end.targets[0].X_WG.y, 5.0 * std::sin(1.0), 1e-9);
  EXPECT_NEAR(end.targets[0].X_WG.theta, 1.0, 1e-12);
  EXPECT_NEAR(end.targets[1].X_WG.theta, 1.9, 1e-12);
}

TEST(WorldTest, BadInputIsRejected) {
  const Scenario s = OneRobot("[0, -3, 0]");
  const WorldState w = StartWorld(s);
  EXPECT_THROW(StepWorld(w, s, {}, 0.0), InputError);
  EXPECT_THROW(StepWorld(w, s, {}, NAN), InputError);
  try {
    RobotCommand stranger;
    stranger.robot_id = 9;
    StepWorld(w, s, {stranger}, 0.1);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("robot 9"));
  }
  try {
    StepWorld(w, s, {Velocity(0.1, 0.0), Velocity(0.2, 0.0)}, 0.1);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("two commands for robot 1"));
  }
  EXPECT_THROW(StepWorld(w, s, {Velocity(NAN, 0.0)}, 0.1), InputError);
  // A state of another scenario.
  const Scenario other = FourTargets();
  EXPECT_THROW(StepWorld(w, other, {}, 0.1), InputError);
  EXPECT_THROW(WorldAt(s, -1.0), InputError);
  // A programmatic scenario that no world can run.
  Scenario bad = s;
  bad.robots.push_back(bad.robots[0]);
  EXPECT_THROW(StartWorld(bad), InputError);
  bad = s;
  bad.robots[0].max_speed = 0.0;
  EXPECT_THROW(StartWorld(bad), InputError);
  bad = s;
  bad.robots[0].start = {2.5, 2.0, 0.0};  // inside the box
  EXPECT_THROW(StartWorld(bad), InputError);
  Scenario no_points = OneTarget("{type: constant_velocity, start: [0, 0], velocity: [0, 0]}");
  no_points.targets[0].trajectory.kind = TrajectoryKind::kWaypoints;
  EXPECT_THROW(StartWorld(no_points), InputError);
}

}  // namespace
}  // namespace vantage::sim
