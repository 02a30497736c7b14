#include "vantage/sim/world.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>

#include "vantage/core/error.h"
#include "vantage/core/random.h"
#include "vantage/model/body_frames.h"
#include "vantage/model/energy.h"

namespace vantage::sim {
namespace {

// The initial generator state of a random target: distinct for every (seed, id) pair.
std::uint64_t TargetSeed(std::uint32_t seed, int id) {
  return Mix64((std::uint64_t{seed} << 32) | static_cast<std::uint32_t>(id));
}

// True when a body may move straight from `a` to `b`: `b` is free and the segment meets no
// obstacle and crosses no wall.
bool PathClear(const Region& region, const Vector2& a, const Vector2& b) {
  return IsFree(region, b) && HasLineOfSight(region, a, b);
}

void CheckBelongs(const Scenario& scenario, const WorldState& state) {
  VANTAGE_THROW_UNLESS(state.robots.size() == scenario.robots.size(),
                       "world state has " << state.robots.size() << " robots, the scenario "
                                          << scenario.robots.size());
  VANTAGE_THROW_UNLESS(state.targets.size() == scenario.targets.size(),
                       "world state has " << state.targets.size() << " targets, the scenario "
                                          << scenario.targets.size());
  for (size_t i = 0; i < state.robots.size(); ++i) {
    VANTAGE_THROW_UNLESS(state.robots[i].id == scenario.robots[i].id,
                         "world state robot " << i << " has id " << state.robots[i].id
                                              << ", the scenario's " << scenario.robots[i].id);
  }
  for (size_t i = 0; i < state.targets.size(); ++i) {
    VANTAGE_THROW_UNLESS(state.targets[i].id == scenario.targets[i].id,
                         "world state target " << i << " has id " << state.targets[i].id
                                               << ", the scenario's " << scenario.targets[i].id);
  }
}

bool PositiveFinite(double v) { return std::isfinite(v) && v > 0.0; }

void ValidateRobot(const RobotSpec& r, const Region& region) {
  const int id = r.id;
  VANTAGE_THROW_UNLESS(PositiveFinite(r.max_speed),
                       "robot " << id << " max_speed is " << r.max_speed << " m/s");
  VANTAGE_THROW_UNLESS(PositiveFinite(r.max_acceleration),
                       "robot " << id << " max_acceleration is " << r.max_acceleration << " m/s^2");
  VANTAGE_THROW_UNLESS(PositiveFinite(r.max_turn_rate),
                       "robot " << id << " max_turn_rate is " << r.max_turn_rate << " rad/s");
  VANTAGE_THROW_UNLESS(PositiveFinite(r.pan_max_rate),
                       "robot " << id << " pan_max_rate is " << r.pan_max_rate << " rad/s");
  VANTAGE_THROW_UNLESS(PositiveFinite(r.mount_height),
                       "robot " << id << " mount_height is " << r.mount_height << " m");
  VANTAGE_THROW_UNLESS(
      std::isfinite(r.pan_min) && std::isfinite(r.pan_max) && r.pan_min < r.pan_max,
      "robot " << id << " pan limits are [" << r.pan_min << ", " << r.pan_max << "] rad");
  VANTAGE_THROW_UNLESS(r.pan_start >= r.pan_min && r.pan_start <= r.pan_max,
                       "robot " << id << " pan_start is " << r.pan_start << " rad, limits ["
                                << r.pan_min << ", " << r.pan_max << "]");
  Validate(r.energy, "robot " + std::to_string(id));
  VANTAGE_THROW_UNLESS(
      std::isfinite(r.charge) && r.charge <= r.energy.capacity,
      "robot " << id << " charge is " << r.charge << " J, capacity " << r.energy.capacity << " J");
  VANTAGE_THROW_UNLESS(std::isfinite(r.start.x) && std::isfinite(r.start.y) &&
                           std::isfinite(r.start.theta) && IsFree(region, r.start.position()),
                       "robot " << id << " starts at (" << r.start.x << ", " << r.start.y << ", "
                                << r.start.theta << "), not free");
}

void ValidateTarget(const TargetSpec& t) {
  const TrajectorySpec& tr = t.trajectory;
  const int id = t.id;
  VANTAGE_THROW_UNLESS(tr.start.allFinite(), "target " << id << " start is (" << tr.start.x()
                                                       << ", " << tr.start.y() << ")");
  VANTAGE_THROW_UNLESS(!tr.facing || std::isfinite(*tr.facing),
                       "target " << id << " facing is " << *tr.facing << " rad");
  switch (tr.kind) {
    case TrajectoryKind::kConstantVelocity:
      VANTAGE_THROW_UNLESS(tr.velocity.allFinite(), "target " << id << " velocity is ("
                                                              << tr.velocity.x() << ", "
                                                              << tr.velocity.y() << ")");
      break;
    case TrajectoryKind::kWaypoints: {
      const size_t n = tr.waypoints.size();
      VANTAGE_THROW_UNLESS(n > 0, "target " << id << " has no waypoints");
      VANTAGE_THROW_UNLESS(
          tr.speeds.size() == 1 || tr.speeds.size() == n,
          "target " << id << " has " << tr.speeds.size() << " speeds for " << n << " legs");
      for (const Vector2& p : tr.waypoints) {
        VANTAGE_THROW_UNLESS(p.allFinite(),
                             "target " << id << " waypoint (" << p.x() << ", " << p.y() << ")");
      }
      for (double v : tr.speeds) {
        VANTAGE_THROW_UNLESS(PositiveFinite(v), "target " << id << " leg speed is " << v << " m/s");
      }
      break;
    }
    case TrajectoryKind::kRandom:
      VANTAGE_THROW_UNLESS(PositiveFinite(tr.speed),
                           "target " << id << " speed is " << tr.speed << " m/s");
      VANTAGE_THROW_UNLESS(std::isfinite(tr.heading),
                           "target " << id << " heading is " << tr.heading << " rad");
      VANTAGE_THROW_UNLESS(std::isfinite(tr.manoeuvre_index) && tr.manoeuvre_index >= 0.0,
                           "target " << id << " manoeuvre_index is " << tr.manoeuvre_index);
      break;
  }
}

// The facing of a target moving with `velocity` that faced `last`.
double Facing(const TrajectorySpec& trajectory, const Vector2& velocity, double last) {
  if (trajectory.facing) return WrapAngle(*trajectory.facing);
  if (velocity.norm() > 0.0) return std::atan2(velocity.y(), velocity.x());
  return last;
}

double LegSpeed(const TrajectorySpec& trajectory, size_t leg) {
  return trajectory.speeds.size() == 1 ? trajectory.speeds[0] : trajectory.speeds[leg];
}

TargetState StartTarget(const TargetSpec& spec, std::uint32_t seed) {
  const TrajectorySpec& tr = spec.trajectory;
  TargetState t;
  t.id = spec.id;
  switch (tr.kind) {
    case TrajectoryKind::kConstantVelocity:
      t.velocity = tr.velocity;
      break;
    case TrajectoryKind::kWaypoints: {
      const Vector2 leg = tr.waypoints[0] - tr.start;
      if (leg.norm() > 0.0) t.velocity = LegSpeed(tr, 0) * leg.normalized();
      break;
    }
    case TrajectoryKind::kRandom:
      t.heading = WrapAngle(tr.heading);
      t.velocity = tr.speed * UnitVector(t.heading);
      t.rng_state = TargetSeed(seed, spec.id);
      break;
  }
  t.X_WG = {tr.start.x(), tr.start.y(), Facing(tr, t.velocity, 0.0)};
  t.present = tr.enter_time <= 0.0;
  if (!t.present) t.velocity = Vector2::Zero();  // it waits, facing the way it will walk in
  return t;
}

void MoveTarget(TargetState& t, const TargetSpec& spec, const Region& region, double time,
                double dt) {
  const TrajectorySpec& tr = spec.trajectory;
  Vector2 p = t.X_WG.position();
  switch (tr.kind) {
    case TrajectoryKind::kConstantVelocity:
      p = tr.start + time * tr.velocity;  // exact at every time, not integrated
      t.velocity = tr.velocity;
      t.X_WG = {p.x(), p.y(), Facing(tr, t.velocity, t.X_WG.theta)};
      return;
    case TrajectoryKind::kWaypoints: {
      const int n = static_cast<int>(tr.waypoints.size());
      double left = dt;  // time left in this step (s)
      Vector2 direction(0.0, 0.0);
      while (left > 0.0 && t.leg < n) {
        const Vector2 to = tr.waypoints[t.leg] - p;
        const double distance = to.norm();
        const double speed = LegSpeed(tr, t.leg);
        if (distance > 0.0) direction = to / distance;
        if (distance <= speed * left) {  // reach the waypoint, carry the time left on
          p = tr.waypoints[t.leg];
          left -= distance / speed;
          ++t.leg;
        } else {
          p += speed * left * direction;
          left = 0.0;
        }
      }
      t.velocity = Vector2::Zero();
      if (t.leg < n) {  // heading for the current leg's end (its start, when just turned)
        const Vector2 to = tr.waypoints[t.leg] - p;
        if (to.norm() > 0.0) t.velocity = LegSpeed(tr, t.leg) * to.normalized();
      }
      // Face the last leg walked this step, also on the step that ends at the last point.
      const double facing =
          direction.norm() > 0.0 ? std::atan2(direction.y(), direction.x()) : t.X_WG.theta;
      t.X_WG = {p.x(), p.y(), tr.facing ? WrapAngle(*tr.facing) : facing};
      return;
    }
    case TrajectoryKind::kRandom: {
      if (tr.manoeuvre_index > 0.0) {
        t.heading += tr.manoeuvre_index * std::sqrt(dt) * NextGaussian(t.rng_state);
      }
      t.heading = WrapAngle(t.heading);
      const Vector2 next = p + dt * tr.speed * UnitVector(t.heading);
      if (PathClear(region, p, next)) {
        p = next;
      } else {  // turn back from walls and obstacles, staying put this step
        t.heading = WrapAngle(t.heading + M_PI);
      }
      t.velocity = tr.speed * UnitVector(t.heading);
      t.X_WG = {p.x(), p.y(), Facing(tr, t.velocity, t.X_WG.theta)};
      return;
    }
  }
}

// Steps a target over (time - dt, time]: it waits for its entry, then moves with the time since
// entering, and is gone once it has left the boundary.
void StepTarget(TargetState& t, const TargetSpec& spec, const Region& region, double time,
                double dt) {
  const double enter = spec.trajectory.enter_time;
  // Step times accumulate rounding: an entry within a nanosecond of the step's end happens now.
  if (t.left || time < enter - 1e-9) return;
  t.present = true;
  const double since = std::max(0.0, time - enter);
  MoveTarget(t, spec, region, since, std::min(dt, since));
  if (!Contains(region.boundary, t.X_WG.position())) {
    t.present = false;
    t.left = true;
    t.velocity = Vector2::Zero();
  }
}

// The largest f in [0, 1] such that the base may move from the pose at 0 to the pose at f.
double FreeFraction(const Region& region, const Vector2& p0,
                    const std::function<Vector2(double)>& position_at) {
  if (PathClear(region, p0, position_at(1.0))) return 1.0;
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (PathClear(region, p0, position_at(mid)) ? lo : hi) = mid;
  }
  return lo;
}

void StepRobot(RobotWorldState& r, const RobotSpec& spec, const Region& region,
               const RobotCommand& command, double dt) {
  r.camera_on = false;
  r.pan_rate = 0.0;
  r.turn_rate = 0.0;
  if (r.charge <= 0.0) {  // dead: no motion, no pan, no camera, nothing drawn
    r.velocity_W = Vector2::Zero();
    r.forward_speed = 0.0;
    return;
  }
  const Vector2 p0 = r.base.position();
  const double theta0 = r.base.theta;
  const double max_dv = spec.max_acceleration * dt;
  std::function<Vector2(double)> position_at;
  double speed = 0.0;  // |velocity| over the step (m/s)
  double omega = 0.0;  // heading rate (rad/s)
  if (spec.kinematics == Kinematics::kHolonomic) {
    Vector2 desired = command.velocity_W;
    if (desired.norm() > spec.max_speed) desired *= spec.max_speed / desired.norm();
    Vector2 dv = desired - r.velocity_W;
    if (dv.norm() > max_dv) dv *= max_dv / dv.norm();
    Vector2 v = r.velocity_W + dv;
    if (v.norm() > spec.max_speed) v *= spec.max_speed / v.norm();
    r.velocity_W = v;
    r.forward_speed = 0.0;
    speed = v.norm();
    position_at = [p0, v, dt](double f) { return Vector2(p0 + f * dt * v); };
  } else {
    const double desired = std::clamp(command.forward_speed, -spec.max_speed, spec.max_speed);
    double v = r.forward_speed + std::clamp(desired - r.forward_speed, -max_dv, max_dv);
    v = std::clamp(v, -spec.max_speed, spec.max_speed);
    omega = std::clamp(command.turn_rate, -spec.max_turn_rate, spec.max_turn_rate);
    r.forward_speed = v;
    speed = std::abs(v);
    position_at = [p0, theta0, v, omega, dt](double f) {
      const double tau = f * dt;
      const double turn = omega * tau;
      if (std::abs(turn) < 1e-9) {  // the chord of a nearly straight arc
        return Vector2(p0 + v * tau * UnitVector(theta0 + 0.5 * turn));
      }
      const double radius = v / omega;
      return Vector2(p0.x() + radius * (std::sin(theta0 + turn) - std::sin(theta0)),
                     p0.y() - radius * (std::cos(theta0 + turn) - std::cos(theta0)));
    };
    r.velocity_W = v * UnitVector(theta0 + omega * dt);
  }
  double fraction = speed > 0.0 ? FreeFraction(region, p0, position_at) : 0.0;
  Vector2 p = p0;
  if (fraction > 0.0) p = position_at(fraction);
  if (speed > 0.0 && fraction < 1.0) {  // stopped at a wall or an obstacle
    r.velocity_W = Vector2::Zero();
    r.forward_speed = 0.0;
  }
  const double moved = speed * dt * fraction;
  r.base = {p.x(), p.y(), WrapAngle(theta0 + omega * dt)};
  r.turn_rate = omega;

  const double rate = std::clamp(command.pan_rate, -spec.pan_max_rate, spec.pan_max_rate);
  const double pan = std::clamp(r.pan + rate * dt, spec.pan_min, spec.pan_max);
  const double panned = std::abs(pan - r.pan);
  r.pan_rate = (pan - r.pan) / dt;
  r.pan = pan;
  r.camera_on = command.camera_on;

  // The step that empties the battery draws what is left: the charge never goes below 0.
  const double energy =
      std::min(EnergyDrawn(spec.energy, moved, panned, dt, r.camera_on), r.charge);
  r.charge -= energy;
  r.energy += energy;
  r.distance += moved;
  r.pan_travel += panned;
}

void CheckCommand(const RobotCommand& c) {
  VANTAGE_THROW_UNLESS(c.velocity_W.allFinite() && std::isfinite(c.forward_speed) &&
                           std::isfinite(c.turn_rate) && std::isfinite(c.pan_rate),
                       "command for robot "
                           << c.robot_id << " is not finite: velocity_W (" << c.velocity_W.x()
                           << ", " << c.velocity_W.y() << "), forward_speed " << c.forward_speed
                           << ", turn_rate " << c.turn_rate << ", pan_rate " << c.pan_rate);
}

}  // namespace

