// Tests of the navigation safety layer (servo/navigation.h) and of ServoStep driving through it:
// clearance geometry, the visibility-graph path around a box, braking before a wall, and zero
// collisions over seeded random scenes of boxes and other robots. Robots are stepped by a small
// kinematic integrator written here with the simulator's semantics (no dependency on sim).

#include "vantage/servo/navigation.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/servo_integrator.h"

#include "support/input_error.h"
#include "vantage/core/geometry.h"
#include "vantage/model/scenario.h"
#include "vantage/servo/servo.h"

namespace vantage::servo {
namespace {

using ::testing::HasSubstr;

Obstacle Box(double x0, double y0, double x1, double y1) {
  return MakeObstacle(Polygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}}, 1.0, "box");
}

Region Room(std::vector<Obstacle> obstacles) {
  return MakeRegion(Polygon{{{-5, -5}, {5, -5}, {5, 5}, {-5, 5}}}, std::move(obstacles));
}

RobotSpec Spec(Kinematics kinematics) {
  RobotSpec spec;
  spec.kinematics = kinematics;
  spec.max_speed = 0.6;
  spec.max_acceleration = 1.0;
  spec.max_turn_rate = 2.0;
  return spec;
}

using servo_test::Integrate;
using servo_test::Robot;

TEST(PlanPath, GoesAroundABoxKeepingClearance) {
  const Region region = Room({Box(-0.5, -1.5, 0.5, 1.5)});
  const double clearance = 0.45;
  const std::vector<Vector2> path = PlanPath(region, {-3, 0.2}, {3, -0.2}, clearance);
  ASSERT_GE(path.size(), 3u);  // two corners of the box, then the goal
  EXPECT_EQ(path.back(), Vector2(3, -0.2));
  Vector2 from(-3, 0.2);
  double length = 0.0;
  for (const Vector2& p : path) {
    EXPECT_GE(SegmentClearance(region, from, p), 0.999 * clearance);
    length += (p - from).norm();
    from = p;
  }
  EXPECT_LT(length, 8.5);  // around the short side, not the room
  EXPECT_EQ(PlanPath(region, {-3, 0}, {-3.5, 0}, clearance).size(), 1u);  // straight
  EXPECT_TRUE(PlanPath(region, {-3, 0}, {0, 0}, clearance).empty());      // goal inside the box
}

TEST(SafetyFilter, BrakesBeforeAWall) {
  for (Kinematics kinematics : {Kinematics::kHolonomic, Kinematics::kUnicycle}) {
    const Region region = Room({});
    const RobotSpec spec = Spec(kinematics);
    const NavigationConfig config;
    Robot r;
    r.base = {2.0, 0.0, 0.0};
    double closest = 10.0;
    const double dt = 0.05;
    for (int k = 0; k < 200; ++k) {  // pushing at full speed into the wall at x = 5
      SafeCommand safe =
          kinematics == Kinematics::kHolonomic
              ? SafeHolonomic(region, {}, config, spec, r.base.position(), r.velocity_W, {0.6, 0.0},
                              dt)
              : SafeUnicycle(region, {}, config, spec, r.base, r.forward_speed, 0.6, 0.0, dt);
      ServoCommand c;
      c.velocity_W = safe.velocity_W;
      c.forward_speed = safe.forward_speed;
      c.turn_rate = safe.turn_rate;
      Integrate(r, spec, c, dt);
      closest = std::min(closest, 5.0 - r.base.x);
    }
    EXPECT_GE(closest, config.robot_radius);
    EXPECT_LT(closest, config.robot_radius + config.clearance_margin + 0.05);  // not timid
  }
}

// The collision count of a run: steps at which a robot's disc overlaps an obstacle, a wall or
// another robot's disc.
struct SceneResult {
  int collisions = 0;
  int reached = 0;
  int robots = 0;
};

