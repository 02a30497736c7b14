#pragma once

/// @file
/// The servo controllers of one camera robot: a pure step function from what the robot
/// knows now (odometry, the scheduler's goal, the target estimates, the visual measurement) to
/// the command for the next step and the state to carry over.
///
/// - Pan (image-based visual servoing, Chaumette and Hutchinson, "Visual servo control, Part I:
///   basic approaches", IEEE RAM 2006): ViSP's `vpServo` in the eye-in-hand form
///   `EYEINHAND_L_cVe_eJe` regulates the horizontal normalized image coordinate x of the observed
///   target centre (`vpFeaturePoint`, x only) to 0. The pan joint turns the camera about W's z,
///   which is -y of the optical frame C, so its Jacobian is the twist (0, 0, 0, 0, -1, 0) and
///   dx/dt = (1 + x^2) pan_rate: the error decays as exp(-lambda t). Feed-forward removes the
///   image motion the base's own translation and turn and the target's estimated velocity cause
///   (L_x times the relative twist, as in Part II of the tutorial, "advanced approaches", IEEE RAM
///   2007, section on target motion), so a moving target is tracked with little lag. The gain is
///   a `vpAdaptiveGain` (high near zero error, lower far from it).
/// - Base (position-based visual servoing, same tutorial Part I section V): while the target is
///   seen and its pose X_CG is measured, `vpServo` regulates s = (c*t_c, theta u of c*R_c)
///   (`vpFeatureTranslation::cdMc`, `vpFeatureThetaU::cdRc`) to 0, with the desired camera pose
///   C* the goal pose; the planar part of the camera velocity it returns drives the base. Without
///   a measurement, a world-frame proportional controller drives the camera to the goal. Both add
///   the goal's own velocity (the goal moves with the target it was set for) as feed-forward, cap
///   the approach speed by sqrt(2 a d) so the base can stop at the goal, and go through the
///   navigation layer (navigation.h): a visibility-graph path when the straight way is blocked,
///   a right-hand sidestep near another robot that is in the way (so two robots wanting each
///   other's place pass instead of stopping face to face), a step aside from a disc that does not
///   give way (a target) whose line passes closer than contact plus the clearance margin within
///   4 s, clearing it a second before the closest approach and never pulled back into its way by
///   the goal, then the safety filter. A released robot goes through the same
///   layer with its waiting place as the goal.
/// - Unicycle base: the desired planar velocity is projected on the heading (forward speed,
///   reversing when that is shorter) while the heading turns toward it; the pan feed-forward
///   cancels the base's turn, since camera rotation = base turn + pan (ViSP's vpPioneerPan models
///   the same (v, w, pan rate) robot; its Jacobian is not used because its geometry constants, pan
///   axis 0.103 m ahead of the wheel axle and camera 0.065 m off the pan axis, are fixed).
/// - Lost target (track mode without a measurement): first the pan turns toward the target's
///   predicted bearing (from the group estimate in the input, otherwise the last seen bearing
///   extrapolated at its last rate, else the current view) for `search_predict_time`; then it
///   sweeps back and forth around that bearing at `search_sweep_rate`, the sweep widening by
///   `search_width_step` at every reversal until it spans the pan limits. The base keeps driving to
///   its goal.
/// - Released: the base brakes to rest at max_acceleration; the camera stays on at
///   `released_frame_rate` (0 turns it off) and the pan sweeps slowly over its limits so targets
///   entering the region are found. Idle: brake, hold the pan, camera off.
///
/// Frames (docs/notation.md): W world (z up), B base, C camera optical (x right, y down,
/// z forward), G target. The camera is on the pan axis above the base origin (frames.h).

#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "vantage/core/geometry.h"
#include "vantage/model/scenario.h"
#include "vantage/servo/navigation.h"

namespace vantage::servo {

/// Parameters of the controllers. Plain value; check with Validate(). Gains are in 1/s; the
/// closed loops are stable for gain * dt < 1 (a 30 Hz step allows up to 30 /s).
struct ServoConfig {
  /// Pan IBVS gain at zero image error (1/s). > 0. Higher: faster centring, more sensitive to
  /// image noise and measurement delay.
  double pan_gain_at_zero = 4.0;
  /// Pan IBVS gain for large image errors (1/s). > 0, <= pan_gain_at_zero. Lower keeps the pan
  /// rate moderate after a target is found far off centre.
  double pan_gain_at_infinity = 2.0;
  /// Slope of the adaptive pan gain at zero error (1/s per unit of x). >= 0; vpAdaptiveGain's
  /// lambda(x) = (l0 - linf) exp(-slope x / (l0 - linf)) + linf. Ignored when both gains are equal.
  double pan_gain_slope = 20.0;
  /// Whether the pan adds the feed-forward of the base's motion and the target's velocity.
  /// Without it a target crossing at angular rate w lags by about w / gain (rad).
  bool pan_feedforward = true;
  /// Depth (m) of the target centre assumed when neither the measurement nor the estimates give
  /// one; it only scales the translational feed-forward. > 0.
  double default_depth = 2.0;
  /// Smallest |task Jacobian| of the pan task (1/rad) below which the pan holds instead of
  /// inverting it (a singular configuration). > 0. With the pan alone it is 1 + x^2 >= 1.
  double singular_threshold = 1e-3;

