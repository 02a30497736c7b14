#include "vantage/servo/servo.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpVelocityTwistMatrix.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/visual_features/vpFeatureThetaU.h>
#include <visp3/visual_features/vpFeatureTranslation.h>
#include <visp3/vs/vpAdaptiveGain.h>
#include <visp3/vs/vpServo.h>

#include "vantage/core/error.h"
#include "vantage/core/frames.h"
#include "vantage/core/geometry.h"

namespace vantage::servo {
namespace {

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }
bool NonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

// vpAdaptiveGain::initStandard divides by (gain_at_zero - gain_at_infinity): equal gains must go
// through initFromConstant.
vpAdaptiveGain MakeGain(double at_zero, double at_infinity, double slope) {
  vpAdaptiveGain gain;
  if (at_zero - at_infinity < 1e-12 || slope <= 0.0) {
    gain.initFromConstant(at_zero);
  } else {
    gain.initStandard(at_zero, at_infinity, slope);
  }
  return gain;
}

vpHomogeneousMatrix ToVisp(const Eigen::Isometry3d& X) {
  vpHomogeneousMatrix M;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) M[r][c] = X.linear()(r, c);
    M[r][3] = X.translation()(r);
  }
  return M;
}

// Speed (m/s) at which a base `distance` metres from its goal can still stop there braking at
// `deceleration`.
double ApproachSpeed(double distance, double deceleration) {
  return std::sqrt(2.0 * deceleration * std::max(distance, 0.0));
}

// The pan angle in [lo, hi] pointing at `angle` (relative to the base): of angle + 2 pi k, the one
// within the limits closest to the current pan `near`; the nearest limit when none is within.
double PanFor(double angle, double near, double lo, double hi) {
  const double a = near + WrapAngle(angle - near);
  double best = std::clamp(a, lo, hi);
  bool found = false;
  for (double candidate : {a, a - 2.0 * M_PI, a + 2.0 * M_PI}) {
    if (candidate < lo || candidate > hi) continue;
    if (!found || std::abs(candidate - near) < std::abs(best - near)) best = candidate;
    found = true;
  }
  return best;
}

void CheckInput(const ServoInput& in) {
  VANTAGE_THROW_UNLESS(std::isfinite(in.base.x) && std::isfinite(in.base.y) &&
                           std::isfinite(in.base.theta) && std::isfinite(in.pan),
                       "servo base pose (" << in.base.x << ", " << in.base.y << ", "
                                           << in.base.theta << ") or pan " << in.pan
                                           << " is not finite");
  VANTAGE_THROW_UNLESS(in.velocity_W.allFinite() && std::isfinite(in.forward_speed),
                       "servo velocity_W (" << in.velocity_W.x() << ", " << in.velocity_W.y()
                                            << ") or forward_speed " << in.forward_speed
                                            << " is not finite");
  const Pose2& g = in.goal.camera_goal;
  VANTAGE_THROW_UNLESS(
      std::isfinite(g.x) && std::isfinite(g.y) && std::isfinite(g.theta) &&
          in.goal.aim_W.allFinite() && std::isfinite(in.goal.aim_height),
      "servo goal (" << g.x << ", " << g.y << ", " << g.theta << ") or aim point is not finite");
  VANTAGE_THROW_UNLESS(!in.standby || in.standby->allFinite(), "servo standby point is not finite");
  for (const GoalTarget& t : in.goal.targets) {
    VANTAGE_THROW_UNLESS(std::isfinite(t.X_WG.x) && std::isfinite(t.X_WG.y) &&
                             std::isfinite(t.X_WG.theta) && t.velocity.allFinite(),
                         "servo goal target " << t.id << " is not finite");
  }
  if (in.measurement) {
    const VisualMeasurement& m = *in.measurement;
    VANTAGE_THROW_UNLESS(m.center.allFinite() && std::isfinite(m.depth),
                         "servo measurement centre (" << m.center.x() << ", " << m.center.y()
                                                      << ") or depth " << m.depth
                                                      << " m is not finite");
    if (m.X_CG) {
      VANTAGE_THROW_UNLESS(
          m.X_CG->matrix().allFinite() && m.X_CG->translation().z() > 0.0,
          "servo measurement X_CG has depth " << m.X_CG->translation().z() << " m");
    }
  }
}