SceneResult RunScene(std::mt19937& rng, Kinematics kinematics, int robot_count, double duration) {
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  std::uniform_real_distribution<double> size(0.4, 1.5);
  std::vector<Obstacle> boxes;
  for (int i = 0; i < 4; ++i) {
    const double x = u(rng), y = u(rng);
    const double w = size(rng), h = size(rng);
    boxes.push_back(Box(x, y, std::min(x + w, 4.8), std::min(y + h, 4.8)));
  }
  const Region region = Room(boxes);
  ServoConfig config;
  const double r = config.navigation.robot_radius;
  const double need = r + config.navigation.clearance_margin;
  auto free_point = [&](const std::vector<Vector2>& taken) {
    for (;;) {
      const Vector2 p{u(rng), u(rng)};
      bool ok = PointClearance(region, p) > need;
      for (const Vector2& q : taken) ok = ok && (p - q).norm() > 2.0 * need;
      if (ok) return p;
    }
  };
  std::vector<Robot> robots(robot_count);
  std::vector<Vector2> goals;
  std::vector<Vector2> taken;
  std::vector<ControllerState> states(robot_count);
  for (Robot& robot : robots) {
    const Vector2 p = free_point(taken);
    taken.push_back(p);
    robot.base = {p.x(), p.y(), std::atan2(-p.y(), -p.x())};
  }
  std::vector<Vector2> goal_taken;
  for (int i = 0; i < robot_count; ++i) {
    goals.push_back(free_point(goal_taken));
    goal_taken.push_back(goals.back());
  }

  const RobotSpec spec = Spec(kinematics);
  const double dt = 0.05;
  SceneResult result;
  result.robots = robot_count;
  for (int k = 0; k * dt < duration; ++k) {
    std::vector<ServoCommand> commands(robot_count);
    for (int i = 0; i < robot_count; ++i) {
      ServoInput in;
      in.base = robots[i].base;
      in.velocity_W = robots[i].velocity_W;
      in.forward_speed = robots[i].forward_speed;
      in.goal.camera_goal = {goals[i].x(), goals[i].y(), 0.0};
      for (int j = 0; j < robot_count; ++j) {
        if (j != i) in.others.push_back({robots[j].base.position(), r, robots[j].velocity_W, 1.0});
      }
      const ServoOutput out = ServoStep(config, spec, region, states[i], in, dt);
      states[i] = out.next;
      commands[i] = out.command;
    }
    for (int i = 0; i < robot_count; ++i) Integrate(robots[i], spec, commands[i], dt);
    for (int i = 0; i < robot_count; ++i) {
      const Vector2 p = robots[i].base.position();
      if (PointClearance(region, p) < r - 1e-9) {
        ++result.collisions;
        ADD_FAILURE() << "robot " << i << " hits an obstacle or wall at (" << p.x() << ", " << p.y()
                      << "), clearance " << PointClearance(region, p) << " at t " << k * dt;
      }
      for (int j = i + 1; j < robot_count; ++j) {
        const double d = (robots[j].base.position() - p).norm();
        if (d < 2.0 * r - 1e-9) {
          ++result.collisions;
          ADD_FAILURE() << "robots " << i << " and " << j << " collide, distance " << d << " at t "
                        << k * dt;
        }
      }
    }
  }
  for (int i = 0; i < robot_count; ++i) {
    if ((robots[i].base.position() - goals[i]).norm() < 0.1) ++result.reached;
  }
  return result;
}

TEST(Navigation, ZeroCollisionsInSeededRandomScenes) {
  std::mt19937 rng(2024);
  for (Kinematics kinematics : {Kinematics::kHolonomic, Kinematics::kUnicycle}) {
    int collisions = 0, reached = 0, robots = 0;
    for (int scene = 0; scene < 12; ++scene) {
      const SceneResult s = RunScene(rng, kinematics, 3, 30.0);
      collisions += s.collisions;
      reached += s.reached;
      robots += s.robots;
    }
    EXPECT_EQ(collisions, 0) << "kinematics " << static_cast<int>(kinematics);
    // Every robot gets to its goal within 10 cm in 30 s (36 of 36 for both kinematics when
    // written): no robot stays stuck behind a box or face to face with another.
    EXPECT_EQ(reached, robots) << "kinematics " << static_cast<int>(kinematics) << ": " << reached
                               << " of " << robots;
    RecordProperty(kinematics == Kinematics::kHolonomic ? "holonomic_reached" : "unicycle_reached",
                   std::to_string(reached) + " of " + std::to_string(robots));
  }
}