  /// Base PBVS / position gain at zero error (1/s). > 0. Higher: faster approach, more overshoot
  /// when the acceleration limit binds.
  double base_gain_at_zero = 1.5;
  /// Base gain far from the goal (1/s). > 0, <= base_gain_at_zero. The speed limit binds there
  /// anyway.
  double base_gain_at_infinity = 0.8;
  /// Slope of the adaptive base gain at zero error (1/s per m). >= 0.
  double base_gain_slope = 2.0;
  /// Fraction of max_acceleration used to plan the approach speed sqrt(2 f a d). (0, 1]. Lower
  /// brakes earlier and overshoots less.
  double braking_fraction = 0.7;
  /// Distance to the goal (m) within which the base only follows the goal's motion. > 0. Avoids a
  /// unicycle chasing tiny errors by turning on the spot.
  double goal_tolerance = 0.02;
  /// Unicycle heading gain (1/s): turn rate = gain * heading error. > 0.
  double heading_gain = 3.0;
  /// Unicycle: allow driving backwards when the goal is behind.
  bool allow_reverse = true;
  /// Keep the goal fixed relative to the first target of the goal's group (moving and turning
  /// with its estimate) between scheduler updates; false keeps it fixed in W.
  bool goal_follows_target = true;

  /// Lost target: time (s) the pan points at the predicted bearing before sweeping. >= 0.
  double search_predict_time = 1.0;
  /// Lost target: gain (1/s) of the pan toward the predicted bearing. > 0.
  double search_point_gain = 4.0;
  /// Lost target: sweep rate (rad/s), at most pan_max_rate. > 0. Faster finds sooner but blurs
  /// images and may sweep past a target between frames.
  double search_sweep_rate = 1.0;
  /// Lost target: half-width (rad) of the first sweep around the predicted bearing. > 0.
  double search_half_width = 0.6;
  /// Lost target: widening of the sweep (rad) at every reversal. >= 0.
  double search_width_step = 0.6;

  /// Released: camera frame rate (Hz) while released; 0 turns the camera off. >= 0. Lower saves
  /// energy and processing; targets entering the region are found later.
  double released_frame_rate = 5.0;
  /// Camera frame rate (Hz) while tracking (what the app should render). > 0.
  double tracking_frame_rate = 30.0;
  /// Released: pan sweep rate (rad/s); 0 holds the pan. >= 0.
  double released_sweep_rate = 0.3;