// The goal now: latched relative to the reference target when the scheduler's goal changes, and
// carried along with that target's estimate. Returns the goal and its velocity in W.
struct MovingGoal {
  Pose2 pose;
  Vector2 velocity{0.0, 0.0};
};

MovingGoal UpdateGoal(const ServoConfig& config, const ServoGoal& goal, ControllerState& state) {
  const Pose2& g = goal.camera_goal;
  const bool follow = config.goal_follows_target && !goal.targets.empty() && !goal.meet;
  const int reference_id = follow ? goal.targets.front().id : 0;
  const bool changed = !state.has_goal || std::abs(g.x - state.latched_goal_W.x) > 1e-9 ||
                       std::abs(g.y - state.latched_goal_W.y) > 1e-9 ||
                       std::abs(WrapAngle(g.theta - state.latched_goal_W.theta)) > 1e-9 ||
                       state.reference_id != reference_id;
  if (!follow) {
    state.has_goal = true;
    state.latched_goal_W = g;
    state.reference_id = 0;
    return {g, Vector2::Zero()};
  }
  const GoalTarget& ref = goal.targets.front();
  const Eigen::Rotation2Dd R_WG(ref.X_WG.theta);
  if (changed) {
    state.has_goal = true;
    state.latched_goal_W = g;
    state.reference_id = reference_id;
    const Vector2 p_G = R_WG.inverse() * (g.position() - ref.X_WG.position());
    state.goal_in_reference = {p_G.x(), p_G.y(), WrapAngle(g.theta - ref.X_WG.theta)};
  }
  const Pose2& rel = state.goal_in_reference;
  const Vector2 p = ref.X_WG.position() + R_WG * rel.position();
  return {{p.x(), p.y(), WrapAngle(ref.X_WG.theta + rel.theta)}, ref.velocity};
}

// PBVS (ViSP): the planar camera velocity in W that regulates the pose of C* (the goal) in C
// (c*Mc) to the identity, with the robot's planar motions as joints: (vx_W, vy_W, yaw rate).
Vector2 PbvsVelocity(const ServoConfig& config, const RobotSpec& spec, const Pose2& goal,
                     const GoalTarget& target, const Eigen::Isometry3d& X_CG,
                     const Eigen::Isometry3d& X_WC, double& gain) {
  const Eigen::Isometry3d X_WCd = CameraPose(goal, 0.0, spec.mount_height);
  // The desired target pose in the desired camera, from the estimate that set the goal; the
  // measured one closes the loop on what the camera actually sees.
  const Eigen::Isometry3d X_CdG = X_WCd.inverse() * TargetPose(target.X_WG);
  const Eigen::Isometry3d X_CdC = X_CdG * X_CG.inverse();
  vpHomogeneousMatrix cdMc = ToVisp(X_CdC);

  vpServo task;
  task.setServo(vpServo::EYEINHAND_L_cVe_eJe);
  task.setInteractionMatrixType(vpServo::CURRENT);
  const vpAdaptiveGain lambda =
      MakeGain(config.base_gain_at_zero, config.base_gain_at_infinity, config.base_gain_slope);
  task.setLambda(lambda);
  vpVelocityTwistMatrix cVe;  // e = C: identity
  task.set_cVe(cVe);
  const Eigen::Matrix3d R_CW = X_WC.linear().transpose();
  vpMatrix eJe(6, 3, 0.0);
  for (int r = 0; r < 3; ++r) {
    eJe[r][0] = R_CW(r, 0);  // base moving along W's x
    eJe[r][1] = R_CW(r, 1);  // along W's y
  }
  eJe[4][2] = -1.0;  // a yaw about W's z is about -y of C
  task.set_eJe(eJe);
  vpFeatureTranslation t(vpFeatureTranslation::cdMc);
  vpFeatureThetaU tu(vpFeatureThetaU::cdRc);
  t.buildFrom(cdMc);
  tu.buildFrom(cdMc);
  // The task keeps pointers to these features: they must outlive computeControlLaw().
  task.addFeature(t);
  task.addFeature(tu);
  const vpColVector q = task.computeControlLaw();
  gain = lambda(task.getError());
  task.kill();
  return {q[0], q[1]};
}

