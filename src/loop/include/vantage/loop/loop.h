#pragma once

/// @file
/// The closed loop of vantage as a library. A run is a fixed `LoopSetup` (the scenario and what
/// follows from it), a `LoopState` value, and `Step`, which takes the state and returns the next
/// one with a `StepRecord` of what happened. A step is a sequence of named stages with typed
/// inputs and outputs (vantage/loop/stages.h):
///
///   sense     render every camera due this step and detect its tags (or, as an oracle, read
///             which targets each camera sees from the truth)
///   estimate  fuse the cameras' measurements in the tracker (or take the true states)
///   decide    run the scheduler every period dT; the events are the diff of two decisions
///   act       servo inputs from the estimates and the camera's own view; robot commands
///   world     the simulator steps
///   measure   what the step achieved, against the truth: each camera's E, contacts, errors
///
/// Recorders (vantage/report/run_report.h) consume the records; nothing here writes a file.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "vantage/core/camera.h"
#include "vantage/localization/heading.h"
#include "vantage/model/scenario.h"
#include "vantage/model/tag_bundle.h"
#include "vantage/schedule/metrics.h"
#include "vantage/schedule/scheduler.h"
#include "vantage/servo/servo.h"
#include "vantage/sim/localization.h"
#include "vantage/sim/proximity.h"
#include "vantage/sim/renderer.h"
#include "vantage/sim/world.h"
#include "vantage/vision/observe.h"
#include "vantage/vision/tracker.h"