  NavigationConfig navigation;  ///< obstacle, wall and robot avoidance
};

/// @throws InputError naming the field and its value when a field is out of range.
void Validate(const ServoConfig& config);

/// What the robot is asked to do.
enum class ServoMode {
  kTrack,  ///< go to the goal and watch the goal's targets
  /// wait (at ServoInput::standby when given, else where it is); camera on at the released frame
  /// rate, pan sweeping; steps aside from targets coming at it
  kReleased,
  kIdle,  ///< stop; pan held; camera off
};

/// A target of the group a robot watches, as estimated (the scheduler's TargetEstimate).
struct GoalTarget {
  int id = 0;                  ///< target id
  Pose2 X_WG;                  ///< planar pose in W: position (m), facing phi (rad)
  Vector2 velocity{0.0, 0.0};  ///< estimated velocity in W (m/s)
};

/// The scheduler's goal for the robot.
struct ServoGoal {
  /// Where the camera should be (x, y in W, m) and its view direction there (theta, rad).
  Pose2 camera_goal;
  /// The group to watch; the first is the reference the goal follows. May be empty (then the goal
  /// is fixed in W and lost-target search relies on the last seen bearing).
  std::vector<GoalTarget> targets;
  /// The point to keep centred in the image, in W (m). Usually the group's centroid.
  Vector2 aim_W{0.0, 0.0};
  /// Height of the aim point above the floor (m), for its depth from the estimates.
  double aim_height = 1.2;
  /// The goal is a meeting point fixed in W (where the group will be when the robot gets
  /// there): it is not carried along with the reference target.
  bool meet = false;
};

/// What vision measured in the latest image.
struct VisualMeasurement {
  int target_id = 0;  ///< which target of the group was seen
  /// The target centre (tag or bundle centre) in normalized image coordinates:
  /// x = (u - cx) / fx, y = (v - cy) / fy (dimensionless).
  Vector2 center{0.0, 0.0};
  /// Depth Z of the centre along C's z (m); <= 0 when unknown (then taken from X_CG or the
  /// estimates).
  double depth = 0.0;
  /// X_CG: the target's pose in the camera frame (m), when vision estimated it. Drives the PBVS.
  std::optional<Eigen::Isometry3d> X_CG;
};

/// The robot's state from odometry and everything the step needs.
struct ServoInput {
  ServoMode mode = ServoMode::kTrack;            ///< what to do
  Pose2 base;                                    ///< X_WB: base pose in W (m, rad)
  double pan = 0.0;                              ///< pan angle relative to the base (rad)
  Vector2 velocity_W{0.0, 0.0};                  ///< holonomic: base velocity in W (m/s)
  double forward_speed = 0.0;                    ///< unicycle: speed along B's x (m/s)
  ServoGoal goal;                                ///< used in kTrack
  std::optional<VisualMeasurement> measurement;  ///< the latest detection, if any
  /// the other robots and the estimated targets, as moving discs
  std::vector<DiscObstacle> others;
  /// kReleased: where to wait (m, in W), e.g. where targets are likely to come; none: stop.
  std::optional<Vector2> standby;
};

/// What the robot is commanded to do over the next step (converted by the app to the
/// simulator's RobotCommand: velocity_W for holonomic, forward_speed and turn_rate for unicycle).
/// Within the RobotSpec's limits: speed, acceleration from the current velocity, turn rate, pan
/// rate, and a pan rate that keeps the pan within its limits over dt.
struct ServoCommand {
  Vector2 velocity_W{0.0, 0.0};  ///< holonomic: base velocity in W (m/s); unicycle: its result
  double forward_speed = 0.0;    ///< unicycle: speed along B's x (m/s)
  double turn_rate = 0.0;        ///< unicycle: heading rate (rad/s); 0 when holonomic
  double pan_rate = 0.0;         ///< pan rate (rad/s, counter-clockwise about z)
  bool camera_on = false;        ///< whether the camera should capture
  double frame_rate = 0.0;       ///< capture rate (Hz) when camera_on; 0 otherwise
};

/// Where the pan's target search stands.
enum class SearchPhase {
  kTracking,   ///< the target is seen (or there is nothing to search for)
  kPredicted,  ///< lost: pointing at the predicted bearing
  kSweep,      ///< lost: sweeping around it
};

/// What persists between steps. Plain value; the default is the state at start.
struct ControllerState {
  SearchPhase phase = SearchPhase::kTracking;  ///< search phase
  double lost_time = 0.0;                      ///< time since the last measurement (s)
  bool has_bearing = false;                    ///< whether a bearing was ever seen
  double last_bearing_W = 0.0;     ///< bearing of the target centre in W when last seen (rad)
  double last_bearing_rate = 0.0;  ///< its rate when last seen (rad/s)
  double sweep_direction = 1.0;    ///< +1 counter-clockwise, -1 clockwise
  double sweep_half_width = 0.0;   ///< current sweep half-width (rad)
  /// Bearing in W (rad) the sweep is centred on, latched when the sweep starts (followed live
  /// while the goal carries target estimates).
  double sweep_center_W = 0.0;
  double released_direction = 1.0;  ///< released sweep direction (+1 or -1)
  bool has_goal = false;            ///< whether a goal was latched
  Pose2 latched_goal_W;             ///< the scheduler goal last latched (m, rad)
  int reference_id = 0;             ///< id of the target the goal follows
  /// The goal in the reference target's planar frame at latching (m, rad): the camera position
  /// in G and the view direction relative to phi.
  Pose2 goal_in_reference;
  ServoCommand previous;  ///< the last command
};

/// Diagnostics of one step.
struct ServoDiagnostics {
  double image_error = 0.0;      ///< x of the measured centre (normalized), 0 without one
  double pan_gain = 0.0;         ///< adaptive pan gain used (1/s), 0 without a measurement
  double base_gain = 0.0;        ///< adaptive base gain used (1/s)
  bool pbvs = false;             ///< true when the base followed the PBVS (target pose measured)
  bool singular = false;         ///< true when the pan task was singular and the pan held
  bool pan_at_limit = false;     ///< true when a pan limit clipped the pan rate
  Pose2 goal_W;                  ///< the camera goal now (moved with its target) (m, rad)
  double goal_distance = 0.0;    ///< distance from the camera to the goal (m)
  bool detour = false;           ///< true when the straight way was blocked and a path was followed
  Vector2 waypoint{0.0, 0.0};    ///< the point driven to (the goal or the path's next vertex) (m)
  bool safety_modified = false;  ///< true when the safety layer changed the base command
  bool braking = false;          ///< true when no velocity was admissible and the base braked
  double clearance = 0.0;        ///< clearance of the chosen braking path (m)
};

/// The result of one step.
struct ServoOutput {
  ControllerState next;          ///< the state for the next step
  ServoCommand command;          ///< the command over the next dt
  ServoDiagnostics diagnostics;  ///< what happened
};

/// One control step of `dt` seconds for the robot `spec` in `region`.
/// @throws InputError for an invalid config (Validate), dt not finite or <= 0, a non-finite
/// input, a measurement with a non-finite centre, or a depth/pose behind the camera.
ServoOutput ServoStep(const ServoConfig& config, const RobotSpec& spec, const Region& region,
                      const ControllerState& state, const ServoInput& input, double dt);

}  // namespace vantage::servo