struct PanResult {
  double rate = 0.0;
  double gain = 0.0;
  bool singular = false;
};

// IBVS (ViSP) of the pan: x of the target centre to 0, with the pan as the only joint, plus the
// feed-forward of the known relative motion `v_rel_C` (camera twist relative to the target, in C).
PanResult PanIbvs(const ServoConfig& config, double x, double y, double Z,
                  const vpColVector& v_rel_C) {
  vpServo task;
  task.setServo(vpServo::EYEINHAND_L_cVe_eJe);
  task.setInteractionMatrixType(vpServo::CURRENT);
  const vpAdaptiveGain lambda =
      MakeGain(config.pan_gain_at_zero, config.pan_gain_at_infinity, config.pan_gain_slope);
  task.setLambda(lambda);
  vpVelocityTwistMatrix cVe;  // the camera is on the pan axis: e = C
  task.set_cVe(cVe);
  vpMatrix eJe(6, 1, 0.0);
  eJe[4][0] = -1.0;  // pan about W's z = -y of C
  task.set_eJe(eJe);
  vpFeaturePoint s;
  vpFeaturePoint s_star;
  s.buildFrom(x, y, Z);
  s_star.buildFrom(0.0, y, Z);
  task.addFeature(s, s_star, vpFeaturePoint::selectX());
  const vpColVector q = task.computeControlLaw();
  const vpMatrix J = task.getTaskJacobian();
  PanResult result;
  result.gain = lambda(task.getError());
  task.kill();
  if (std::abs(J[0][0]) < config.singular_threshold) {
    result.singular = true;
    return result;
  }
  result.rate = q[0];
  if (config.pan_feedforward) {
    const vpMatrix L = s.interaction(vpFeaturePoint::selectX());
    const vpColVector x_dot = L * v_rel_C;
    result.rate -= x_dot[0] / J[0][0];
  }
  return result;
}

// Right-hand rule against head-on deadlocks: the safety filter alone lets two robots that want
// each other's place stop face to face. Within `range` of another robot, the part of the desired
// velocity toward it is turned into a sidestep to the right, more the closer it is, so that both
// robots of a pair swerve the same way and pass.
Vector2 GiveWay(const NavigationConfig& nav, const RobotSpec& spec, const Vector2& p,
                Vector2 desired, const std::vector<DiscObstacle>& others) {
  for (const DiscObstacle& o : others) {
    const Vector2 d = o.position - p;
    const double distance = d.norm();
    const double contact = nav.robot_radius + o.radius;
    const double range = contact + 4.0 * nav.clearance_margin + 0.3;
    if (distance >= range || distance < 1e-9) continue;
    const Vector2 toward = d / distance;
    const double closing = desired.dot(toward);
    if (closing <= 0.0) continue;
    const double weight = std::clamp((range - distance) / (range - contact), 0.0, 1.0);
    const Vector2 right(toward.y(), -toward.x());
    desired += weight * (-closing * toward + closing * right);
  }
  if (desired.norm() > spec.max_speed) desired *= spec.max_speed / desired.norm();
  return desired;
}

