#pragma once

/// @file
/// The simulated world of a scenario: targets moving along their trajectory models and camera
/// robots following commands within their limits, stepped at a fixed rate. Pure functions over a
/// plain, copyable state: the same state, scenario, commands and dt always give the same next
/// state (the random trajectories keep their generator state in the state).
///
/// Frames (docs/notation.md): W world (z up), B robot base on the floor, P pan head, C camera
/// optical, G target on the floor (x along its facing direction phi). Planar poses are in W.

#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "vantage/core/geometry.h"
#include "vantage/model/scenario.h"
#include "vantage/sim/render_scene.h"

namespace vantage::sim {

/// The state of one target. Plain value.
struct TargetState {
  int id = 0;  ///< TargetSpec::id
  /// Planar pose in W: position (m) and facing phi (rad). The target faces its direction of
  /// travel, or TrajectorySpec::facing when set; a stopped target keeps its last facing.
  Pose2 X_WG;
  Vector2 velocity{0.0, 0.0};  ///< velocity in W over the last step (m/s); zero when stopped
  /// kWaypoints: the leg being walked, from 0 (start to waypoints[0]); waypoints.size() once the
  /// target has stopped at the last point. Unused otherwise.
  int leg = 0;
  double heading = 0.0;         ///< kRandom: direction of travel in W (rad). Unused otherwise.
  std::uint64_t rng_state = 0;  ///< kRandom: generator state (splitmix64). Unused otherwise.
  /// In the region: from TrajectorySpec::enter_time until it leaves the boundary. An absent
  /// target stands still where it entered or left and is not drawn.
  bool present = true;
  bool left = false;  ///< it has left the region (through an entrance) and does not come back
};

/// The state of one camera robot in the world (not the scheduler's vantage::RobotState, see
/// SchedulerRobots). Plain value.
struct RobotWorldState {
  int id = 0;  ///< RobotSpec::id
  /// X_WB: base pose on the floor in W: position (m) and heading of B's x axis (rad). A
  /// holonomic base keeps its heading; a unicycle turns it.
  Pose2 base;
  double pan = 0.0;  ///< pan angle of P about B's z, relative to the base (rad), in the limits
  Vector2 velocity_W{0.0, 0.0};  ///< base velocity in W over the last step (m/s)
  /// Unicycle: signed speed along B's x over the last step (m/s), the state its acceleration
  /// limit acts on. Holonomic: 0 (velocity_W is that state).
  double forward_speed = 0.0;
  double turn_rate = 0.0;  ///< base heading rate over the last step (rad/s); 0 when holonomic
  double pan_rate = 0.0;   ///< pan rate over the last step (rad/s)
  /// Energy left (J), >= 0. Starts at RobotSpec::charge (capacity when negative); the step that
  /// empties it draws only what is left. At 0 the robot is dead: it does not move or pan, its
  /// camera is off and it draws nothing.
  double charge = 0.0;
  double distance = 0.0;    ///< distance the base has moved since the start (m)
  double pan_travel = 0.0;  ///< total angle the pan head has turned since the start (rad)
  double energy = 0.0;      ///< energy drawn since the start (J): the sum of EnergyDrawn per step
  bool camera_on = false;   ///< whether the camera was on over the last step
};

/// The whole world between steps. Plain value. robots and targets are in the scenario's order.
struct WorldState {
  double time = 0.0;                    ///< simulated time (s) since the start
  std::vector<RobotWorldState> robots;  ///< one per Scenario::robots, same order
  std::vector<TargetState> targets;     ///< one per Scenario::targets, same order
};

/// What one robot is told to do over a step. Commands beyond the robot's limits are clipped to
/// them (they are requests, not errors); non-finite values are errors.
struct RobotCommand {
  int robot_id = 0;              ///< RobotSpec::id of the robot commanded
  Vector2 velocity_W{0.0, 0.0};  ///< holonomic: desired base velocity in W (m/s)
  double forward_speed = 0.0;    ///< unicycle: desired signed speed along B's x (m/s)
  double turn_rate = 0.0;        ///< unicycle: desired heading rate (rad/s, counter-clockwise)
  double pan_rate = 0.0;         ///< desired pan rate (rad/s, counter-clockwise about z)
  bool camera_on = false;        ///< whether the camera observes (and draws camera_power)
};

/// The true pose of one robot and its camera.
struct RobotTruth {
  int id = 0;        ///< RobotSpec::id
  Pose2 base;        ///< X_WB: base pose on the floor in W (m, rad)
  double pan = 0.0;  ///< pan angle relative to the base (rad)
  /// X_WC: camera optical frame in W (m), CameraPose(base, pan, mount_height).
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
};

/// The true pose of one target.
struct TargetTruth {
  int id = 0;                  ///< TargetSpec::id
  Pose2 pose;                  ///< planar X_WG: position (m) and facing phi (rad) in W
  Vector2 velocity{0.0, 0.0};  ///< velocity in W (m/s)
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  ///< TargetPose(pose) (m)
  bool present = true;  ///< in the region now (TargetState::present)
};

/// Ground truth at one instant.
struct GroundTruth {
  double time = 0.0;                 ///< s
  std::vector<RobotTruth> robots;    ///< scenario order
  std::vector<TargetTruth> targets;  ///< scenario order
};

/// The world at t = 0: every target at its start, facing along its initial direction of travel
/// (or its fixed facing; a target that does not move faces +x), every robot at rest at its start
/// pose with its pan at pan_start and its initial charge.
/// @throws InputError naming the robot or target when the scenario is not one a world can run
/// (duplicate ids, limits <= 0, pan limits inverted, a start not free, a waypoint trajectory
/// without points or with the wrong number of speeds, rate <= 0, ...).
WorldState StartWorld(const Scenario& scenario);

/// Advances the world by `dt` seconds and returns the new state and its ground truth (at the
/// new time). Robots without a command are commanded to stop (zero velocities, camera off).
///
/// Robots: a holonomic base changes its velocity toward the command by at most
/// max_acceleration * dt and moves at most max_speed; a unicycle does so for its forward speed,
/// turns at most max_turn_rate and moves along the exact arc. The pan turns at most
/// pan_max_rate and stops at its limits. A base whose motion would enter an obstacle (or touch
/// one), leave the region or cross a wall stops where it would first do so, with zero velocity.
/// Energy: EnergyDrawn(distance moved, pan turned, dt, camera_on) per step; base turning is free.
///
/// Targets: absent before their enter_time, then moving from their start with the time since
/// entering, until they leave the boundary (absent from then on). Constant velocity at
/// start + velocity * t exactly (t the time since entering, whatever the obstacles); waypoints
/// along straight legs at their speeds, carrying the time left at a waypoint into the next leg, and
/// stopping at the last; random at constant speed with its heading a random walk (heading +=
/// manoeuvre_index * sqrt(dt) * N(0, 1) per step), turning back (heading + pi, staying put that
/// step) where the step would enter an obstacle or leave the region. Random targets therefore
/// depend on dt; step them at the scenario's rate.
///
/// @throws InputError when dt is not finite or <= 0, the state does not belong to the scenario
/// (sizes or ids differ), a command names an unknown robot or a robot twice, or a command is not
/// finite.
std::pair<WorldState, GroundTruth> StepWorld(const WorldState& state, const Scenario& scenario,
                                             const std::vector<RobotCommand>& commands, double dt);

/// The ground truth of a state (what StepWorld returns with it).
/// @throws InputError when the state does not belong to the scenario.
GroundTruth MakeGroundTruth(const Scenario& scenario, const WorldState& state);

/// The world at time `t` (s) with no robot commands: robots stay at their start (drawing idle
/// power), targets are stepped from 0 at the scenario's rate (steps end at k / rate; a last,
/// shorter step reaches t).
/// @throws InputError when t is not finite or < 0, or as StartWorld.
WorldState WorldAt(const Scenario& scenario, double t);

/// What the renderer draws: the region with its walls (Scenario::wall_height), and every present
/// target with its body and tags at its pose.
RenderScene MakeRenderScene(const Scenario& scenario, const WorldState& state);

}  // namespace vantage::sim