// The closest `walkers` (start, velocity; discs that keep their course, radius = body + margin)
// come to the centre of a robot holding its goal at its start pose (0, 0, `heading`), over
// `duration` s in steps of `dt`, less their 0.29 m bodies (m).
double WalkersClosest(Kinematics kinematics, std::vector<std::pair<Vector2, Vector2>> walkers,
                      double duration, double dt, double heading, double velocity_sigma = 0.0,
                      unsigned seed = 0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const Region region = Room({});
  const RobotSpec spec = Spec(kinematics);
  const ServoConfig config;
  const double body = 0.29, margin = 0.15;
  Robot robot;
  robot.base = {0.0, 0.0, heading};
  ControllerState state;
  double closest = 10.0;
  for (int k = 0; k * dt < duration; ++k) {
    ServoInput in;
    in.base = robot.base;
    in.velocity_W = robot.velocity_W;
    in.forward_speed = robot.forward_speed;
    in.goal.camera_goal = {0.0, 0.0, heading};
    for (const auto& [p, v] : walkers) {
      // As a proximity sensor reports them: the velocity with seeded errors.
      const Vector2 reported = v + velocity_sigma * Vector2(noise(rng), noise(rng));
      DiscObstacle o{p, body + margin, reported, 0.5};
      o.gives_way = false;
      in.others.push_back(o);
    }
    const ServoOutput out = ServoStep(config, spec, region, state, in, dt);
    state = out.next;
    Integrate(robot, spec, out.command, dt);
    for (auto& [p, v] : walkers) {
      p += v * dt;
      closest = std::min(closest, (p - robot.base.position()).norm() - body);
    }
  }
  return closest;
}

// One walker starting `start` m away on a line that passes `miss` m from the robot, at `speed`.
double WalkerClosest(Kinematics kinematics, double start, double miss, double heading,
                     double speed) {
  const Vector2 v = speed * UnitVector(heading);
  const Vector2 across(-std::sin(heading), std::cos(heading));
  return WalkersClosest(kinematics, {{-start * UnitVector(heading) + miss * across, v}},
                        2.0 * start / speed, 0.05, 0.3);
}

TEST(Navigation, StepsOutOfTheWayOfWalkers) {
  // Walkers that do not stop, from every side, straight at the robot or just past it, seen 3 m
  // away (a proximity sensor's range) or 1.5 m away (coming round a corner): at 1 m/s^2 and
  // 0.6 m/s the robot needs about 1.3 s to clear a walker's body, which covers 0.8 m by then.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> heading(-M_PI, M_PI), miss(-0.4, 0.4), speed(0.3, 0.6);
  for (Kinematics kinematics : {Kinematics::kHolonomic, Kinematics::kUnicycle}) {
    double worst = 10.0;
    for (int i = 0; i < 24; ++i) {
      const double start = i % 4 == 0 ? 1.5 : 3.0;
      // Drawn in this order (the order of a call's arguments is the compiler's).
      const double m = miss(rng), h = heading(rng), v = speed(rng);
      worst = std::min(worst, WalkerClosest(kinematics, start, m, h, v));
    }
    // The robot's disc never touches a body (0.3 m from its centre).
    EXPECT_GE(worst, 0.3) << "kinematics " << static_cast<int>(kinematics);
    RecordProperty(kinematics == Kinematics::kHolonomic ? "holonomic_closest" : "unicycle_closest",
                   std::to_string(worst));
  }
}

TEST(Navigation, BacksAwayFromWalkersClosingFromTwoSides) {
  // Two walkers at 0.3 m/s converge on a robot at rest from north and south, 0.9 m and 1.0 m
  // away: inside what the safety filter asks of bodies that may speed up, from the first step.
  // No motion is admissible, and pushes away from each walker cancel out. Braking to a stop in
  // their path (the old fallback) let both walk into the robot by 0.27 m; the escape chosen
  // against both at once, which the safety filter's least violation keeps to, takes it out
  // sideways (0.6 m in the 2 s before they pass).
  for (Kinematics kinematics : {Kinematics::kHolonomic, Kinematics::kUnicycle}) {
    const double closest = WalkersClosest(
        kinematics, {{{0.05, 0.9}, {0.0, -0.3}}, {{-0.05, -1.0}, {0.0, 0.3}}}, 5.0, 1.0 / 30, 0.0);
    RecordProperty(
        kinematics == Kinematics::kHolonomic ? "holonomic_sandwich" : "unicycle_sandwich",
        std::to_string(closest));
    EXPECT_GE(closest, 0.3) << "kinematics " << static_cast<int>(kinematics);  // the disc
  }
}