// Stepping aside: the safety filter only forbids what would touch within its short look-ahead,
// so a robot standing in the path of walkers that do not give way (targets) waits until nothing
// is admissible. When a disc moving at `o.velocity` would pass closer than contact plus the
// clearance margin within kEvadeHorizon, the velocity is chosen jointly against every walker:
// among the desired one and kEvadeDirections directions at full and half speed, each held
// (reached at max_acceleration from `velocity`) over kEvadeHorizon with the walkers on their
// lines, the one that intrudes least into any walker's clearance and stays off the walls, then
// nearest the desired velocity. Summing a push from each walker instead cancels out between two
// walkers closing from opposite sides. Other robots give way themselves (GiveWay and the safety
// filter): stepping aside from them as well makes pairs dodge each other off their goals.
Vector2 Evade(const NavigationConfig& nav, const RobotSpec& spec, const Region& region,
              const Vector2& p, const Vector2& velocity, const Vector2& desired,
              const std::vector<DiscObstacle>& others) {
  constexpr double kEvadeHorizon = 3.0;  // s
  constexpr double kEvadeStep = 0.1;     // s between the samples of a held velocity
  constexpr int kEvadeDirections = 24;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<const DiscObstacle*> walkers;
  for (const DiscObstacle& o : others) {
    const double speed = o.velocity.norm();
    if (o.gives_way) continue;
    const Vector2 d = p - o.position;
    const double clear = nav.robot_radius + o.radius + nav.clearance_margin;
    // Closest approach to the robot standing still, over the horizon.
    const double t =
        speed < 1e-9 ? 0.0 : std::clamp(d.dot(o.velocity) / (speed * speed), 0.0, kEvadeHorizon);
    if ((d - t * o.velocity).norm() < clear && (speed >= 0.05 || d.norm() < clear))
      walkers.push_back(&o);
  }
  if (walkers.empty()) return desired;

  // Holding `u`: the largest intrusion (m) into a walker's clearance, infinite when the robot's
  // disc would meet a wall or obstacle, and the smallest distance (m) to any walker's clearance
  // (negative inside it).
  struct Outcome {
    double intrusion = 0.0;
    double margin = kInf;
  };
  const auto hold = [&](const Vector2& u) {
    Vector2 q = p, v = velocity;
    Outcome outcome;
    for (double t = 0.0; t <= kEvadeHorizon + 1e-9; t += kEvadeStep) {
      for (const DiscObstacle* o : walkers) {
        const double clear = nav.robot_radius + o->radius + nav.clearance_margin;
        const double margin = (q - (o->position + t * o->velocity)).norm() - clear;
        outcome.intrusion = std::max(outcome.intrusion, -margin);
        outcome.margin = std::min(outcome.margin, margin);
      }
      if (t > 0.0 && PointClearance(region, q) < nav.robot_radius) {
        outcome.intrusion = kInf;
        return outcome;
      }
      Vector2 dv = u - v;
      const double reach = spec.max_acceleration * kEvadeStep;
      if (dv.norm() > reach) dv *= reach / dv.norm();
      q += (v + 0.5 * dv) * kEvadeStep;
      v += dv;
    }
    return outcome;
  };
  std::vector<Vector2> candidates{desired};
  for (double speed : {spec.max_speed, 0.5 * spec.max_speed}) {
    for (int k = 0; k < kEvadeDirections; ++k)
      candidates.push_back(speed * UnitVector(2.0 * M_PI * k / kEvadeDirections));
  }
  std::vector<Outcome> outcomes;
  double least = kInf;
  for (const Vector2& u : candidates) {
    outcomes.push_back(hold(u));
    least = std::min(least, outcomes.back().intrusion);
  }
  if (!std::isfinite(least)) return desired;
  // A centimetre of intrusion is worth more than any velocity error: of the candidates within 1 cm
  // of the least intrusion (measured from the least, so that the choice cannot drift a centimetre
  // at a time through the candidates' order), the nearest to the desired velocity; between equally
  // near ones (every direction at one speed is as far from a desired standstill), the one that
  // keeps farthest from the walkers. When every candidate intrudes (walkers closing in from
  // several sides), the nearest to the current velocity instead, the one the base reaches
  // soonest: re-aimed at the goal every step, the escape turned back and forth on the walkers'
  // noisy velocities and the robot stood where it was.
  const bool trapped = least > 0.01;
  const Vector2 reference = trapped ? velocity : desired;
  size_t best = 0;
  double best_error = kInf, best_margin = -kInf;
  for (size_t k = 0; k < candidates.size(); ++k) {
    if (outcomes[k].intrusion > least + 0.01) continue;
    const double error = (candidates[k] - reference).squaredNorm();
    if (error < best_error - 1e-9 ||
        (error <= best_error + 1e-9 && outcomes[k].margin > best_margin)) {
      best = k;
      best_error = std::min(best_error, error);
      best_margin = outcomes[k].margin;
    }
  }
  return candidates[best];
}

