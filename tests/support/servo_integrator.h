#pragma once

// The servo tests' stand-in for the simulator: one step of a robot under a ServoCommand with the
// simulator's semantics (sim/world.cc: speed, acceleration and turn-rate limits, exact unicycle
// arcs, pan limits), without obstacles, so collisions stay visible to the tests. Shared by
// servo_test and navigation_test, which must not link vantage::sim.

#include <algorithm>
#include <cmath>

#include "vantage/core/geometry.h"
#include "vantage/model/scenario.h"
#include "vantage/servo/servo.h"

namespace vantage::servo_test {

/// The robot as the simulator would hold it.
struct Robot {
  Pose2 base;                    ///< X_WB (m, rad)
  double pan = 0.0;              ///< rad
  Vector2 velocity_W{0.0, 0.0};  ///< m/s
  double forward_speed = 0.0;    ///< unicycle: m/s along B's x
};

/// Advances `r` by `dt` (s) under `c` within `spec`'s limits.
inline void Integrate(Robot& r, const RobotSpec& spec, const servo::ServoCommand& c, double dt) {
  const double max_dv = spec.max_acceleration * dt;
  if (spec.kinematics == Kinematics::kHolonomic) {
    Vector2 desired = c.velocity_W;
    if (desired.norm() > spec.max_speed) desired *= spec.max_speed / desired.norm();
    Vector2 dv = desired - r.velocity_W;
    if (dv.norm() > max_dv) dv *= max_dv / dv.norm();
    r.velocity_W += dv;
    r.base.x += r.velocity_W.x() * dt;
    r.base.y += r.velocity_W.y() * dt;
  } else {
    const double desired = std::clamp(c.forward_speed, -spec.max_speed, spec.max_speed);
    const double v = r.forward_speed + std::clamp(desired - r.forward_speed, -max_dv, max_dv);
    const double w = std::clamp(c.turn_rate, -spec.max_turn_rate, spec.max_turn_rate);
    const double turn = w * dt;
    if (std::abs(turn) < 1e-9) {
      r.base.x += v * dt * std::cos(r.base.theta);
      r.base.y += v * dt * std::sin(r.base.theta);
    } else {
      const double radius = v / w;
      r.base.x += radius * (std::sin(r.base.theta + turn) - std::sin(r.base.theta));
      r.base.y -= radius * (std::cos(r.base.theta + turn) - std::cos(r.base.theta));
    }
    r.base.theta = WrapAngle(r.base.theta + turn);
    r.forward_speed = v;
    r.velocity_W = v * UnitVector(r.base.theta);
  }
  const double rate = std::clamp(c.pan_rate, -spec.pan_max_rate, spec.pan_max_rate);
  r.pan = std::clamp(r.pan + rate * dt, spec.pan_min, spec.pan_max);
}

}  // namespace vantage::servo_test