// Two robots ahead of a row of four walkers abreast (0.6 m apart, at `speed` along +x until they
// stop at x = 2), each robot driving to a goal ahead of the row, both stepped together: the
// closest the robots come to each other (centre to centre) and to a walker's body (m).
struct PairClosest {
  double robots = 10.0;
  double walkers = 10.0;
};

PairClosest FleeingPairClosest(const Vector2& a, const Vector2& b, const Vector2& goal_a,
                               const Vector2& goal_b, double speed) {
  const Region region = Room({});
  const RobotSpec spec = Spec(Kinematics::kHolonomic);
  const ServoConfig config;
  const double r = config.navigation.robot_radius, body = 0.29, margin = 0.15, dt = 1.0 / 30;
  std::vector<Robot> robots(2);
  robots[0].base = {a.x(), a.y(), M_PI};
  robots[1].base = {b.x(), b.y(), M_PI};
  const std::vector<Vector2> goals{goal_a, goal_b};
  std::vector<ControllerState> states(2);
  std::vector<Vector2> walkers{{1.25, 0.9}, {1.25, 0.3}, {1.25, -0.3}, {1.25, -0.9}};
  PairClosest closest;
  for (int k = 0; k * dt < 6.0; ++k) {
    const Vector2 v_walker = walkers[0].x() < 1.5 ? Vector2(speed, 0.0) : Vector2::Zero();
    std::vector<ServoCommand> commands(2);
    for (int i = 0; i < 2; ++i) {
      ServoInput in;
      in.base = robots[i].base;
      in.velocity_W = robots[i].velocity_W;
      in.goal.camera_goal = {goals[i].x(), goals[i].y(), M_PI};
      const Robot& other = robots[1 - i];
      in.others.push_back({other.base.position(), r, other.velocity_W, 1.0});
      for (const Vector2& p : walkers) {
        DiscObstacle o{p, body + margin, v_walker, 0.5};
        o.gives_way = false;
        in.others.push_back(o);
      }
      const ServoOutput out = ServoStep(config, spec, region, states[i], in, dt);
      states[i] = out.next;
      commands[i] = out.command;
    }
    for (int i = 0; i < 2; ++i) Integrate(robots[i], spec, commands[i], dt);
    for (Vector2& p : walkers) p += v_walker * dt;
    closest.robots =
        std::min(closest.robots, (robots[0].base.position() - robots[1].base.position()).norm());
    for (const Robot& robot : robots) {
      for (const Vector2& p : walkers)
        closest.walkers = std::min(closest.walkers, (p - robot.base.position()).norm() - body);
    }
  }
  return closest;
}

TEST(Navigation, ARobotFleeingWalkersKeepsOutOfAnotherRobot) {
  // Seeded variations of a scene from the suite (clusters_split_merge): a robot backing away
  // from a row of walkers overtook the robot beside it, and the least violation of the walkers'
  // berths took it into that robot's disc. Against robots the escape counts contact first.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02), speed(0.45, 0.6);
  double worst_robots = 10.0, worst_walkers = 10.0;
  for (int i = 0; i < 12; ++i) {
    // Side by side, 0.64 m apart, goals 0.6 m apart across each other's way (each +- 0.07 m).
    const Vector2 a{2.0 + jitter(rng), 0.03 + jitter(rng)};
    const Vector2 b{2.35 + jitter(rng), -0.5 + jitter(rng)};
    const Vector2 goal_a{3.5 + jitter(rng), -0.3 + jitter(rng)};
    const Vector2 goal_b{3.5 + jitter(rng), 0.3 + jitter(rng)};
    const PairClosest c = FleeingPairClosest(a, b, goal_a, goal_b, speed(rng));
    worst_robots = std::min(worst_robots, c.robots);
    worst_walkers = std::min(worst_walkers, c.walkers);
  }
  RecordProperty("robots_closest", std::to_string(worst_robots));
  RecordProperty("walkers_closest", std::to_string(worst_walkers));
  EXPECT_GE(worst_robots, 0.6);   // two 0.3 m discs
  EXPECT_GE(worst_walkers, 0.3);  // the robot's disc
}