// The base command toward the goal, through the navigation layer.
struct BaseResult {
  ServoCommand command;
  bool pbvs = false;
  bool detour = false;
  Vector2 waypoint{0.0, 0.0};
  double gain = 0.0;
  SafeCommand safe;
};

BaseResult TrackBase(const ServoConfig& config, const RobotSpec& spec, const Region& region,
                     const ServoInput& in, const MovingGoal& goal, const Eigen::Isometry3d& X_WC,
                     double dt) {
  BaseResult result;
  const Vector2 p = in.base.position();
  const double a = config.braking_fraction * spec.max_acceleration;
  const Vector2 error = goal.pose.position() - p;
  const double distance = error.norm();
  const vpAdaptiveGain gain =
      MakeGain(config.base_gain_at_zero, config.base_gain_at_infinity, config.base_gain_slope);

  Vector2 feedback = Vector2::Zero();
  const GoalTarget* seen = nullptr;
  if (in.measurement && in.measurement->X_CG) {
    for (const GoalTarget& t : in.goal.targets) {
      if (t.id == in.measurement->target_id) seen = &t;
    }
  }
  const std::vector<Vector2> path =
      PlanPath(region, p, goal.pose.position(),
               config.navigation.robot_radius + config.navigation.clearance_margin);
  result.detour = path.size() > 1;
  result.waypoint = path.empty() ? goal.pose.position() : path.front();
  if (result.detour) {
    double remaining = (path.front() - p).norm();
    for (size_t i = 1; i < path.size(); ++i) remaining += (path[i] - path[i - 1]).norm();
    result.gain = gain(remaining);
    const double speed =
        std::min({spec.max_speed, ApproachSpeed(remaining, a), result.gain * remaining});
    feedback = speed * (path.front() - p).normalized();
  } else if (distance > config.goal_tolerance) {
    if (seen != nullptr) {
      feedback =
          PbvsVelocity(config, spec, goal.pose, *seen, *in.measurement->X_CG, X_WC, result.gain);
      result.pbvs = true;
    } else {
      result.gain = gain(distance);
      feedback = result.gain * error;
    }
    const double cap = std::min(spec.max_speed, ApproachSpeed(distance - config.goal_tolerance, a));
    if (feedback.norm() > cap) feedback *= cap / feedback.norm();
  }
  Vector2 desired = feedback + goal.velocity;
  if (desired.norm() > spec.max_speed) desired *= spec.max_speed / desired.norm();
  desired = Evade(config.navigation, spec, region, p, in.velocity_W,
                  GiveWay(config.navigation, spec, p, desired, in.others), in.others);

  if (spec.kinematics == Kinematics::kHolonomic) {
    result.safe =
        SafeHolonomic(region, in.others, config.navigation, spec, p, in.velocity_W, desired, dt);
    result.command.velocity_W = result.safe.velocity_W;
  } else {
    double v_pref = 0.0;
    double w_pref = 0.0;
    if (desired.norm() > 1e-9) {
      const Vector2 heading = UnitVector(in.base.theta);
      double heading_error = WrapAngle(std::atan2(desired.y(), desired.x()) - in.base.theta);
      v_pref = desired.dot(heading);
      if (config.allow_reverse && std::abs(heading_error) > 0.5 * M_PI) {
        heading_error = WrapAngle(heading_error - M_PI);
      } else {
        v_pref = std::max(v_pref, 0.0);
      }
      w_pref =
          std::clamp(config.heading_gain * heading_error, -spec.max_turn_rate, spec.max_turn_rate);
    }
    result.safe = SafeUnicycle(region, in.others, config.navigation, spec, in.base,
                               in.forward_speed, v_pref, w_pref, dt);
    result.command.forward_speed = result.safe.forward_speed;
    result.command.turn_rate = result.safe.turn_rate;
    result.command.velocity_W = result.safe.velocity_W;
  }
  return result;
}