WorldState StartWorld(const Scenario& scenario) {
  VANTAGE_THROW_UNLESS(
      scenario.region.boundary.vertices.size() >= 3,
      "scenario region boundary has " << scenario.region.boundary.vertices.size() << " vertices");
  VANTAGE_THROW_UNLESS(PositiveFinite(scenario.parameters.rate),
                       "scenario rate is " << scenario.parameters.rate << " Hz");
  WorldState state;
  std::set<int> robot_ids;
  for (const RobotSpec& spec : scenario.robots) {
    VANTAGE_THROW_UNLESS(robot_ids.insert(spec.id).second,
                         "robot id " << spec.id << " is not unique");
    ValidateRobot(spec, scenario.region);
    RobotWorldState r;
    r.id = spec.id;
    r.base = {spec.start.x, spec.start.y, WrapAngle(spec.start.theta)};
    r.pan = spec.pan_start;
    r.charge = spec.charge < 0.0 ? spec.energy.capacity : spec.charge;
    state.robots.push_back(r);
  }
  std::set<int> target_ids;
  for (const TargetSpec& spec : scenario.targets) {
    VANTAGE_THROW_UNLESS(target_ids.insert(spec.id).second,
                         "target id " << spec.id << " is not unique");
    ValidateTarget(spec);
    state.targets.push_back(StartTarget(spec, scenario.parameters.seed));
  }
  return state;
}