TEST(Navigation, EscapesThreeWalkersConvergingOnNoisyVelocities) {
  // Three walkers at 0.3-0.4 m/s converge on a robot at rest from three sides, 1.3-1.6 m away,
  // their velocities reported with 0.05 m/s errors (the proximity sensor's): every escape comes
  // into some berth, and the one kept must still take the robot out between them (1.1-1.4 m
  // away some of these scenes leave no way out at 1 m/s^2).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> turn(-M_PI, M_PI), jitter(-0.3, 0.3), distance(1.5, 1.7),
      speed(0.3, 0.4), miss(-0.2, 0.2);
  double worst = 10.0;
  for (int i = 0; i < 16; ++i) {
    std::vector<std::pair<Vector2, Vector2>> walkers;
    const double base = turn(rng);
    for (int w = 0; w < 3; ++w) {
      const double bearing = base + 2.0 * M_PI * w / 3.0 + jitter(rng);
      const Vector2 from = distance(rng) * UnitVector(bearing);
      const Vector2 toward = (-from).normalized();
      const Vector2 aim = miss(rng) * Vector2(-toward.y(), toward.x());
      walkers.push_back({from, speed(rng) * (aim - from).normalized()});
    }
    worst = std::min(worst, WalkersClosest(Kinematics::kHolonomic, walkers, 6.0, 1.0 / 30, 0.0,
                                           0.05, static_cast<unsigned>(i)));
  }
  RecordProperty("closest", std::to_string(worst));
  EXPECT_GE(worst, 0.3);  // the robot's disc never touches a body
}

TEST(Navigation, PassesABoxBetweenTheRobotAndItsGoal) {
  const Region region = Room({Box(-0.5, -1.5, 0.5, 1.5)});
  for (Kinematics kinematics : {Kinematics::kHolonomic, Kinematics::kUnicycle}) {
    const RobotSpec spec = Spec(kinematics);
    const ServoConfig config;
    Robot robot;
    robot.base = {-3.0, 0.0, 0.0};
    ControllerState state;
    const double dt = 0.05;
    double arrived = -1.0;
    double closest = 10.0;
    for (int k = 0; k * dt < 30.0 && arrived < 0.0; ++k) {
      ServoInput in;
      in.base = robot.base;
      in.velocity_W = robot.velocity_W;
      in.forward_speed = robot.forward_speed;
      in.goal.camera_goal = {3.0, 0.0, 0.0};
      const ServoOutput out = ServoStep(config, spec, region, state, in, dt);
      state = out.next;
      Integrate(robot, spec, out.command, dt);
      closest = std::min(closest, PointClearance(region, robot.base.position()));
      if ((robot.base.position() - Vector2(3.0, 0.0)).norm() < 0.05) arrived = (k + 1) * dt;
    }
    RecordProperty(kinematics == Kinematics::kHolonomic ? "holonomic_arrival" : "unicycle_arrival",
                   std::to_string(arrived));
    EXPECT_GT(arrived, 0.0) << "kinematics " << static_cast<int>(kinematics);
    EXPECT_LT(arrived, 20.0) << "kinematics " << static_cast<int>(kinematics);
    EXPECT_GE(closest, config.navigation.robot_radius);
  }
}

TEST(NavigationConfigCheck, BadValuesAreNamed) {
  NavigationConfig bad;
  bad.samples = 2;
  EXPECT_THAT(test::InputErrorOf([&] { Validate(bad); }), HasSubstr("navigation samples is 2"));
  bad = {};
  bad.clearance_margin = -0.1;
  EXPECT_THAT(test::InputErrorOf([&] { Validate(bad); }),
              HasSubstr("navigation clearance_margin is -0.1 m"));
  EXPECT_THAT(
      test::InputErrorOf([] {
        SafeHolonomic(Room({}), {}, {}, Spec(Kinematics::kHolonomic), {0, 0}, {0, 0}, {0, 0}, -1.0);
      }),
      HasSubstr("navigation dt is -1 s"));
  EXPECT_THAT(test::InputErrorOf([] {
                SafeHolonomic(Room({}), {{{1, 1}, -0.3, {0, 0}, 1.0}}, {},
                              Spec(Kinematics::kHolonomic), {0, 0}, {0, 0}, {0, 0}, 0.1);
              }),
              HasSubstr("other robot 0 is not a finite disc (radius -0.3 m)"));
}

}  // namespace
}  // namespace vantage::servo