// Brakes the base at max_acceleration, straight ahead.
ServoCommand Brake(const RobotSpec& spec, const ServoInput& in, double dt) {
  ServoCommand c;
  const double dv = spec.max_acceleration * dt;
  if (spec.kinematics == Kinematics::kHolonomic) {
    const double speed = in.velocity_W.norm();
    c.velocity_W = speed > dv ? Vector2(in.velocity_W * (1.0 - dv / speed)) : Vector2::Zero();
  } else {
    const double v = in.forward_speed;
    c.forward_speed = std::abs(v) > dv ? v - std::copysign(dv, v) : 0.0;
    c.velocity_W = c.forward_speed * UnitVector(in.base.theta);
  }
  return c;
}

// The pan while the target is not seen: toward the predicted bearing, then sweeping (see the
// header).
double SearchPan(const ServoConfig& config, const RobotSpec& spec, const ServoInput& in,
                 ControllerState& state, double base_turn) {
  const double view = in.base.theta + in.pan;
  double bearing = view;
  if (!in.goal.targets.empty()) {
    const Vector2 d = in.goal.aim_W - in.base.position();
    if (d.norm() > 1e-6) bearing = std::atan2(d.y(), d.x());
  } else if (state.has_bearing) {
    const double horizon = std::min(state.lost_time, config.search_predict_time);
    bearing = state.last_bearing_W + state.last_bearing_rate * horizon;
  }
  if (state.lost_time <= config.search_predict_time) {
    state.phase = SearchPhase::kPredicted;
    const double target = PanFor(bearing - in.base.theta, in.pan, spec.pan_min, spec.pan_max);
    return config.search_point_gain * (target - in.pan) - base_turn;
  }
  if (state.phase != SearchPhase::kSweep) {
    state.phase = SearchPhase::kSweep;
    state.sweep_half_width = config.search_half_width;
    state.sweep_center_W = bearing;
    state.sweep_direction = WrapAngle(bearing - (in.base.theta + in.pan)) >= 0.0 ? 1.0 : -1.0;
  }
  if (!in.goal.targets.empty()) state.sweep_center_W = bearing;
  const double center =
      PanFor(state.sweep_center_W - in.base.theta, in.pan, spec.pan_min, spec.pan_max);
  const double lo = std::max(spec.pan_min, center - state.sweep_half_width);
  const double hi = std::min(spec.pan_max, center + state.sweep_half_width);
  const double full = spec.pan_max - spec.pan_min;
  if (state.sweep_direction > 0.0 && in.pan >= hi - 1e-9) {
    state.sweep_direction = -1.0;
    state.sweep_half_width = std::min(state.sweep_half_width + config.search_width_step, full);
  } else if (state.sweep_direction < 0.0 && in.pan <= lo + 1e-9) {
    state.sweep_direction = 1.0;
    state.sweep_half_width = std::min(state.sweep_half_width + config.search_width_step, full);
  }
  return state.sweep_direction * config.search_sweep_rate;
}

}  // namespace