std::pair<WorldState, GroundTruth> StepWorld(const WorldState& state, const Scenario& scenario,
                                             const std::vector<RobotCommand>& commands, double dt) {
  VANTAGE_THROW_UNLESS(std::isfinite(dt) && dt > 0.0, "step dt is " << dt << " s");
  CheckBelongs(scenario, state);
  std::map<int, const RobotCommand*> by_id;
  for (const RobotCommand& c : commands) {
    const bool known = std::any_of(scenario.robots.begin(), scenario.robots.end(),
                                   [&c](const RobotSpec& r) { return r.id == c.robot_id; });
    VANTAGE_THROW_UNLESS(known, "command for robot " << c.robot_id << ", which does not exist");
    VANTAGE_THROW_UNLESS(by_id.emplace(c.robot_id, &c).second,
                         "two commands for robot " << c.robot_id);
    CheckCommand(c);
  }
  WorldState next = state;
  next.time = state.time + dt;
  for (size_t i = 0; i < next.robots.size(); ++i) {
    RobotCommand stop;
    stop.robot_id = next.robots[i].id;
    const auto found = by_id.find(stop.robot_id);
    StepRobot(next.robots[i], scenario.robots[i], scenario.region,
              found == by_id.end() ? stop : *found->second, dt);
  }
  for (size_t i = 0; i < next.targets.size(); ++i) {
    StepTarget(next.targets[i], scenario.targets[i], scenario.region, next.time, dt);
  }
  GroundTruth truth = MakeGroundTruth(scenario, next);
  return {std::move(next), std::move(truth)};
}

