#pragma once

/// @file
/// The stages of one loop step (vantage/loop/loop.h), each a function of typed inputs to a typed
/// output, so each can be tested and replaced alone. `Step` calls them in this order.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "vantage/localization/landmark.h"
#include "vantage/loop/loop.h"

namespace vantage::loop {

/// The index in scenario order of the robot with id `id`.
/// @throws InputError when the scenario has no such robot.
size_t RobotIndex(const LoopSetup& setup, int id);

// ---- localize (the robots' own poses) ---------------------------------------------------------

/// Whether the robots estimate their poses: the scenario has a localization section and the
/// run is not LoopConfig::perfect_localization. When not, every function below is the
/// identity (the truth is what the robots believe).
bool Localizing(const LoopSetup& setup);

/// The robots' beliefs at the start: dead reckoning from their surveyed start poses, each seeded
/// from the scenario's seed and its index. Empty when not Localizing.
std::vector<sim::DeadReckoning> StartBeliefs(const LoopSetup& setup, const sim::WorldState& world);

/// `state` as the robots see it: each robot's base at its believed pose (pan, velocities and
/// charge as they are: the encoders and the battery gauge are exact). The decide and act stages
/// run on it.
LoopState AsBelieved(const LoopSetup& setup, const LoopState& state);

/// Each robot's camera pose X_WC as perception believes it (m): CameraPose of its believed base
/// with its true pan, or the truth's.
std::vector<Eigen::Isometry3d> BelievedCameras(const LoopSetup& setup, const LoopState& state,
                                               const sim::GroundTruth& truth);

/// Puts each robot's proximity detections (sensed relative to the robot) where the robot
/// believes they are: X_WB_believed X_WB_true^-1 p_W.
void ToBelievedFrame(const LoopSetup& setup, const LoopState& state, const sim::GroundTruth& truth,
                     std::vector<std::vector<sim::ProximityDetection>>& proximity);

/// Commands made in the believed frame as the true robots execute them: a holonomic velocity is
/// the base's own, so it is turned by the heading error (unicycle commands are unchanged).
void ToTrueFrame(const LoopSetup& setup, const LoopState& state, const sim::GroundTruth& truth,
                 std::vector<sim::RobotCommand>& commands);

/// A robot's camera seeing a wall tag: the base poses its hypotheses imply
/// (localization::BasePoseFromLandmark, from the belief at the step's start). Plain value.
struct WallTagSighting {
  int wall_tag = 0;  ///< index into Scenario::localization.wall_tags
  std::vector<localization::PoseMeasurement> hypotheses;  ///< at least one, likeliest first
};

/// What the localize stage produces.
struct LocalizeOutput {
  std::vector<sim::DeadReckoning> belief;           ///< next LoopState::belief
  std::vector<double> next_sighting;                ///< next LoopState::next_sighting (s)
  int sightings_fused = 0;                          ///< wall-tag sightings fused this step
  std::vector<localization::PositionFix> last_fix;  ///< next LoopState::last_fix
  double next_fix = 0.0;                            ///< next LoopState::next_fix (s)
  std::uint64_t ranging_rng = 0;                    ///< next LoopState::ranging_rng
  bool fixed = false;                               ///< the leader computed fixes this step
};

/// The step's odometry for every robot (from its true motion, `before` to `after`), and at
/// LoopState::next_fix the leader's fixes: for each live robot, the ranges it hears to the fixed
/// beacons and the live beacon robots (sim::MeasureRanges at the true places; a robot beacon
/// is taken to be where it believes it is), and eq. (6)'s most likely position given its dead
/// reckoning (localization::MaximumLikelihoodPosition, prior sigmas the dead reckoning's, at
/// least 1 mm), its heading corrected by the track since its last fix
/// (LocalizationSpec::heading_from_track). The ranges are taken at the fix time: the ping
/// schedule's length only bounds how many beacons fit in a period (validated). Before the
/// odometry, a robot with `sightings` (per robot, of this step's frames) whose
/// LoopState::next_sighting has come fuses the most precise one into its belief
/// (localization::FusePoseMeasurement, the hypothesis nearest the belief, gated); that
/// counts as a fix for the heading's track.
LocalizeOutput Localize(const LoopSetup& setup, const LoopState& state,
                        const std::vector<std::vector<WallTagSighting>>& sightings,
                        const sim::GroundTruth& before, const sim::GroundTruth& after);

// ---- sense -----------------------------------------------------------------------------------

/// The one place that decides what each camera captures: whether camera i is due at `step`
/// (its commanded frame rate, staggered by robot so released cameras do not all capture in the
/// same step; never with the camera off or the battery empty). A released camera's frame is
/// skipped when it could show nothing (CouldSeeSomething from X_WC, the cameras' poses as
/// perception believes them), but one every LoopConfig::quiet_survey_period; not with
/// full_frames, in an oracle run, or before the first decision.
/// @throws InputError unless X_WC has a pose per robot.
std::vector<bool> CamerasDue(const LoopSetup& setup, const LoopState& state,
                             const std::vector<Eigen::Isometry3d>& X_WC);

/// Whether the camera at X_WC (m, as perception believes it) could see something: a target of
/// the setup's bundles that is not predicted (never found, or lost beyond the search: it may be
/// anywhere), a predicted target within 1 m of the field of view and in line of sight (a body's
/// half-width and a prediction that far off), or, while robots localize, a wall tag in view.
bool CouldSeeSomething(const LoopSetup& setup, const LoopState& state,
                       const Eigen::Isometry3d& X_WC);

/// Inputs of the sense stage.
struct SenseInput {
  /// X_WC of each robot's camera (m), scenario order, as perception believes it: what the
  /// measurements are put into the world with and the search regions are predicted from. The
  /// simulator's truth today; an estimated pose can replace it.
  std::vector<Eigen::Isometry3d> X_WC;
  std::vector<bool> due;     ///< CamerasDue
  bool keep_images = false;  ///< render and keep the images of captured cameras
  /// The simulator's truth at the step's start: the cameras render from its poses, and the
  /// oracle sees its targets. Required.
  const sim::GroundTruth* truth = nullptr;
};

/// What the cameras said.
struct SenseOutput {
  std::vector<CameraFrame> frames;                      ///< per robot
  std::vector<vision::TargetMeasurement> measurements;  ///< for the tracker, every camera
  std::vector<int> since_full;                          ///< next LoopState::since_full
  std::vector<bool> missed;                             ///< next LoopState::missed
  /// Per robot, what its proximity sensor reports (LoopConfig::proximity).
  std::vector<std::vector<sim::ProximityDetection>> proximity;
  /// Per robot, the wall tags its frame showed (LoopSetup::wall_tag_bundles); empty unless
  /// Localizing.
  std::vector<std::vector<WallTagSighting>> sightings;
  long frames_rendered = 0;   ///< images rendered
  long frames_processed = 0;  ///< images through vision
  /// Time spent (s), summed over the cameras: with LoopConfig::threads > 1 the threads' time,
  /// which can exceed the step's wall time.
  double render_s = 0.0, vision_s = 0.0;
};

/// Renders the due cameras (when vision needs them or images are kept) and runs vision on them:
/// tracking cameras search regions around the predicted targets (with a full-frame pass every
/// LoopConfig::full_frame_every frames and after a miss), released ones a decimated full frame.
/// A tracking camera's frame is rendered only inside RenderedRegions of its search regions
/// (unless LoopConfig::full_frames, images are kept, or motion blur needs the whole exposure).
/// @throws InputError as the renderer or the detector.
SenseOutput Sense(const LoopSetup& setup, Perception& perception, const LoopState& state,
                  const SenseInput& input);

/// The pixels to render so that, after the scenario's degradations, `regions` hold exactly the
/// pixels of the whole frame degraded alike: each region grown by the reach of the defocus blur
/// (4 sigma, OpenCV's Gaussian kernel on float images, plus 2 px), since the blur mixes pixels
/// from outside a region into it. Noise and gain act per pixel (the noise field is seeded for the
/// whole frame), so they need no margin. Not for motion blur (exposure_time > 0), which Sense
/// renders whole.
std::vector<cv::Rect> RenderedRegions(const Scenario& scenario,
                                      const std::vector<cv::Rect>& regions);

/// Whether a target at p_WG (m) is in the camera's horizontal field of view `fov` (rad) and line
/// of sight, for a camera at X_WC.
bool InView(const Region& region, const Eigen::Isometry3d& X_WC, double fov, const Vector2& p_WG);

// ---- estimate --------------------------------------------------------------------------------

/// What the tracker (or the oracle) makes of the measurements.
struct EstimateOutput {
  vision::TrackerState tracker;           ///< next tracker state
  std::vector<TargetEstimate> estimates;  ///< the targets known at the step's start
  std::map<int, bool> target_known;       ///< next LoopState::target_known
  std::map<int, Pose2> predicted;         ///< the estimates predicted one step ahead
  std::vector<LoopEvent> events;          ///< target_found, target_lost
};

/// Fuses `measurements` in the tracker at the state's time (or takes the true target states
/// from `state.world` as an oracle) and predicts the estimates to the next step for the search
/// regions.
EstimateOutput Estimate(const LoopSetup& setup, const LoopState& state,
                        const std::vector<vision::TargetMeasurement>& measurements);

// ---- decide ----------------------------------------------------------------------------------

/// The scheduler's part of a step.
struct DecideOutput {
  bool decided_now = false;        ///< the period came round
  Decision decision;               ///< in force after the stage
  SchedulerMemory memory;          ///< next memory
  double next_schedule = 0.0;      ///< next decision time (s)
  std::map<int, int> observer;     ///< target id -> robot id
  std::vector<LoopEvent> events;   ///< the diff against the previous decision
  std::map<int, int> handed_over;  ///< target id -> its old robot, for targets that changed robots
  TransitDensity density;          ///< next LoopState::density: the estimates of this step added
};

/// Every period dT, and at once when a robot of the decision in force has run out of charge or
/// the team has lost it (LoopState::lost, left out as an empty battery is):
/// the scheduler on the estimates it can place (inside the region, clear of obstacles), or every
/// robot with charge released when there are none.
DecideOutput Decide(const LoopSetup& setup, const LoopState& state,
                    const std::vector<TargetEstimate>& estimates);

/// The events that going from `before` (nullptr: no decision yet) to `after` implies at `time`
/// (s): camera_count, assign (or watch, for a camera that only keeps handed-over targets in view),
/// handoff (against `observer_before`), release, in that order.
std::vector<LoopEvent> DecisionEvents(double time, const Decision* before, const Decision& after,
                                      const std::map<int, int>& observer_before);

/// The estimated pose of target `id` among `estimates` (the last one with that id), or nullptr.
const Pose2* EstimateOf(const std::vector<TargetEstimate>& estimates, int id);

/// What the camera of `job` keeps in view: its group, then the targets it watches during a
/// handover.
std::vector<int> WatchList(const Assignment& job);
/// The assignment of `robot_id` in `decision`, or nullptr.
const Assignment* AssignmentOf(const Decision& decision, int robot_id);

// ---- act -------------------------------------------------------------------------------------

/// The servo's part of a step.
struct ActOutput {
  std::vector<servo::ControllerState> servo;      ///< next controller states
  std::vector<servo::ServoCommand> command;       ///< per robot
  std::vector<sim::RobotCommand> robot_commands;  ///< what the world executes
};

/// One servo step per robot: idle before the first decision or with an empty battery, released
/// without targets, tracking its group otherwise, aimed from the estimates and measured in its
/// own camera's view (`sensed.frames`, with the camera poses X_WC (m)). Navigation keeps out of
/// the other robots, the estimated targets and what each robot's proximity sensor reports.
/// @throws InputError as servo::ServoStep.
ActOutput Act(const LoopSetup& setup, const LoopState& state,
              const std::vector<TargetEstimate>& estimates, const SenseOutput& sensed,
              const std::vector<Eigen::Isometry3d>& X_WC);

/// The image measurement of a robot's group: the mean normalised image point and depth of the
/// group's aim points, measured in the image for the targets its camera sees and projected from
/// their estimates (m, in W) with the camera pose X_WC for the others, with the pose of the first
/// seen one; none when it sees none of them, or when a member not seen is behind the camera (the
/// servo then turns toward the estimates). The targets it keeps `watching` during a handover join
/// the aim, in order, only while every aim point stays within 0.8 of the half field of view
/// (LoopSetup::fov) of their mean: the old camera of a handover keeps its new group in view first.
std::optional<servo::VisualMeasurement> GroupMeasurement(
    const LoopSetup& setup, const std::vector<int>& group, const std::vector<int>& watching,
    const CameraFrame& frame, const std::vector<TargetEstimate>& estimates,
    const Eigen::Isometry3d& X_WC);

/// The robot commands the world executes for the servo commands.
sim::RobotCommand ToRobotCommand(int robot_id, const servo::ServoCommand& command);

// ---- measure ---------------------------------------------------------------------------------

/// What the step achieved, against the truth.
struct MeasureOutput {
  MetricsSample sample;             ///< per target E (best camera) and observed, per robot
  std::vector<RobotRecord> robots;  ///< per robot
  std::vector<bool> blocked;        ///< next LoopState::blocked
  /// blocked, contact (with a robot or a target), target_entered, target_left, depleted
  std::vector<LoopEvent> events;
  std::vector<double> facing_errors;         ///< vision only (rad)
  std::map<int, OpenHandoff> open_handoffs;  ///< next LoopState::open_handoffs
};

/// Compares the world before and after the step and the estimates with the truth: each camera's
/// E of its group (true and estimated), each present target's best E, robots stopped by
/// obstacles or touching each other or a target's body, targets entering and leaving, batteries
/// running out, and the facing error of every estimate.
MeasureOutput Measure(const LoopSetup& setup, const LoopState& state, const sim::WorldState& after,
                      const sim::GroundTruth& truth_before, const sim::GroundTruth& truth_after,
                      const Decision& decision, const std::vector<TargetEstimate>& estimates,
                      const std::vector<sim::RobotCommand>& commands,
                      const std::map<int, int>& handed_over);

// ---- a step whose stages run elsewhere ---------------------------------------------------------

/// Stages a caller has carried out elsewhere, e.g. by the team's processes over DDS (each robot
/// senses with its own camera and runs its own servo, a world process steps the simulation):
/// each is given what the stage reads and returns what it produces, exactly as the stage would.
/// An empty one runs here.
struct StepDelegates {
  /// Sense(setup, perception, state, input).
  std::function<SenseOutput(const LoopState& state, const SenseInput& input)> sense;
  /// Act(setup, believed, estimates, sensed, X_WC) followed by ToTrueFrame on its robot
  /// commands: `state` is the state at the step's start, `believed` the state Act runs on.
  std::function<ActOutput(const LoopState& state, const LoopState& believed,
                          const std::vector<TargetEstimate>& estimates,
                          const std::vector<Eigen::Isometry3d>& X_WC)>
      act;
  /// sim::StepWorld(world, scenario, commands, dt): the world after the commands.
  std::function<sim::WorldState(const sim::WorldState& world,
                                const std::vector<sim::RobotCommand>& commands)>
      world;
};

/// Step with some stages delegated. With every delegate empty it is Step.
/// @throws InputError as the stages and the delegates.
StepResult Step(const LoopSetup& setup, Perception& perception, const LoopState& state,
                const StepRequest& request, const StepDelegates& delegates);

}  // namespace vantage::loop