void Validate(const ServoConfig& c) {
  VANTAGE_THROW_UNLESS(Positive(c.pan_gain_at_zero),
                       "servo pan_gain_at_zero is " << c.pan_gain_at_zero << " 1/s");
  VANTAGE_THROW_UNLESS(
      Positive(c.pan_gain_at_infinity) && c.pan_gain_at_infinity <= c.pan_gain_at_zero,
      "servo pan_gain_at_infinity is " << c.pan_gain_at_infinity << " 1/s with pan_gain_at_zero "
                                       << c.pan_gain_at_zero);
  VANTAGE_THROW_UNLESS(NonNegative(c.pan_gain_slope),
                       "servo pan_gain_slope is " << c.pan_gain_slope);
  VANTAGE_THROW_UNLESS(Positive(c.default_depth),
                       "servo default_depth is " << c.default_depth << " m");
  VANTAGE_THROW_UNLESS(Positive(c.singular_threshold),
                       "servo singular_threshold is " << c.singular_threshold);
  VANTAGE_THROW_UNLESS(Positive(c.base_gain_at_zero),
                       "servo base_gain_at_zero is " << c.base_gain_at_zero << " 1/s");
  VANTAGE_THROW_UNLESS(
      Positive(c.base_gain_at_infinity) && c.base_gain_at_infinity <= c.base_gain_at_zero,
      "servo base_gain_at_infinity is " << c.base_gain_at_infinity << " 1/s with base_gain_at_zero "
                                        << c.base_gain_at_zero);
  VANTAGE_THROW_UNLESS(NonNegative(c.base_gain_slope),
                       "servo base_gain_slope is " << c.base_gain_slope);
  VANTAGE_THROW_UNLESS(Positive(c.braking_fraction) && c.braking_fraction <= 1.0,
                       "servo braking_fraction is " << c.braking_fraction);
  VANTAGE_THROW_UNLESS(Positive(c.goal_tolerance),
                       "servo goal_tolerance is " << c.goal_tolerance << " m");
  VANTAGE_THROW_UNLESS(Positive(c.heading_gain),
                       "servo heading_gain is " << c.heading_gain << " 1/s");
  VANTAGE_THROW_UNLESS(NonNegative(c.search_predict_time),
                       "servo search_predict_time is " << c.search_predict_time << " s");
  VANTAGE_THROW_UNLESS(Positive(c.search_point_gain),
                       "servo search_point_gain is " << c.search_point_gain << " 1/s");
  VANTAGE_THROW_UNLESS(Positive(c.search_sweep_rate),
                       "servo search_sweep_rate is " << c.search_sweep_rate << " rad/s");
  VANTAGE_THROW_UNLESS(Positive(c.search_half_width),
                       "servo search_half_width is " << c.search_half_width << " rad");
  VANTAGE_THROW_UNLESS(NonNegative(c.search_width_step),
                       "servo search_width_step is " << c.search_width_step << " rad");
  VANTAGE_THROW_UNLESS(NonNegative(c.released_frame_rate),
                       "servo released_frame_rate is " << c.released_frame_rate << " Hz");
  VANTAGE_THROW_UNLESS(Positive(c.tracking_frame_rate),
                       "servo tracking_frame_rate is " << c.tracking_frame_rate << " Hz");
  VANTAGE_THROW_UNLESS(NonNegative(c.released_sweep_rate),
                       "servo released_sweep_rate is " << c.released_sweep_rate << " rad/s");
  Validate(c.navigation);
}