GroundTruth MakeGroundTruth(const Scenario& scenario, const WorldState& state) {
  CheckBelongs(scenario, state);
  GroundTruth truth;
  truth.time = state.time;
  for (size_t i = 0; i < state.robots.size(); ++i) {
    const RobotWorldState& r = state.robots[i];
    RobotTruth t;
    t.id = r.id;
    t.base = r.base;
    t.pan = r.pan;
    t.X_WC = CameraPose(r.base, r.pan, scenario.robots[i].mount_height);
    truth.robots.push_back(t);
  }
  for (const TargetState& s : state.targets) {
    TargetTruth t;
    t.id = s.id;
    t.pose = s.X_WG;
    t.velocity = s.velocity;
    t.X_WG = TargetPose(s.X_WG);
    t.present = s.present;
    truth.targets.push_back(t);
  }
  return truth;
}

WorldState WorldAt(const Scenario& scenario, double t) {
  VANTAGE_THROW_UNLESS(std::isfinite(t) && t >= 0.0, "world time is " << t << " s");
  WorldState state = StartWorld(scenario);
  const double rate = scenario.parameters.rate;
  const long long steps = static_cast<long long>(std::floor(t * rate + 1e-9));
  for (long long k = 1; k <= steps; ++k) {
    const double dt = std::min(static_cast<double>(k) / rate, t) - state.time;
    if (dt > 0.0) state = StepWorld(state, scenario, {}, dt).first;
  }
  if (t - state.time > 1e-12) state = StepWorld(state, scenario, {}, t - state.time).first;
  return state;
}

RenderScene MakeRenderScene(const Scenario& scenario, const WorldState& state) {
  CheckBelongs(scenario, state);
  RenderScene scene;
  scene.region = scenario.region;
  scene.wall_height = scenario.wall_height;
  for (size_t i = 0; i < state.targets.size(); ++i) {
    if (!state.targets[i].present) continue;
    RenderTarget target;
    target.id = state.targets[i].id;
    target.X_WG = TargetPose(state.targets[i].X_WG);
    target.body = scenario.targets[i].body;
    scene.targets.push_back(target);
  }
  // The wall tags stand where the scenario lists them, localized robots or not; they are drawn
  // as plates with ids after the targets' so their colours differ.
  if (scenario.localization.enabled) {
    int id = 0;
    for (const RenderTarget& t : scene.targets) id = std::max(id, t.id + 1);
    for (const WallTagSpec& tag : scenario.localization.wall_tags) {
      const WallTagPlate plate = WallTagPlateOf(tag);
      RenderTarget wall;
      wall.id = id++;
      wall.X_WG = TargetPose(plate.X_WV);
      wall.body = plate.body;
      scene.targets.push_back(wall);
    }
  }
  return scene;
}

}  // namespace vantage::sim
