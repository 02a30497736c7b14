#pragma once

/// @file
/// A scenario as a plain value: the region S with its obstacles, the targets with their bodies,
/// tags and trajectories, the camera robots, the camera intrinsics and the operation parameters
/// of the paper. Its file format lives in the io module (vantage/io/scenario_io.h,
/// docs/scenario.md), which validates every field with its file, line and key.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/camera.h"
#include "vantage/core/geometry.h"
#include "vantage/model/energy.h"
#include "vantage/model/localization.h"
#include "vantage/placement/evaluation.h"

namespace vantage {

/// The operation parameters of the paper (section IV.B) and of the simulation.
struct ScenarioParameters {
  EvaluationParams evaluation;  ///< d_opt, sigma, view_angle (the fov comes from the camera)
  double threshold = 0.5;       ///< evaluation below which more cameras are scheduled, in [0, 1]
  double period = 1.0;          ///< scheduling period dT (s). > 0.
  double rate = 30.0;           ///< simulation steps per second (Hz). > 0.
  double duration = 20.0;       ///< simulated time (s). > 0.
  std::uint32_t seed = 1;       ///< seeds every random process of a run
};

/// A face of a target body, named in the target frame G (x along the facing direction phi,
/// y to its left, z up).
enum class Face { kFront, kBack, kLeft, kRight };

/// An AprilTag on a target body.
struct TagSpec {
  int id = 0;                  ///< tag id within the family
  Face face = Face::kFront;    ///< which face it is on; centred horizontally on that face
  double size = 0.2;           ///< width across the black border (m), libapriltag's "tagsize"
  double center_height = 1.2;  ///< height of the tag centre above the floor (m)
};

/// The shape of a target body.
enum class BodyShape { kBox, kCylinder };

/// A target's body and its tags. A box spans [-length/2, length/2] x [-width/2, width/2] x
/// [0, height] in G; a cylinder has radius width/2 (length unused) and its tags stand tangent to
/// it at the face's direction.
struct TargetBody {
  BodyShape shape = BodyShape::kBox;  ///< box or cylinder
  double length = 0.3;                ///< extent along G's x (m). > 0.
  double width = 0.5;                 ///< extent along G's y (m), the diameter of a cylinder. > 0.
  double height = 1.7;                ///< extent along G's z (m). > 0.
  std::string family = "tag36h11";    ///< libapriltag family name of every tag on the body
  std::vector<TagSpec> tags;          ///< at least a front tag
};

/// How a target moves.
enum class TrajectoryKind {
  kConstantVelocity,  ///< start + velocity * t
  kWaypoints,         ///< straight legs through waypoints at per-leg speeds, then stop
  kRandom,            ///< constant speed, heading a random walk (manoeuvring index), seeded
};

/// A target's trajectory. Plain value; the fields used depend on `kind`.
struct TrajectorySpec {
  TrajectoryKind kind = TrajectoryKind::kConstantVelocity;  ///< the model
  Vector2 start{0.0, 0.0};                                  ///< position at t = 0 (m)
  Vector2 velocity{0.0, 0.0};                               ///< kConstantVelocity: velocity (m/s)
  std::vector<Vector2> waypoints;                           ///< kWaypoints: points after start (m)
  std::vector<double> speeds;    ///< kWaypoints: one speed per leg (m/s), or one for all
  double speed = 0.0;            ///< kRandom: speed (m/s)
  double heading = 0.0;          ///< kRandom: initial heading (rad)
  double manoeuvre_index = 0.0;  ///< kRandom: heading noise (rad/s^0.5). >= 0.
  /// The facing direction phi: when absent the target faces its direction of travel (and keeps
  /// its last one when it stops); when given it faces this fixed angle (rad).
  std::optional<double> facing;
  /// When the target enters (s, >= 0): it is absent before, appears at `start` then and its
  /// motion starts then. Typically `start` lies on an entrance.
  double enter_time = 0.0;
};

/// A target of a scenario. It is present in the region from TrajectorySpec::enter_time until it
/// leaves the boundary (through an entrance: a constant-velocity path or the last waypoint leg
/// may end outside); absent targets are not drawn, seen, scheduled or counted.
struct TargetSpec {
  int id = 0;                 ///< unique target id
  TargetBody body;            ///< shape and tags
  TrajectorySpec trajectory;  ///< motion
};

/// How a robot base moves.
enum class Kinematics { kHolonomic, kUnicycle };

/// A camera robot of a scenario.
struct RobotSpec {
  int id = 0;                                      ///< unique robot id
  Pose2 start;                                     ///< base pose at t = 0 in W (m, rad)
  Kinematics kinematics = Kinematics::kHolonomic;  ///< the paper assumes holonomic
  double max_speed = 0.6;                          ///< base speed limit (m/s). > 0.
  double max_acceleration = 1.0;                   ///< base acceleration limit (m/s^2). > 0.
  double max_turn_rate = 2.0;                      ///< unicycle heading rate limit (rad/s). > 0.
  double pan_start = 0.0;     ///< pan angle at t = 0, relative to the base (rad)
  double pan_min = -M_PI;     ///< pan lower limit (rad)
  double pan_max = M_PI;      ///< pan upper limit (rad), > pan_min
  double pan_max_rate = 2.0;  ///< pan rate limit (rad/s). > 0.
  double mount_height = 0.5;  ///< camera optical centre above the floor (m). > 0.
  EnergyModel energy;         ///< battery model
  double charge = -1.0;       ///< initial charge (J); negative means full
};

/// Image degradations applied to rendered images (all off by default).
struct Degradations {
  double noise_sigma = 0.0;       ///< Gaussian noise standard deviation (grey levels, 0-255)
  double defocus_sigma_px = 0.0;  ///< Gaussian defocus blur standard deviation (px)
  double exposure_time = 0.0;     ///< exposure (s) for motion blur; 0 disables it
  double gain = 1.0;              ///< exposure/gain multiplier on intensities. > 0.
};

/// A beacon at a fixed, surveyed place: the robots range to it (localization).
struct BeaconSpec {
  std::string name;        ///< for messages and outputs
  Vector2 p_WU{0.0, 0.0};  ///< where it stands, in W (m); inside the region, clear of obstacles
};

/// An AprilTag fixed at a surveyed place, on a wall or a post: a robot whose camera sees it
/// measures its own pose from it (a visual beacon). Frame V: the plate the tag is on, in a
/// target's convention (x out of its face, toward a viewer, z up, origin on the floor).
struct WallTagSpec {
  std::string name;                 ///< for messages and outputs
  std::string family = "tag36h11";  ///< libapriltag family
  int id = 0;                       ///< tag id in the family; not a target's tag of the same family
  double size = 0.2;  ///< width across the black border (m). > 0. Larger is seen from farther.
  /// Where the tag's centre stands, projected on the floor, in W (m): inside the region, clear of
  /// obstacles (the plate is drawn in front of this point, 2 cm thick).
  Vector2 p_W{0.0, 0.0};
  double facing = 0.0;         ///< direction of the tag's outward normal in W (rad)
  double center_height = 1.2;  ///< height of the tag's centre above the floor (m). > 0.
};

/// How the robots localize themselves, as the paper's Millibots do (Appendix A): dead reckoning
/// from odometry, and every `period` a fix, eq. (6)'s most likely position given the
/// dead-reckoned one and the averaged ranges to the beacons in earshot, computed by the team
/// leader. Absent from a scenario (`enabled` false), every robot knows its pose exactly, the
/// paper's own assumption in its experiments.
struct LocalizationSpec {
  bool enabled = false;  ///< the scenario has a `localization` section
  /// Time between fixes (s): the leader's ping schedule (PingScheduleDuration) must fit in it.
  /// Shorter: less drift between fixes, more of the period spent pinging. > 0.
  double period = 1.0;
  OdometryNoise odometry;           ///< the robots' odometry
  RangingConfig ranging;            ///< the ultrasonic ranging
  std::vector<BeaconSpec> beacons;  ///< fixed beacons
  /// Ids of robots that also serve as beacons (the paper's robots do): the others range to
  /// them and take them to be where their own estimate puts them.
  std::vector<int> beacon_robots;
  /// Where a robot's heading comes from. false: odometry and the pan encoder alone, as the
  /// paper has it (its fixes correct the position only), so the heading drifts without bound.
  /// true: also the track between consecutive fixes (localization/heading.h), which bounds the
  /// drift on robots that drive, at the risk of a bad fix turning the heading (gated).
  bool heading_from_track = true;
  /// Tags at surveyed places that the robots' cameras recognise (visual beacons): a sighting is
  /// a measurement of the robot's whole pose (x, y, heading), fused into its belief at most
  /// once per `period` per robot. Only images show them, so not with the oracle.
  std::vector<WallTagSpec> wall_tags;
};

/// A parsed, validated scenario. Plain value.
struct Scenario {
  std::string source;        ///< file path (or name) it was read from
  Region region;             ///< boundary and obstacles, validated
  double wall_height = 2.5;  ///< height of the boundary walls (m), for rendering
  /// Entrances and exits: segments on the boundary where targets may enter or leave (m).
  std::vector<std::pair<Vector2, Vector2>> entrances;
  std::optional<CameraIntrinsics> camera;  ///< the cameras' intrinsics, when given
  /// Lens distortion of camera.calibration (OpenCV order k1 k2 p1 p2 [k3 ...]); empty for a
  /// pinhole camera. The renderer draws the pinhole image; the vision module undistorts.
  std::vector<double> camera_distortion;
  double frame_rate = 30.0;  ///< camera frames per second (Hz). > 0.
  /// Frames per second (Hz) of a released robot's camera, which keeps watching so targets that
  /// enter are found; 0 turns released cameras off. >= 0, <= frame_rate. Lower saves energy and
  /// processing, finds entering targets later.
  double released_frame_rate = 5.0;
  ScenarioParameters parameters;    ///< defaults where the file is silent
  Degradations degradations;        ///< image degradations
  std::vector<TargetSpec> targets;  ///< the targets
  std::vector<RobotSpec> robots;    ///< the camera robots
  LocalizationSpec localization;    ///< how robots know their poses (exactly, when disabled)
};

/// Checks a scenario built in code as the file reader checks a file (vantage/io/scenario_io.h,
/// which adds the file's lines): the region; the camera and its frame rates; the parameters
/// (d_opt, sigma > 0, threshold in [0, 1], period, rate, duration > 0); the degradations; unique
/// target and robot ids and tag ids per family; bodies, tags and limits > 0; pan limits holding
/// the start; batteries; every start inside the region and clear of obstacles.
/// @throws InputError listing every problem, one per line, as "<key path>: <problem>" (e.g.
/// "robots[1].max_speed: is -1 m/s, expected > 0"), after a first line naming the source.
void ValidateScenario(const Scenario& scenario);

/// The model of the scenario's cameras: its `camera` intrinsics, no distortion.
/// @throws InputError naming the scenario's source when it has no `camera` section.
CameraModel CameraModelFromScenario(const Scenario& scenario);

}  // namespace vantage
