// Tests of the servo controllers (servo/servo.h): the pan IBVS's exponential decay and
// feed-forward, the base PBVS reaching the frontal pose for holonomic and unicycle bases, the
// limits, released mode, the lost-target search and the configuration checks. The robots are
// stepped by a small kinematic integrator written here with the simulator's semantics (the
// servo module does not depend on sim).

#include "vantage/servo/servo.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/servo_integrator.h"

#include "support/input_error.h"
#include "vantage/core/frames.h"
#include "vantage/core/geometry.h"
#include "vantage/model/scenario.h"

namespace vantage::servo {
namespace {

using ::testing::HasSubstr;

constexpr double kHalfFov = 0.5236;  // 60 degrees horizontal field of view
constexpr double kAimHeight = 1.2;   // tag centre height (m)

using servo_test::Integrate;
using servo_test::Robot;

// What a camera on the robot sees of a target at X_WG: its centre at kAimHeight above the target
// origin, and X_CG, when the centre is within the field of view.
std::optional<VisualMeasurement> Observe(const Robot& r, const RobotSpec& spec, int id,
                                         const Pose2& X_WG) {
  const Eigen::Isometry3d X_CW = CameraPose(r.base, r.pan, spec.mount_height).inverse();
  const Eigen::Vector3d p_C = X_CW * Eigen::Vector3d(X_WG.x, X_WG.y, kAimHeight);
  if (p_C.z() < 0.1 || std::abs(p_C.x() / p_C.z()) > std::tan(kHalfFov)) return std::nullopt;
  VisualMeasurement m;
  m.target_id = id;
  m.center = {p_C.x() / p_C.z(), p_C.y() / p_C.z()};
  m.depth = p_C.z();
  m.X_CG = X_CW * TargetPose(X_WG);
  return m;
}

ServoInput Input(const Robot& r, ServoMode mode = ServoMode::kTrack) {
  ServoInput in;
  in.mode = mode;
  in.base = r.base;
  in.pan = r.pan;
  in.velocity_W = r.velocity_W;
  in.forward_speed = r.forward_speed;
  return in;
}

// The camera goal for a frontal view of a target: d_opt (m) in front of it along its facing phi,
// looking back at it (the single-target optimum of eq. (4) at view angle 0).
Pose2 FrontalGoal(const Pose2& X_WG, double d_opt) {
  const Vector2 p = X_WG.position() + d_opt * UnitVector(X_WG.theta);
  return {p.x(), p.y(), WrapAngle(X_WG.theta + M_PI)};
}

ServoGoal GoalFor(const Pose2& camera_goal, int id, const Pose2& X_WG, const Vector2& velocity) {
  ServoGoal goal;
  goal.camera_goal = camera_goal;
  goal.targets = {{id, X_WG, velocity}};
  goal.aim_W = X_WG.position();
  goal.aim_height = kAimHeight;
  return goal;
}

RobotSpec Spec(Kinematics kinematics) {
  RobotSpec spec;
  spec.kinematics = kinematics;
  spec.max_speed = 0.6;
  spec.max_acceleration = 1.0;
  spec.max_turn_rate = 2.0;
  spec.pan_max_rate = 2.0;
  spec.mount_height = 0.5;
  return spec;
}

const Region kRoom = MakeBoxRegion(-10.0, -10.0, 10.0, 10.0);

// A static target seen by a static robot: only the pan moves. Returns x per step.
std::vector<double> PanOnly(const ServoConfig& config, double dt, int steps, Pose2 X_WG,
                            Vector2 target_velocity = {0.0, 0.0}) {
  const RobotSpec spec = Spec(Kinematics::kHolonomic);
  ServoConfig pan_only = config;
  pan_only.goal_follows_target = false;  // the base holds its position
  Robot r;
  ControllerState state;
  std::vector<double> xs;
  for (int k = 0; k < steps; ++k) {
    ServoInput in = Input(r);
    in.goal = GoalFor({r.base.x, r.base.y, 0.0}, 1, X_WG, target_velocity);
    in.measurement = Observe(r, spec, 1, X_WG);
    if (in.measurement) in.measurement->X_CG.reset();  // no PBVS: the base stays put
    const ServoOutput out = ServoStep(pan_only, spec, kRoom, state, in, dt);
    EXPECT_EQ(out.command.velocity_W, Vector2::Zero());
    xs.push_back(in.measurement ? in.measurement->center.x() : NAN);
    state = out.next;
    Integrate(r, spec, out.command, dt);
    X_WG.x += target_velocity.x() * dt;
    X_WG.y += target_velocity.y() * dt;
  }
  return xs;
}

// Least-squares slope of log|x| against time.
double LogSlope(const std::vector<double>& xs, double dt, size_t from, size_t to) {
  double st = 0, sl = 0, stt = 0, stl = 0;
  const double n = static_cast<double>(to - from);
  for (size_t k = from; k < to; ++k) {
    const double t = k * dt;
    const double l = std::log(std::abs(xs[k]));
    st += t;
    sl += l;
    stt += t * t;
    stl += t * l;
  }
  return (n * stl - st * sl) / (n * stt - st * st);
}

TEST(PanServo, ImageErrorDecaysExponentiallyAtTheGain) {
  ServoConfig config;
  config.pan_gain_at_zero = config.pan_gain_at_infinity = 2.0;  // constant gain
  const double dt = 0.01;
  // Target 20.6 degrees to the left: x0 = -0.375.
  const std::vector<double> xs = PanOnly(config, dt, 300, {4.0, 1.5, M_PI});
  ASSERT_NEAR(xs[0], -0.375, 1e-3);
  // Continuous time: dx/dt = -lambda x exactly; the discrete rate is -ln(1 - lambda dt) / dt.
  const double slope = LogSlope(xs, dt, 0, xs.size());
  EXPECT_NEAR(-slope, 2.0, 0.06) << "decay rate " << -slope << " 1/s";
  RecordProperty("decay_rate", std::to_string(-slope));
  // The log error is a straight line: no point more than 2% off the fit's exponential.
  const double l0 = std::log(std::abs(xs[0]));
  for (size_t k = 0; k < xs.size(); ++k) {
    EXPECT_NEAR(std::log(std::abs(xs[k])), l0 + slope * k * dt, 0.02) << "step " << k;
  }
}

TEST(PanServo, AdaptiveGainIsHighNearZeroAndLowerFar) {
  ServoConfig config;  // 4 /s at zero, 2 /s far
  const double dt = 0.01;
  const std::vector<double> xs = PanOnly(config, dt, 400, {3.0, 1.6, M_PI});
  ASSERT_LT(xs[0], -0.5);
  // Far from zero (the first 0.1 s) the decay is near the gain at infinity; near zero (x < 0.01)
  // near the gain at zero.
  const double far = -LogSlope(xs, dt, 0, 10);
  size_t near_from = 0;
  while (std::abs(xs[near_from]) > 0.01) ++near_from;
  const double near = -LogSlope(xs, dt, near_from, near_from + 50);
  RecordProperty("far_rate", std::to_string(far));
  RecordProperty("near_rate", std::to_string(near));
  EXPECT_LT(far, 2.6) << far;
  EXPECT_NEAR(near, 4.0, 0.25) << near;
}

TEST(PanServo, FeedForwardKeepsASidewaysTargetCentred) {
  // A target 3 m ahead crossing at 0.8 m/s (0.27 rad/s at its closest), from 18 degrees right.
  auto worst = [](bool feedforward) {
    ServoConfig config;
    config.pan_feedforward = feedforward;
    const std::vector<double> xs = PanOnly(config, 1.0 / 30.0, 150, {3.0, -1.0, M_PI}, {0.0, 0.8});
    double w = 0.0;
    for (size_t k = 45; k < xs.size(); ++k) w = std::max(w, std::abs(xs[k]));  // after 1.5 s
    return w;
  };
  const double with = worst(true);
  const double without = worst(false);
  RecordProperty("worst_x_with", std::to_string(with));
  RecordProperty("worst_x_without", std::to_string(without));
  EXPECT_LT(with, 0.004) << "with feed-forward, worst |x| " << with;
  EXPECT_GT(without, 0.04) << "without feed-forward, worst |x| " << without;
}

// Runs the full loop toward a frontal view of a target and returns the time (s) at which the
// camera is within 5 cm and 0.03 rad of the goal for good (or -1), the final errors, and whether
// the PBVS was used.
struct Approach {
  double settle_time = -1.0;
  double position_error = 0.0;
  double view_error = 0.0;
  int pbvs_steps = 0;
  double max_speed = 0.0;
};

Approach RunApproach(Kinematics kinematics, Robot r, Pose2 X_WG, Vector2 target_velocity,
                     double duration) {
  const RobotSpec spec = Spec(kinematics);
  const ServoConfig config;
  const double dt = 1.0 / 30.0;
  ControllerState state;
  Approach result;
  const Pose2 goal0 = FrontalGoal(X_WG, 2.0);
  for (int k = 0; k * dt < duration; ++k) {
    ServoInput in = Input(r);
    in.goal = GoalFor(goal0, 1, X_WG, target_velocity);
    in.measurement = Observe(r, spec, 1, X_WG);
    const ServoOutput out = ServoStep(config, spec, kRoom, state, in, dt);
    state = out.next;
    result.pbvs_steps += out.diagnostics.pbvs ? 1 : 0;
    Integrate(r, spec, out.command, dt);
    result.max_speed = std::max(result.max_speed, r.velocity_W.norm());
    X_WG.x += target_velocity.x() * dt;
    X_WG.y += target_velocity.y() * dt;
    const Pose2 goal = FrontalGoal(X_WG, 2.0);
    result.position_error = (r.base.position() - goal.position()).norm();
    result.view_error = std::abs(WrapAngle(r.base.theta + r.pan - goal.theta));
    const bool there = result.position_error < 0.05 && result.view_error < 0.03;
    if (!there) result.settle_time = -1.0;
    if (there && result.settle_time < 0.0) result.settle_time = (k + 1) * dt;
  }
  return result;
}

TEST(BaseServo, HolonomicReachesTheFrontalPoseAtDopt) {
  Robot r;  // at the origin, looking along +x
  // Target at (5, 2) facing -x: the frontal pose is (3, 2) looking along +x, 3.6 m away.
  const Approach a = RunApproach(Kinematics::kHolonomic, r, {5.0, 2.0, M_PI}, {0.0, 0.0}, 12.0);
  RecordProperty("settle_time", std::to_string(a.settle_time));
  RecordProperty("position_error", std::to_string(a.position_error));
  RecordProperty("view_error", std::to_string(a.view_error));
  EXPECT_GT(a.settle_time, 0.0);
  EXPECT_LT(a.settle_time, 9.0) << a.settle_time;
  EXPECT_LT(a.position_error, 0.02);
  EXPECT_LT(a.view_error, 0.01);
  EXPECT_GT(a.pbvs_steps, 100);
  EXPECT_LE(a.max_speed, 0.6 + 1e-9);
}

TEST(BaseServo, UnicycleReachesTheFrontalPoseAtDopt) {
  Robot r;
  r.base.theta = 0.5 * M_PI;  // facing away from the goal direction
  r.pan = -0.5 * M_PI;        // camera toward +x
  const Approach a = RunApproach(Kinematics::kUnicycle, r, {5.0, 2.0, M_PI}, {0.0, 0.0}, 15.0);
  RecordProperty("settle_time", std::to_string(a.settle_time));
  RecordProperty("position_error", std::to_string(a.position_error));
  RecordProperty("view_error", std::to_string(a.view_error));
  EXPECT_GT(a.settle_time, 0.0);
  EXPECT_LT(a.settle_time, 12.0) << a.settle_time;
  EXPECT_LT(a.position_error, 0.05);
  EXPECT_LT(a.view_error, 0.02);
  EXPECT_GT(a.pbvs_steps, 100);
}

TEST(BaseServo, FollowsAMovingTargetWithSmallLag) {
  // The target walks sideways at 0.3 m/s; the goal moves with it (goal_follows_target).
  Robot r;
  r.base = {3.0, 0.0, 0.0};
  for (Kinematics k : {Kinematics::kHolonomic, Kinematics::kUnicycle}) {
    const Approach a = RunApproach(k, r, {5.0, 0.0, M_PI}, {0.0, 0.3}, 10.0);
    RecordProperty(k == Kinematics::kHolonomic ? "holonomic_lag" : "unicycle_lag",
                   std::to_string(a.position_error));
    EXPECT_LT(a.position_error, 0.1) << "kinematics " << static_cast<int>(k);
    EXPECT_LT(a.view_error, 0.03) << "kinematics " << static_cast<int>(k);
  }
}

TEST(ServoLimits, SaturationIsNeverExceeded) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  const ServoConfig config;
  const double dt = 1.0 / 30.0;
  int steps = 0;
  for (Kinematics kinematics : {Kinematics::kHolonomic, Kinematics::kUnicycle}) {
    RobotSpec spec = Spec(kinematics);
    spec.pan_min = -1.5;
    spec.pan_max = 1.5;
    for (int trial = 0; trial < 6; ++trial) {
      Robot r;
      r.base = {u(rng), u(rng), angle(rng)};
      Pose2 X_WG{u(rng), u(rng), angle(rng)};
      const Vector2 v_target(0.3 * std::cos(X_WG.theta), 0.3 * std::sin(X_WG.theta));
      ControllerState state;
      for (int k = 0; k < 240; ++k) {
        ServoInput in = Input(r);
        in.goal = GoalFor(FrontalGoal(X_WG, 2.0), 1, X_WG, v_target);
        in.measurement = Observe(r, spec, 1, X_WG);
        const ServoOutput out = ServoStep(config, spec, kRoom, state, in, dt);
        const ServoCommand& c = out.command;
        ++steps;
        ASSERT_LE(std::abs(c.pan_rate), spec.pan_max_rate + 1e-12);
        ASSERT_GE(r.pan + c.pan_rate * dt, spec.pan_min - 1e-12);
        ASSERT_LE(r.pan + c.pan_rate * dt, spec.pan_max + 1e-12);
        if (kinematics == Kinematics::kHolonomic) {
          ASSERT_LE(c.velocity_W.norm(), spec.max_speed + 1e-12);
          ASSERT_LE((c.velocity_W - r.velocity_W).norm(), spec.max_acceleration * dt + 1e-12);
        } else {
          ASSERT_LE(std::abs(c.forward_speed), spec.max_speed + 1e-12);
          ASSERT_LE(std::abs(c.forward_speed - r.forward_speed),
                    spec.max_acceleration * dt + 1e-12);
          ASSERT_LE(std::abs(c.turn_rate), spec.max_turn_rate + 1e-12);
        }
        state = out.next;
        Integrate(r, spec, c, dt);
        X_WG.x = std::clamp(X_WG.x + v_target.x() * dt, -8.0, 8.0);
        X_WG.y = std::clamp(X_WG.y + v_target.y() * dt, -8.0, 8.0);
      }
    }
  }
  EXPECT_EQ(steps, 2 * 6 * 240);
}

TEST(ReleasedMode, StopsWithinTheBrakingDistanceAndWatchesSlowly) {
  for (Kinematics kinematics : {Kinematics::kHolonomic, Kinematics::kUnicycle}) {
    const RobotSpec spec = Spec(kinematics);
    ServoConfig config;
    config.released_frame_rate = 2.0;
    const double dt = 1.0 / 30.0;
    Robot r;
    r.velocity_W = {0.6, 0.0};
    r.forward_speed = kinematics == Kinematics::kUnicycle ? 0.6 : 0.0;
    ControllerState state;
    double moved = 0.0;
    int steps_to_stop = -1;
    double pan_rate = 0.0;
    for (int k = 0; k < 60; ++k) {
      const ServoOutput out =
          ServoStep(config, spec, kRoom, state, Input(r, ServoMode::kReleased), dt);
      EXPECT_TRUE(out.command.camera_on);
      EXPECT_DOUBLE_EQ(out.command.frame_rate, 2.0);
      pan_rate = out.command.pan_rate;
      state = out.next;
      const Vector2 p0 = r.base.position();
      Integrate(r, spec, out.command, dt);
      moved += (r.base.position() - p0).norm();
      if (steps_to_stop < 0 && r.velocity_W.norm() == 0.0) steps_to_stop = k + 1;
    }
    // 0.6 m/s at 1 m/s^2: 0.18 m, plus the discrete steps (at most one step at speed).
    EXPECT_LE(moved, 0.6 * 0.6 / 2.0 + 0.6 * dt + 1e-9) << moved;
    EXPECT_GE(moved, 0.6 * 0.6 / 2.0 - 0.6 * dt) << moved;
    EXPECT_GE(steps_to_stop, 18);  // 0.6 s at 1 m/s^2 (one more step for rounding)
    EXPECT_LE(steps_to_stop, 19);
    EXPECT_NEAR(std::abs(pan_rate), config.released_sweep_rate, 1e-12);
  }
  ServoConfig off;
  off.released_frame_rate = 0.0;
  const ServoOutput out = ServoStep(off, Spec(Kinematics::kHolonomic), kRoom, {},
                                    Input(Robot{}, ServoMode::kReleased), 0.1);
  EXPECT_FALSE(out.command.camera_on);
  const ServoOutput idle = ServoStep(off, Spec(Kinematics::kHolonomic), kRoom, {},
                                     Input(Robot{}, ServoMode::kIdle), 0.1);
  EXPECT_FALSE(idle.command.camera_on);
  EXPECT_EQ(idle.command.pan_rate, 0.0);
}

TEST(ReleasedMode, SweepFindsATargetEnteringBehind) {
  const RobotSpec spec = Spec(Kinematics::kHolonomic);
  const ServoConfig config;
  Robot r;
  ControllerState state;
  const Pose2 X_WG{-3.0, 1.0, 0.0};  // behind the robot
  const double dt = 0.1;
  double found = -1.0;
  for (int k = 0; k < 300 && found < 0.0; ++k) {
    const ServoOutput out =
        ServoStep(config, spec, kRoom, state, Input(r, ServoMode::kReleased), dt);
    state = out.next;
    Integrate(r, spec, out.command, dt);
    if (Observe(r, spec, 1, X_WG)) found = (k + 1) * dt;
  }
  // From pan 0 at 0.3 rad/s to within 30 degrees of the bearing 2.82 rad: about 7.7 s.
  RecordProperty("found_time", std::to_string(found));
  EXPECT_GT(found, 0.0);
  EXPECT_LT(found, 9.0) << found;
}

// Tracks with measurements only when visible, from a start where the target is out of view.
double SearchTime(const ServoConfig& config, bool with_estimate, const Pose2& X_WG) {
  const RobotSpec spec = Spec(Kinematics::kHolonomic);
  Robot r;
  ControllerState state;
  const double dt = 1.0 / 30.0;
  for (int k = 0; k < 30 * 20; ++k) {
    ServoInput in = Input(r);
    in.goal.camera_goal = r.base;  // stay put: only the pan searches
    if (with_estimate) {
      in.goal.targets = {{1, X_WG, {0.0, 0.0}}};
      in.goal.aim_W = X_WG.position();
    }
    in.measurement = Observe(r, spec, 1, X_WG);
    if (in.measurement) return k * dt;
    const ServoOutput out = ServoStep(config, spec, kRoom, state, in, dt);
    EXPECT_NE(out.next.phase, SearchPhase::kTracking);
    state = out.next;
    Integrate(r, spec, out.command, dt);
  }
  return -1.0;
}

TEST(LostTarget, SearchFindsATargetOffToTheSide) {
  const ServoConfig config;
  const Pose2 X_WG{-0.5, 3.0, 0.0};  // bearing 1.74 rad (100 degrees) to the left
  // With the estimate: pointing at the predicted bearing finds it as fast as the pan turns.
  const double predicted = SearchTime(config, true, X_WG);
  EXPECT_GT(predicted, 0.0);
  EXPECT_LT(predicted, 1.2) << predicted;
  // Without: 1 s at the (unknown, so current) bearing, then sweeps of half-width 0.6, 1.2, 1.8
  // rad at 1 rad/s: visible once the pan passes 1.74 - 0.52 = 1.22 rad on the third sweep,
  // 1 + 0.6 + 1.8 + 2.42 = 5.8 s.
  const double swept = SearchTime(config, false, X_WG);
  EXPECT_GT(swept, 0.0);
  EXPECT_NEAR(swept, 5.8, 0.1) << swept;
  // Mirrored to the right it is found as well, one sweep later: the first sweep turns
  // counter-clockwise and the second, to -1.2 rad, stops just short of -1.22 rad.
  const double right = SearchTime(config, false, {-0.5, -3.0, 0.0});
  RecordProperty("predicted", std::to_string(predicted));
  RecordProperty("swept_left", std::to_string(swept));
  RecordProperty("swept_right", std::to_string(right));
  EXPECT_GT(right, 0.0);
  EXPECT_LT(right, 10.0) << right;
}

TEST(LostTarget, ReacquiresAfterOcclusionAtThePredictedBearing) {
  // Seen, then hidden for 1.5 s while walking on: the last bearing's rate carries the pan along.
  const RobotSpec spec = Spec(Kinematics::kHolonomic);
  const ServoConfig config;
  const double dt = 1.0 / 30.0;
  Robot r;
  ControllerState state;
  Pose2 X_WG{4.0, -1.0, M_PI};
  const Vector2 v(0.0, 0.6);
  double found_after = -1.0;
  for (int k = 0; k < 30 * 6; ++k) {
    const double t = k * dt;
    ServoInput in = Input(r);
    in.goal.camera_goal = r.base;
    const bool hidden = t > 1.0 && t < 2.5;
    in.measurement = hidden ? std::nullopt : Observe(r, spec, 1, X_WG);
    if (t >= 2.5 && found_after < 0.0 && in.measurement) found_after = t - 2.5;
    const ServoOutput out = ServoStep(config, spec, kRoom, state, in, dt);
    state = out.next;
    Integrate(r, spec, out.command, dt);
    X_WG.y += v.y() * dt;
  }
  EXPECT_GE(found_after, 0.0);
  EXPECT_LT(found_after, 0.1);  // still in view when it reappears
}

TEST(ServoConfigCheck, BadValuesAreNamed) {
  const RobotSpec spec = Spec(Kinematics::kHolonomic);
  ServoConfig bad;
  bad.pan_gain_at_zero = -1.0;
  EXPECT_THAT(test::InputErrorOf([&] { Validate(bad); }), HasSubstr("pan_gain_at_zero is -1"));
  bad = {};
  bad.pan_gain_at_infinity = 9.0;
  EXPECT_THAT(test::InputErrorOf([&] { Validate(bad); }),
              HasSubstr("pan_gain_at_infinity is 9 1/s with pan_gain_at_zero 4"));
  bad = {};
  bad.braking_fraction = 1.5;
  EXPECT_THAT(test::InputErrorOf([&] { Validate(bad); }), HasSubstr("braking_fraction is 1.5"));
  bad = {};
  bad.navigation.robot_radius = 0.0;
  EXPECT_THAT(test::InputErrorOf([&] { Validate(bad); }),
              HasSubstr("navigation robot_radius is 0 m"));
  EXPECT_THAT(test::InputErrorOf([&] { ServoStep({}, spec, kRoom, {}, Input(Robot{}), 0.0); }),
              HasSubstr("servo dt is 0 s"));
  ServoInput in = Input(Robot{});
  in.measurement = VisualMeasurement{};
  in.measurement->center.x() = NAN;
  EXPECT_THAT(test::InputErrorOf([&] { ServoStep({}, spec, kRoom, {}, in, 0.1); }),
              HasSubstr("servo measurement centre (nan"));
  RobotSpec slow = spec;
  slow.max_speed = 0.0;
  EXPECT_THAT(test::InputErrorOf([&] { ServoStep({}, slow, kRoom, {}, Input(Robot{}), 0.1); }),
              HasSubstr("max_speed 0"));
}

}  // namespace
}  // namespace vantage::servo