namespace vantage::loop {

/// How to run the loop. Plain value; the defaults are `vantage simulate`'s.
struct LoopConfig {
  Policy policy = Policy::kPaper;  ///< scheduling policy
  /// Ground-truth target estimates and views instead of vision (for comparison); nothing is
  /// rendered except frames a recorder asks for. Faster, and blind to every vision error.
  bool oracle = false;
  /// Detect in whole frames only (no search regions around the tracker's predictions): slower
  /// (7.3 against 5.8 ms of vision per step in the hallway), finds new tags in every frame.
  bool no_roi = false;
  /// The reference path: every frame rendered whole, a tracking camera's whole-frame passes at
  /// full resolution every full_frame_every frames and after a miss, and every released frame
  /// searched. By default (the fast path) a tracking camera's frame is rendered only inside its
  /// search regions (sim::Renderer::RenderRegions, the same pixels there), and once every target
  /// is tracked its passes after a miss are decimated, its periodic passes come once per
  /// quiet_survey_period, and quiet released frames are skipped: 1.4-2.2x faster, the same
  /// decisions within a scheduling period and a mean evaluation within 0.01 in most runs (a
  /// chaotic run diverges, to either side; docs/simulate.md, docs/benchmarks.md).
  bool full_frames = false;
  /// Threads that render and detect the cameras due in a step, each with its own renderer and
  /// detectors (>= 1). The results are the same for every count (cameras are merged in
  /// scenario order); more is faster with several cameras due, up to the cores.
  int threads = 1;
  /// Robots are discs of this radius (m) for contacts and the navigation layer. Larger keeps
  /// robots further apart and blocks narrow passages.
  double robot_radius = 0.3;
  /// Whole frames are searched decimated by this factor (>= 1, libapriltag's quad_decimate,
  /// corners refined at full resolution): released cameras' surveys and, on the fast path with
  /// every target tracked, a tracking camera's whole-frame pass after a miss, which searches its
  /// predicted regions at full resolution besides. Larger is faster and notices small, distant
  /// tags later; 1 searches whole frames at full resolution.
  double decimate = 2.0;
  /// On the fast path, a released camera's frame is rendered and searched only when it could
  /// show something (CouldSeeSomething), else once in this period (s), in case the tracker is
  /// wrong about where a target is; with every target tracked, a tracking camera's periodic
  /// full-resolution pass comes once in this period too (its regions hold every prediction).
  /// 0 searches every released frame. Longer is faster and notices a misplaced target later.
  double quiet_survey_period = 1.0;
  /// A tracking camera searches its regions of interest, with a full-frame pass every so many
  /// frames (>= 1): fewer finds tags the regions miss later, more costs detection time.
  int full_frame_every = 10;
  /// The predicted tag boxes are grown by this margin (px): a target walking 1 m/s 2 m away
  /// moves ~10 px a frame at fx = 600. Smaller is faster and loses fast targets.
  double roi_margin_px = 40.0;
  /// Robots keep this far (m) outside a target's footprint disc (FootprintRadius), as the
  /// navigation layer sees the estimated targets. Larger: fewer contacts with targets that turn
  /// towards a robot, wider detours around crowds.
  double target_margin = 0.15;
  /// The acceleration (m/s^2) the navigation layer allows an estimated target, which bounds
  /// where it can be by the time a robot has braked. Larger: more berth in front of walkers.
  double target_acceleration = 0.5;
  /// Each robot's proximity sensor, whose detections navigation keeps out of besides the
  /// estimated targets: the camera alone misses the walkers it does not look at. Range 0 leaves
  /// navigation with the camera's estimates only.
  sim::ProximityConfig proximity;
  /// balanced: released robots drive to where targets are likely to come, by the density of
  /// where targets have been (SchedulerConfig::preposition). The density (learned from the
  /// estimates, the entrances as a prior) always decides which released cameras keep watching.
  bool preposition = false;
  /// balanced: a target the tracker has lost stays in the schedule this long (s), standing where
  /// it was lost, so that its camera keeps looking there and finds it again (and the camera count
  /// does not drop and come back). Longer finds targets hidden for longer, and keeps a camera on
  /// one that has gone for good; 0 drops lost targets at once, as the paper does. >= 0.
  double search_time = 5.0;
  TransitDensityConfig density;  ///< how the density learns
  /// Every robot knows its pose exactly, as the paper assumes, even when the scenario has a
  /// `localization` section: the reference a localized run is compared with.
  bool perfect_localization = false;
};

/// What a run keeps fixed: the scenario and everything derived from it once. Plain value.
struct LoopSetup {
  Scenario scenario;                  ///< with the run's duration and seed applied
  LoopConfig config;                  ///< as given
  CameraModel camera;                 ///< every robot's camera (intrinsics and distortion)
  double fov = 0.0;                   ///< horizontal field of view (rad)
  double dt = 0.0;                    ///< step (s), 1 / parameters.rate
  int steps = 0;                      ///< steps in the run
  SchedulerConfig scheduler;          ///< policy, evaluation with the camera's fov, dT
  servo::ServoConfig servo;           ///< frame rates and robot radius from the scenario
  vision::TrackerConfig tracker;      ///< defaults
  std::vector<TagBundle> bundles;     ///< one per target
  std::vector<std::string> families;  ///< tag families of the bundles, sorted, unique
  /// The scenario's wall tags (localization.wall_tags) as bundles, target_id the tag's index
  /// there, and their surveyed poses X_WV (m, rad); empty unless the robots localize.
  std::vector<TagBundle> wall_tag_bundles;
  std::vector<Pose2> wall_tag_poses;  ///< X_WV of each wall tag's plate, in W (m, rad)
  std::map<int, double> aim_height;   ///< target id -> height of its aim point (m)
};

/// The setup of `scenario` run with `config`; `duration` (s) and `seed` replace the scenario's
/// when >= 0.
/// @throws InputError for a scenario the loop cannot run (no camera section, no robots) or a
/// duration that is not > 0, naming the value.
LoopSetup MakeLoopSetup(const Scenario& scenario, const LoopConfig& config, double duration = -1.0,
                        long long seed = -1);

/// A handoff the metrics follow: the robots it goes between (ids).
struct OpenHandoff {
  int to_robot = 0;    ///< the robot taking the target over
  int from_robot = 0;  ///< the robot whose camera saw the target when it was handed over
};

/// The loop's state between steps. Plain value.
struct LoopState {
  int step = 0;                               ///< steps taken
  sim::WorldState world;                      ///< the simulated world (robots and targets)
  vision::TrackerState tracker;               ///< the multi-camera tracker
  SchedulerMemory memory;                     ///< the scheduler's hysteresis
  Decision decision;                          ///< the latest decision (empty before the first)
  bool decided = false;                       ///< whether a decision was made yet
  double next_schedule = 0.0;                 ///< time of the next decision (s)
  std::vector<servo::ControllerState> servo;  ///< per robot, scenario order
  std::vector<servo::ServoCommand> command;   ///< the last command per robot
  std::vector<long> frames;                   ///< frames captured per robot
  std::vector<int> since_full;                ///< region-of-interest frames since a full one
  std::vector<bool> missed;                   ///< a group target was missed in the last frame
  std::map<int, int> observer;                ///< target id -> robot id in the latest decision
  std::map<int, bool> target_known;           ///< target id -> tracked and not lost
  std::map<int, Pose2> predicted;             ///< estimates predicted to this step (m, rad)
  std::vector<bool> blocked;                  ///< robot stopped by an obstacle last step
  TransitDensity density;                     ///< where targets have been (balanced)
  /// target id -> the handoff in progress, for handoffs made while the old camera still saw the
  /// target (E >= kGapLevel), until the new camera sees it as well (MetricsSample)
  std::map<int, OpenHandoff> open_handoffs;
  /// Per robot, where it believes its base is (Scenario::localization): dead reckoning since
  /// the last fix, with its covariance. Empty when robots know their poses (no localization, or
  /// LoopConfig::perfect_localization).
  std::vector<sim::DeadReckoning> belief;
  /// Per robot, its last fix (the surveyed start before the first), for the heading from the
  /// track; empty with `belief`.
  std::vector<localization::PositionFix> last_fix;
  /// Per robot, the earliest time (s) its next wall-tag sighting may be fused: one per
  /// localization period. Empty with `belief`.
  std::vector<double> next_sighting;
  /// Per robot, whether the team has lost it (its process died or hung, team/nodes.h): the
  /// scheduler leaves it out as it does a robot with an empty battery. Empty: none lost.
  std::vector<bool> lost;
  double next_fix = 0.0;          ///< time of the next localization fix (s)
  std::uint64_t ranging_rng = 0;  ///< the ranges' noise generator (splitmix64)
};

/// The state at t = 0: the world at its start, every camera surveying at the full frame rate
/// with the pan still until the first decision.
LoopState StartLoop(const LoopSetup& setup);

/// Something the run did that a person wants in a log. Plain value.
struct LoopEvent {
  double time = 0.0;         ///< s
  std::string kind;          ///< assign, release, handoff, camera_count, target_found, ...
  int robot_id = 0;          ///< the robot concerned, 0 for none
  std::vector<int> targets;  ///< the targets concerned
  std::string detail;        ///< human-readable particulars
};

/// What one camera did in a step. Plain value.
struct CameraFrame {
  bool captured = false;                 ///< the camera was due and took a frame
  vision::FrameObservation observation;  ///< what vision found (empty for the oracle)
  /// The targets the camera sees, with X_CG (m): vision's best hypothesis per observed target,
  /// or the truth for those in the field of view and line of sight (oracle).
  std::vector<std::pair<int, Eigen::Isometry3d>> seen;
  cv::Mat image;  ///< the rendered frame, kept only when the step asked for images
};

/// How much each stage cost in a step (s of wall time).
struct StageCost {
  double render = 0.0, vision = 0.0, tracker = 0.0, scheduler = 0.0, servo = 0.0, world = 0.0;
};

/// One robot's part of a step record. Plain value.
struct RobotRecord {
  bool assigned = false;  ///< it has targets in the decision
  double e_true = 0.0;    ///< E of its group from the true poses (when assigned)
  double e_est = 0.0;     ///< E of its group from the estimates (when assigned)
};

/// Everything a recorder needs of one step. Plain value.
struct StepRecord {
  int step = 0;                              ///< index of the step (0 first)
  double time_before = 0.0;                  ///< the step's start (s)
  double time = 0.0;                         ///< the step's end, the world's new time (s)
  sim::WorldState world;                     ///< the world at `time`
  sim::GroundTruth truth_before;             ///< the truth at time_before
  sim::GroundTruth truth;                    ///< the truth at `time`
  Decision decision;                         ///< in force after this step's decide stage
  bool decided_now = false;                  ///< the scheduler ran this step
  double schedule_time = 0.0;                ///< the time of the latest decision (s)
  std::vector<TargetEstimate> estimates;     ///< the estimates the step decided and acted on
  std::vector<servo::ServoCommand> command;  ///< per robot
  std::vector<CameraFrame> frames;           ///< per robot
  std::vector<RobotRecord> robots;           ///< per robot
  MetricsSample sample;                      ///< E per target (best camera), distances, energy
  std::vector<LoopEvent> events;             ///< in the order they happened
  std::vector<double> facing_errors;         ///< |estimate - truth| of facing (rad), vision only
  long frames_rendered = 0;                  ///< this step
  long frames_processed = 0;                 ///< this step
  StageCost cost;                            ///< this step
  /// Per robot, its believed base pose at `time` and covariance (LoopState::belief); empty when
  /// robots know their poses.
  std::vector<sim::DeadReckoning> belief;
  bool fixed_now = false;   ///< the leader computed localization fixes at the end of this step
  int sightings_fused = 0;  ///< wall-tag sightings fused into the robots' beliefs this step
};

/// What a caller asks of one step beyond the loop itself.
struct StepRequest {
  /// Render (even as an oracle) and keep every captured camera image in the record, e.g. for a
  /// video frame.
  bool keep_images = false;
};

/// Objects with buffers and contexts that a step uses but that are not state: the renderer and
/// the tag detectors. Owned by the caller, one per run (not thread-safe).
class Perception {
 public:
  /// Detectors for every family of the setup and a renderer when `render` (an oracle run that
  /// keeps no images needs none), once per LoopConfig::threads (at most one per robot): unit k
  /// is thread k's.
  /// @throws InputError when OSMesa cannot be loaded.
  Perception(const LoopSetup& setup, bool render);
  ~Perception();
  Perception(Perception&&) noexcept;
  Perception& operator=(Perception&&) noexcept;

  /// How many units (threads' renderers and detectors) it holds.
  int units() const;
  /// Unit `unit`'s renderer; throws InputError when this Perception was made without one.
  sim::Renderer& renderer(int unit = 0);
  /// Unit `unit`'s detector of `family`, which searches at full resolution or decimated
  /// (TagDetector::Detect) with one decode table.
  const vision::TagDetector& detector(const std::string& family, int unit = 0) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The next state and what happened.
struct StepResult {
  LoopState next;     ///< the state after the step
  StepRecord record;  ///< the step's record
};

/// One step of the loop: sense, estimate, decide, act, world, measure.
/// @throws InputError as the stages (e.g. an unreadable scenario state).
StepResult Step(const LoopSetup& setup, Perception& perception, const LoopState& state,
                const StepRequest& request = {});

/// Whether the loop has run all the setup's steps.
inline bool Finished(const LoopSetup& setup, const LoopState& state) {
  return state.step >= setup.steps;
}

}  // namespace vantage::loop
