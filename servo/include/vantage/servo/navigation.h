#pragma once

/// @file
/// The navigation safety layer (the paper's "further work", section VI): on its way to a goal a
/// camera robot avoids the obstacles of the region, its walls and the other robots.
///
/// Two parts, both pure functions:
/// - A global path: the shortest path through a visibility graph (Lozano-Perez and Wesley, 1979)
///   whose nodes are the vertices of the obstacles and of the boundary, pushed out by the robot
///   radius plus the clearance margin. It is used only when the straight segment to the goal is
///   blocked, so a box between the robot and its goal is passed around instead of pushed against.
/// - A local safety filter in the spirit of the dynamic window approach (Fox, Burgard and Thrun,
///   "The dynamic window approach to collision avoidance", IEEE RAM 1997): the velocities
///   reachable within one step under the acceleration limit are sampled, and a velocity is
///   admissible only if the robot can move at it for one step and then brake to rest at
///   `max_acceleration` (straight ahead, turn rate 0) without its disc coming closer than its
///   radius to an obstacle or a wall, or than the sum of the radii to any position another robot
///   can reach by then under its acceleration bound (DiscObstacle::max_acceleration). Among the
///   admissible velocities the one closest to the preferred velocity wins, with a penalty inside
///   the clearance margin. When none is admissible (walkers closing in), the velocity clear of
///   the walls that comes least into contact with the other robots on their present course wins,
///   then the one that violates the walkers' reachable sets (their berths included) least.
///
/// Guarantee: if the robot is admissible at the start (its braking path from the current velocity
/// is clear, e.g. at rest with clearance), it never touches an obstacle, a wall or another robot
/// that respects its acceleration bound: every step either moves along an admissible velocity
/// or, when none is admissible, brakes along the braking path checked at the previous step, which
/// stays clear because the others' reachable sets from their new states lie inside the sets
/// predicted one step earlier. The price is a berth around moving robots that grows with the
/// speed (0.2 m at 0.6 m/s and 1 m/s^2). A robot that ignores its bound can still run into one
/// that has stopped.
///
/// Frames: everything planar in W (m, m/s, rad).

#include <vector>

#include "vantage/core/geometry.h"
#include "vantage/model/scenario.h"

namespace vantage::servo {

/// Another robot as a moving disc.
struct DiscObstacle {
  Vector2 position{0.0, 0.0};  ///< centre in W (m)
  double radius = 0.3;         ///< radius (m). > 0.
  Vector2 velocity{0.0, 0.0};  ///< current velocity in W (m/s)
  /// Bound on its acceleration (m/s^2). >= 0. Its position at time t is predicted within
  /// 0.5 a t (t + dt) of position + velocity t (its reachable set under that bound, with the
  /// simulator's step-wise velocity updates); 0 trusts the constant-velocity prediction.
  double max_acceleration = 1.0;
  /// Whether it makes way too (another robot running this layer) or keeps its course whatever
  /// the robot does (a person walking): only the latter are stepped aside from (ServoStep).
  bool gives_way = true;
};

/// Parameters of the navigation layer. Plain value; check with Validate().
struct NavigationConfig {
  /// Radius of the robot's footprint disc (m). > 0. Collisions are counted for this disc; larger
  /// is safer but the robot cannot reach goals closer than this to a wall or obstacle.
  double robot_radius = 0.3;
  /// Extra clearance (m) kept where possible: paths are planned this far outside the footprint and
  /// velocities closer than this are penalised (never forbidden). >= 0. Larger: wider berth,
  /// longer detours, narrow passages closed.
  double clearance_margin = 0.15;
  /// Weight of the margin penalty against the squared velocity error ((m/s)^2 per m^2). >= 0.
  double margin_weight = 4.0;
  /// Directions sampled on each ring of the dynamic window (holonomic), or turn rates sampled
  /// (unicycle). 4..64. More: smoother choice, more cost per step.
  int samples = 16;
  /// Distance (m) from the goal within which the goal counts as reached for planning. > 0.
  double goal_tolerance = 0.02;
};

/// @throws InputError naming the field and its value when a field is out of range.
void Validate(const NavigationConfig& config);

/// The shortest collision-free polyline from `start` to `goal` keeping `clearance` (m) from every
/// obstacle and wall (visibility graph, Dijkstra), excluding `start`, ending with `goal`. Just
/// {goal} when the straight segment is clear; empty when no path is found (the goal or the start
/// too close to an obstacle, or walled off).
std::vector<Vector2> PlanPath(const Region& region, const Vector2& start, const Vector2& goal,
                              double clearance);

/// What the safety filter chose.
struct SafeCommand {
  Vector2 velocity_W{0.0, 0.0};  ///< holonomic: base velocity in W (m/s)
  double forward_speed = 0.0;    ///< unicycle: speed along B's x (m/s)
  double turn_rate = 0.0;        ///< unicycle: heading rate (rad/s)
  bool braking = false;          ///< true when no velocity was admissible and the base brakes
  bool modified = false;         ///< true when the choice differs from the preferred velocity
  double clearance = 0.0;        ///< clearance (m) of the chosen braking path to obstacles/walls
};

/// The holonomic safety filter: the admissible velocity (within max_acceleration * dt of
/// `velocity_W` and max_speed) closest to `preferred_W` (m/s, W).
/// @throws InputError for dt <= 0 or non-finite inputs.
SafeCommand SafeHolonomic(const Region& region, const std::vector<DiscObstacle>& others,
                          const NavigationConfig& config, const RobotSpec& spec,
                          const Vector2& position, const Vector2& velocity_W,
                          const Vector2& preferred_W, double dt);

/// The unicycle safety filter: the admissible (forward speed, turn rate) (forward speed within
/// max_acceleration * dt of `forward_speed`; turn rate within max_turn_rate) closest to the
/// preferred pair. `pose` is X_WB (m, rad).
/// @throws InputError for dt <= 0 or non-finite inputs.
SafeCommand SafeUnicycle(const Region& region, const std::vector<DiscObstacle>& others,
                         const NavigationConfig& config, const RobotSpec& spec, const Pose2& pose,
                         double forward_speed, double preferred_speed, double preferred_turn_rate,
                         double dt);

}  // namespace vantage::servo