ServoOutput ServoStep(const ServoConfig& config, const RobotSpec& spec, const Region& region,
                      const ControllerState& state, const ServoInput& input, double dt) {
  Validate(config);
  VANTAGE_THROW_UNLESS(std::isfinite(dt) && dt > 0.0, "servo dt is " << dt << " s");
  VANTAGE_THROW_UNLESS(
      Positive(spec.max_speed) && Positive(spec.max_acceleration) && Positive(spec.max_turn_rate) &&
          Positive(spec.pan_max_rate) && spec.pan_min < spec.pan_max,
      "servo robot " << spec.id << " has limits max_speed " << spec.max_speed
                     << ", max_acceleration " << spec.max_acceleration << ", max_turn_rate "
                     << spec.max_turn_rate << ", pan_max_rate " << spec.pan_max_rate << ", pan ["
                     << spec.pan_min << ", " << spec.pan_max << "]");
  CheckInput(input);

  ServoOutput out;
  out.next = state;
  ControllerState& next = out.next;
  ServoDiagnostics& diag = out.diagnostics;
  ServoCommand& command = out.command;
  double pan_rate = 0.0;

  if (input.mode != ServoMode::kTrack) {
    command = Brake(spec, input, dt);
    next.has_goal = false;
    next.phase = SearchPhase::kTracking;
    next.lost_time = 0.0;
    if (input.mode == ServoMode::kReleased) {
      // Through the navigation layer, so a waiting robot still gets out of the way.
      const MovingGoal wait{
          input.standby ? Pose2{input.standby->x(), input.standby->y(), 0.0} : input.base,
          Vector2::Zero()};
      const Eigen::Isometry3d X_WC = CameraPose(input.base, input.pan, spec.mount_height);
      const BaseResult base = TrackBase(config, spec, region, input, wait, X_WC, dt);
      command = base.command;
      diag.detour = base.detour;
      diag.waypoint = base.waypoint;
      diag.safety_modified = base.safe.modified;
      diag.braking = base.safe.braking;
      command.camera_on = config.released_frame_rate > 0.0;
      command.frame_rate = config.released_frame_rate;
      if (next.released_direction > 0.0 && input.pan >= spec.pan_max - 1e-9) {
        next.released_direction = -1.0;
      } else if (next.released_direction < 0.0 && input.pan <= spec.pan_min + 1e-9) {
        next.released_direction = 1.0;
      }
      pan_rate = next.released_direction * config.released_sweep_rate;
    }
  } else {
    const Eigen::Isometry3d X_WC = CameraPose(input.base, input.pan, spec.mount_height);
    const MovingGoal goal = UpdateGoal(config, input.goal, next);
    diag.goal_W = goal.pose;
    diag.goal_distance = (goal.pose.position() - input.base.position()).norm();

    const BaseResult base = TrackBase(config, spec, region, input, goal, X_WC, dt);
    command = base.command;
    command.camera_on = true;
    command.frame_rate = config.tracking_frame_rate;
    diag.pbvs = base.pbvs;
    diag.detour = base.detour;
    diag.waypoint = base.waypoint;
    diag.base_gain = base.gain;
    diag.safety_modified = base.safe.modified;
    diag.braking = base.safe.braking;
    diag.clearance = base.safe.clearance;

    if (input.measurement) {
      const VisualMeasurement& m = *input.measurement;
      const double x = m.center.x();
      const double y = m.center.y();
      // Depth: measured, else from the pose, else from the estimated aim point, else the default.
      double Z = m.depth;
      if (!(Z > 0.0) && m.X_CG) Z = m.X_CG->translation().z();
      if (!(Z > 0.0) && !input.goal.targets.empty()) {
        const Eigen::Vector3d p_WA(input.goal.aim_W.x(), input.goal.aim_W.y(),
                                   input.goal.aim_height);
        Z = (X_WC.inverse() * p_WA).z();
      }
      if (!(Z > 0.05)) Z = config.default_depth;

      // The camera's twist relative to the target over the step, in C.
      Vector2 target_velocity = Vector2::Zero();
      for (const GoalTarget& t : input.goal.targets) {
        if (t.id == m.target_id) target_velocity = t.velocity;
      }
      const Vector2 v_rel_W = command.velocity_W - target_velocity;
      const Eigen::Vector3d v_rel_C =
          X_WC.linear().transpose() * Eigen::Vector3d(v_rel_W.x(), v_rel_W.y(), 0.0);
      vpColVector twist(6, 0.0);
      for (int i = 0; i < 3; ++i) twist[i] = v_rel_C(i);
      twist[4] = -command.turn_rate;
      const PanResult pan = PanIbvs(config, x, y, Z, twist);
      pan_rate = pan.rate;
      diag.pan_gain = pan.gain;
      diag.singular = pan.singular;
      diag.image_error = x;

      const double bearing = input.base.theta + input.pan - std::atan(x);
      next.last_bearing_rate = next.has_bearing && next.lost_time == 0.0
                                   ? WrapAngle(bearing - next.last_bearing_W) / dt
                                   : 0.0;
      next.last_bearing_W = bearing;
      next.has_bearing = true;
      next.lost_time = 0.0;
      next.phase = SearchPhase::kTracking;
    } else {
      next.lost_time += dt;
      pan_rate = SearchPan(config, spec, input, next, command.turn_rate);
    }
  }

  // Pan limits: the rate limit, then a rate that cannot carry the pan past a joint limit in dt.
  const double limited = std::clamp(pan_rate, -spec.pan_max_rate, spec.pan_max_rate);
  const double within =
      std::clamp(limited, (spec.pan_min - input.pan) / dt, (spec.pan_max - input.pan) / dt);
  diag.pan_at_limit = std::abs(within - limited) > 1e-12;
  command.pan_rate = std::clamp(within, -spec.pan_max_rate, spec.pan_max_rate);
  next.previous = command;
  return out;
}

}  // namespace vantage::servo
