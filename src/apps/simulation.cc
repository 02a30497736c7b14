#include "simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "vantage/report/simulation_video.h"
#include "vantage/servo/navigation.h"
#include "vantage/servo/servo.h"
#include "vantage/sim/renderer.h"
#include "vantage/sim/world.h"
#include "vantage/core/camera.h"
#include "vantage/core/camera.h"
#include "vantage/core/error.h"
#include "vantage/loop/adapters.h"
#include "vantage/core/numbers.h"
#include "vantage/placement/evaluation.h"
#include "vantage/core/frames.h"
#include "vantage/schedule/metrics.h"
#include "vantage/placement/placement.h"
#include "vantage/report/plot.h"
#include "vantage/model/tag_bundle.h"
#include "vantage/vision/detector.h"
#include "vantage/vision/observe.h"
#include "vantage/vision/target_pose.h"
#include "vantage/vision/tracker.h"

namespace vantage::cli {
namespace {

// Robots are discs of this radius for contacts and the navigation layer (servo's default).
constexpr double kRobotRadius = 0.3;
// Region-of-interest detection of tracking cameras: a full-frame pass every so many frames, and
// the predicted tag boxes grown by this margin (px; a target walking 1 m/s 2 m away moves ~10 px
// per frame at fx = 600).
constexpr int kFullFrameEvery = 10;
constexpr double kRoiMarginPx = 40.0;

using Clock = std::chrono::steady_clock;
double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// What one robot's camera said in the current step.
struct CameraFrame {
  bool captured = false;
  vision::FrameObservation observation;
  cv::Mat image;  // kept for the video
};

// The loop's state between steps. Plain value.
struct LoopState {
  sim::WorldState world;
  vision::TrackerState tracker;
  SchedulerMemory memory;
  Decision decision;
  bool decided = false;
  double next_schedule = 0.0;
  std::vector<servo::ControllerState> servo;
  std::vector<servo::ServoCommand> command;  // the last command per robot
  std::vector<long> frames;                  // frames captured per robot
  std::vector<int> since_full;               // region-of-interest frames since a full one
  std::vector<bool> missed;                  // a group target was missed in the last frame
};

struct Timing {
  double render = 0, vision = 0, tracker = 0, scheduler = 0, servo = 0, world = 0, output = 0;
};

std::string Join(const std::vector<int>& ids, const char* separator = " ") {
  std::string out;
  for (int id : ids) out += (out.empty() ? "" : separator) + std::to_string(id);
  return out;
}

const Assignment* AssignmentOf(const Decision& d, int robot_id) {
  for (const Assignment& a : d.assignments) {
    if (a.robot_id == robot_id) return &a;
  }
  return nullptr;
}

// Whether a target at p_WG is in the camera's horizontal field of view and line of sight.
bool InView(const Region& region, const Eigen::Isometry3d& X_WC, double fov, const Vector2& p_WG) {
  const Vector2 p_WC = X_WC.translation().head<2>();
  const Eigen::Vector3d z = X_WC.linear().col(2);
  const double view = std::atan2(z.y(), z.x());
  const Vector2 d = p_WG - p_WC;
  if (d.norm() < 1e-6) return false;
  if (std::abs(WrapAngle(std::atan2(d.y(), d.x()) - view)) > 0.5 * fov) return false;
  return HasLineOfSight(region, p_WC, p_WG);
}

}  // namespace

SimulationResult RunSimulation(const Scenario& input_scenario, const SimulationOptions& options) {
  Scenario scenario = input_scenario;
  if (options.duration >= 0.0) {
    VANTAGE_THROW_UNLESS(std::isfinite(options.duration) && options.duration > 0.0,
                         "--duration is " << options.duration << " s, expected > 0");
    scenario.parameters.duration = options.duration;
  }
  if (options.seed >= 0) scenario.parameters.seed = static_cast<std::uint32_t>(options.seed);
  VANTAGE_THROW_UNLESS(scenario.camera.has_value(),
                       scenario.source << " has no camera section; simulate renders the cameras");
  VANTAGE_THROW_UNLESS(!scenario.robots.empty(), scenario.source << " has no robots");
  VANTAGE_THROW_UNLESS(options.video_fps > 0.0 && options.video_fps <= scenario.parameters.rate,
                       "video frame rate is " << options.video_fps << " Hz, expected in (0, "
                                              << scenario.parameters.rate << "]");
  MakeOutputDir(options.out, "--out");
  const auto wall_start = Clock::now();

  const CameraIntrinsics intrinsics = *scenario.camera;
  const CameraModel camera{intrinsics, scenario.camera_distortion};
  const double fov = HorizontalFov(intrinsics);
  const double dt = 1.0 / scenario.parameters.rate;
  const int steps =
      static_cast<int>(std::ceil(scenario.parameters.duration * scenario.parameters.rate - 1e-9));
  const size_t n_robots = scenario.robots.size();
  const size_t n_targets = scenario.targets.size();

  SchedulerConfig scheduler;
  scheduler.policy = options.policy;
  scheduler.evaluation = scenario.parameters.evaluation;
  scheduler.evaluation.fov = fov;
  scheduler.threshold = scenario.parameters.threshold;
  scheduler.period = scenario.parameters.period;
  Validate(scheduler);
  servo::ServoConfig servo_config;
  servo_config.tracking_frame_rate = scenario.frame_rate;
  servo_config.released_frame_rate = scenario.released_frame_rate;
  servo_config.navigation.robot_radius = kRobotRadius;
  servo::Validate(servo_config);
  const vision::TrackerConfig tracker_config;
  const std::vector<TagBundle> bundles = BundlesFromScenario(scenario);
  std::set<std::string> families;
  for (const TagBundle& b : bundles) families.insert(b.family);
  std::map<std::string, vision::TagDetector> detectors, survey_detectors;
  for (const std::string& f : families) {
    vision::DetectorConfig c;
    c.family = f;
    detectors.emplace(f, vision::TagDetector(c));
    c.decimate = 2.0;
    survey_detectors.emplace(f, vision::TagDetector(c));
  }
  // The height of each target's aim point: its first tag's centre.
  std::map<int, double> aim_height;
  for (const TargetSpec& t : scenario.targets) {
    aim_height[t.id] = t.body.tags.empty() ? 1.0 : t.body.tags[0].center_height;
  }
  std::unique_ptr<sim::Renderer> renderer;
  const bool need_renderer = !options.oracle || options.video || options.snapshot >= 0.0;
  if (need_renderer) renderer = std::make_unique<sim::Renderer>(intrinsics);

  LoopState state;
  state.world = sim::StartWorld(scenario);
  state.servo.resize(n_robots);
  state.command.resize(n_robots);
  state.frames.assign(n_robots, 0);
  state.since_full.assign(n_robots, 0);
  state.missed.assign(n_robots, true);
  // Before the first decision every camera surveys at the full frame rate, pan still.
  for (servo::ServoCommand& c : state.command) {
    c.camera_on = true;
    c.frame_rate = scenario.frame_rate;
  }

  // Outputs.
  std::string header = "time_s";
  for (const RobotSpec& r : scenario.robots) {
    const std::string p = "r" + std::to_string(r.id) + "_";
    header += "," + p + "x," + p + "y," + p + "theta," + p + "pan," + p + "targets," + p +
              "e_true," + p + "e_est," + p + "charge_j," + p + "camera_hz";
  }
  for (const TargetSpec& t : scenario.targets) {
    const std::string p = "t" + std::to_string(t.id) + "_";
    header += "," + p + "x," + p + "y," + p + "phi," + p + "est_x," + p + "est_y," + p +
              "est_phi," + p + "e_true";
  }
  CsvWriter timeline(options.out + "/timeline.csv", header);
  CsvWriter events(options.out + "/events.csv", "time_s,event,robot,targets,detail");
  const auto event = [&](double t, const std::string& what, int robot, const std::string& targets,
                         const std::string& detail) {
    events.Row(FormatNumber(t, 6) + "," + what + "," + (robot > 0 ? std::to_string(robot) : "") +
               "," + targets + "," + detail);
  };
  std::optional<VideoSink> video;
  if (options.video) video.emplace(options.out + "/simulation.mp4", options.video_fps);
  const int video_every =
      std::max(1, static_cast<int>(std::lround(scenario.parameters.rate / options.video_fps)));

  MetricsTotals totals = MakeTotals(static_cast<int>(n_targets), static_cast<int>(n_robots),
                                    scenario.parameters.threshold);
  Timing timing;
  long frames_rendered = 0, frames_processed = 0;
  int collisions = 0;
  std::vector<double> facing_errors;
  std::map<int, int> observer;       // target -> robot in the last decision
  std::map<int, bool> target_known;  // target -> tracked and not lost
  std::vector<std::vector<Vector2>> robot_paths(n_robots), target_paths(n_targets);
  std::vector<Vector2> optimum_path;
  std::vector<std::vector<Vector2>> robot_evaluation(n_robots);  // (t, E_true of its group)
  std::vector<std::vector<Vector2>> target_evaluation(n_targets);
  std::vector<double> handoff_times;
  std::vector<std::pair<int, Pose2>> sampled_targets;  // (id, pose) every 3 s
  std::vector<bool> robot_blocked(n_robots, false);
  std::map<int, Pose2> estimate_of_prev;  // the tracker's estimates of the previous step
  Progress progress("simulate", steps, options.progress);

  for (int step = 0; step < steps; ++step) {
    const double t = state.world.time;
    const sim::GroundTruth truth = sim::MakeGroundTruth(scenario, state.world);

    // 1. Cameras: render and observe those due this step.
    std::vector<CameraFrame> frames(n_robots);
    auto t0 = Clock::now();
    std::optional<sim::RenderScene> scene;  // made on the first frame rendered this step
    const bool video_step = options.video && step % video_every == 0;
    const bool snapshot_step =
        options.snapshot >= 0.0 &&
        step == static_cast<int>(std::lround(options.snapshot * scenario.parameters.rate));
    const bool video_frame = video_step || snapshot_step;
    std::vector<vision::TargetMeasurement> measurements;
    for (size_t i = 0; i < n_robots; ++i) {
      const servo::ServoCommand& c = state.command[i];
      if (!c.camera_on || c.frame_rate <= 0.0 || state.world.robots[i].charge <= 0.0) continue;
      const int every =
          std::max(1, static_cast<int>(std::lround(scenario.parameters.rate / c.frame_rate)));
      // Staggered so that released cameras do not all capture in the same step.
      if ((step + static_cast<int>(i)) % every != 0) continue;
      frames[i].captured = true;
      ++state.frames[i];
      if (options.oracle && !video_frame) continue;
      const auto r0 = Clock::now();
      if (!scene) scene = sim::MakeRenderScene(scenario, state.world);
      cv::Mat image = renderer->Render(*scene, truth.robots[i].X_WC);
      if (scenario.degradations.noise_sigma > 0.0 || scenario.degradations.defocus_sigma_px > 0.0 ||
          scenario.degradations.gain != 1.0) {
        Degradations d = scenario.degradations;
        d.exposure_time = 0.0;  // motion blur needs the image motion, left out here
        image = sim::Degrade(image, d, Eigen::Vector2d::Zero(),
                             scenario.parameters.seed * 7919u + static_cast<unsigned>(i) * 104729u +
                                 static_cast<unsigned>(step));
      }
      ++frames_rendered;
      const auto r1 = Clock::now();
      timing.render += Seconds(r1 - r0);
      if (!options.oracle) {
        // A released camera only has to notice targets: a decimated quad search is enough.
        // A tracking camera searches where its tracker predicts its targets, with a full-frame
        // pass every kFullFrameEvery frames and whenever a predicted target was missed.
        const bool tracking = state.decided && AssignmentOf(state.decision, scenario.robots[i].id);
        std::optional<vision::SearchRegions> regions;
        if (tracking && !options.no_roi && !state.missed[i] &&
            state.since_full[i] + 1 < kFullFrameEvery) {
          vision::SearchRegions rois;
          const Eigen::Isometry3d X_CW = truth.robots[i].X_WC.inverse();
          for (const TagBundle& b : bundles) {
            const auto e = estimate_of_prev.find(b.target_id);
            if (e == estimate_of_prev.end()) continue;
            const cv::Rect r =
                vision::PredictedRegion(b, X_CW * TargetPose(e->second), camera, kRoiMarginPx);
            if (!r.empty()) rois.push_back(r);
          }
          if (!rois.empty()) regions = rois;
        }
        state.since_full[i] = regions ? state.since_full[i] + 1 : 0;
        for (auto& [family, detector] : (tracking ? detectors : survey_detectors)) {
          vision::FrameObservation seen =
              vision::ObserveFrame(detector, image, bundles, 0.0, camera, {}, regions);
          for (auto& tag : seen.tags) frames[i].observation.tags.push_back(std::move(tag));
          for (auto& target : seen.targets) {
            measurements.push_back(vision::MeasurementFromObservation(target, truth.robots[i].X_WC,
                                                                      t, scenario.robots[i].id));
            frames[i].observation.targets.push_back(std::move(target));
          }
        }
        if (tracking) {
          // Missed: a target of its group that the regions were meant to hold was not seen.
          bool missed = false;
          for (int id : AssignmentOf(state.decision, scenario.robots[i].id)->target_ids) {
            bool seen = false;
            for (const auto& o : frames[i].observation.targets) seen = seen || o.target_id == id;
            missed = missed || !seen;
          }
          state.missed[i] = missed;
        }
        ++frames_processed;
        timing.vision += Seconds(Clock::now() - r1);
      }
      if (video_frame) frames[i].image = image;
    }
    (void)t0;

    // 2. Tracking (vision) or ground truth (oracle).
    t0 = Clock::now();
    std::vector<TargetEstimate> estimates;
    std::map<int, Pose2> estimate_of;
    std::map<int, Vector2> velocity_of;
    if (options.oracle) {
      estimates = loop::TrueTargetEstimates(state.world);
    } else {
      state.tracker = vision::UpdateTracker(state.tracker, measurements, tracker_config).state;
      const auto tracked = vision::TrackedTargets(state.tracker, t, tracker_config);
      estimates = loop::SchedulerEstimates(tracked);
      for (const vision::TrackedTarget& tt : tracked) {
        const bool known = !tt.lost;
        const bool was = target_known.count(tt.target_id) && target_known[tt.target_id];
        if (known != was) {
          event(t, known ? "target_found" : "target_lost", 0, std::to_string(tt.target_id), "");
        }
        target_known[tt.target_id] = known;
      }
    }
    for (const TargetEstimate& e : estimates) {
      estimate_of[e.id] = e.pose;
      velocity_of[e.id] = e.velocity;
    }
    estimate_of_prev.clear();
    for (const TargetEstimate& e : estimates) {
      // Predicted one step ahead, for the next frame's search regions.
      estimate_of_prev[e.id] =
          Pose2{e.pose.x + e.velocity.x() * dt, e.pose.y + e.velocity.y() * dt, e.pose.theta};
    }
    timing.tracker += Seconds(Clock::now() - t0);

    // 3. Scheduling every period.
    t0 = Clock::now();
    if (t >= state.next_schedule - 1e-9) {
      state.next_schedule += scenario.parameters.period;
      // Only estimates the scheduler can place (inside the region, clear of obstacles).
      std::vector<TargetEstimate> placeable;
      for (const TargetEstimate& e : estimates) {
        if (IsFree(scenario.region, e.pose.position())) placeable.push_back(e);
      }
      Decision decision;
      if (!placeable.empty()) {
        const ScheduleResult result = Schedule(loop::SchedulerRobots(scenario, state.world),
                                               placeable, scenario.region, scheduler, state.memory);
        decision = result.decision;
        state.memory = result.memory;
      } else {
        for (const RobotSpec& r : scenario.robots) decision.released.push_back(r.id);
      }
      // Events against the previous decision.
      if (!state.decided || decision.camera_count != state.decision.camera_count) {
        event(t, "camera_count", 0, "",
              (state.decided ? std::to_string(state.decision.camera_count) : std::string("0")) +
                  " -> " + std::to_string(decision.camera_count));
      }
      std::map<int, int> new_observer;
      for (const Assignment& a : decision.assignments) {
        const Assignment* before =
            state.decided ? AssignmentOf(state.decision, a.robot_id) : nullptr;
        if (!before || before->target_ids != a.target_ids) {
          event(t, "assign", a.robot_id, Join(a.target_ids),
                "goal " + FormatNumber(a.goal.x, 4) + " " + FormatNumber(a.goal.y, 4) +
                    " predicted E " + FormatNumber(a.predicted_value, 3));
        }
        for (int id : a.target_ids) new_observer[id] = a.robot_id;
      }
      for (const auto& [target, robot] : new_observer) {
        const auto old = observer.find(target);
        if (old != observer.end() && old->second != robot) {
          event(t, "handoff", robot, std::to_string(target),
                "from robot " + std::to_string(old->second));
          handoff_times.push_back(t);
        }
      }
      for (int id : decision.released) {
        if (!state.decided || AssignmentOf(state.decision, id) != nullptr) {
          event(t, "release", id, "", "");
        }
      }
      observer = new_observer;
      state.decision = decision;
      state.decided = true;
    }
    timing.scheduler += Seconds(Clock::now() - t0);
    if (t >= state.next_schedule - scenario.parameters.period - 1e-9 &&
        t < state.next_schedule - scenario.parameters.period + 0.5 * dt) {
      // The single-camera optimum of all targets, for the top-down figure (outside the
      // scheduler's timing: it is not part of the loop).
      if (options.plots && !truth.targets.empty()) {
        std::vector<Pose2> poses;
        for (const sim::TargetTruth& tt : truth.targets) poses.push_back(tt.pose);
        PlacementOptions po = scheduler.placement;
        const Placement p = OptimalPlacement(poses, scheduler.evaluation, scenario.region, po);
        optimum_path.push_back(p.p_WC);
      }
    }

    // 4. Servo: one step per robot.
    t0 = Clock::now();
    std::vector<sim::RobotCommand> commands;
    for (size_t i = 0; i < n_robots; ++i) {
      const RobotSpec& spec = scenario.robots[i];
      const sim::RobotWorldState& r = state.world.robots[i];
      servo::ServoInput in;
      in.base = r.base;
      in.pan = r.pan;
      in.velocity_W = r.velocity_W;
      in.forward_speed = r.forward_speed;
      for (size_t j = 0; j < n_robots; ++j) {
        if (j == i) continue;
        servo::DiscObstacle other;
        other.position = state.world.robots[j].base.position();
        other.radius = kRobotRadius;
        other.velocity = state.world.robots[j].velocity_W;
        other.max_acceleration = scenario.robots[j].max_acceleration;
        in.others.push_back(other);
      }
      const Assignment* job = state.decided ? AssignmentOf(state.decision, spec.id) : nullptr;
      if (r.charge <= 0.0) {
        in.mode = servo::ServoMode::kIdle;
      } else if (!state.decided) {
        in.mode = servo::ServoMode::kIdle;  // surveying: hold still until the first decision
      } else if (!job) {
        in.mode = servo::ServoMode::kReleased;
      } else {
        in.mode = servo::ServoMode::kTrack;
        in.goal.camera_goal = job->goal;
        Vector2 centroid = Vector2::Zero();
        int n = 0;
        for (int id : job->target_ids) {
          const auto e = estimate_of.find(id);
          if (e == estimate_of.end()) continue;
          in.goal.targets.push_back(servo::GoalTarget{id, e->second, velocity_of[id]});
          centroid += e->second.position();
          ++n;
        }
        in.goal.aim_W = n > 0 ? Vector2(centroid / n) : job->goal.position();
        in.goal.aim_height = job->target_ids.empty() ? 1.0 : aim_height[job->target_ids[0]];
        // The image measurement: the group's targets seen in this robot's frame.
        const Eigen::Isometry3d& X_WC = truth.robots[i].X_WC;
        Vector2 sum = Vector2::Zero();
        int seen = 0;
        double depth = 0.0;
        std::optional<Eigen::Isometry3d> X_CG;
        int seen_id = 0;
        for (int id : job->target_ids) {
          std::optional<Eigen::Isometry3d> pose;
          if (options.oracle) {
            for (const sim::TargetTruth& tt : truth.targets) {
              if (tt.id == id && frames[i].captured &&
                  InView(scenario.region, X_WC, fov, tt.pose.position())) {
                pose = X_WC.inverse() * tt.X_WG;
              }
            }
          } else {
            for (const vision::TargetObservation& o : frames[i].observation.targets) {
              if (o.target_id == id) pose = o.hypotheses[0].X_CG;
            }
          }
          if (!pose) continue;
          const Eigen::Vector3d p_C = *pose * Eigen::Vector3d(0.0, 0.0, aim_height[id]);
          if (p_C.z() <= 0.05) continue;
          sum += Vector2(p_C.x() / p_C.z(), p_C.y() / p_C.z());
          depth += p_C.z();
          if (!X_CG) {
            X_CG = *pose;
            seen_id = id;
          }
          ++seen;
        }
        if (seen > 0) {
          servo::VisualMeasurement m;
          m.target_id = seen_id;
          m.center = sum / seen;
          m.depth = depth / seen;
          if (seen_id == job->target_ids[0]) m.X_CG = X_CG;
          in.measurement = m;
        }
      }
      const servo::ServoOutput out =
          servo::ServoStep(servo_config, spec, scenario.region, state.servo[i], in, dt);
      state.servo[i] = out.next;
      servo::ServoCommand command = out.command;
      if (!state.decided && r.charge > 0.0) {  // survey before the first decision
        command.camera_on = true;
        command.frame_rate = scenario.frame_rate;
      }
      state.command[i] = command;
      sim::RobotCommand rc;
      rc.robot_id = spec.id;
      rc.velocity_W = command.velocity_W;
      rc.forward_speed = command.forward_speed;
      rc.turn_rate = command.turn_rate;
      rc.pan_rate = command.pan_rate;
      rc.camera_on = command.camera_on;
      commands.push_back(rc);
    }
    timing.servo += Seconds(Clock::now() - t0);

    // 5. The world steps.
    t0 = Clock::now();
    const sim::WorldState before = state.world;
    auto [next_world, next_truth] = sim::StepWorld(state.world, scenario, commands, dt);
    state.world = next_world;
    timing.world += Seconds(Clock::now() - t0);

    // 6. Metrics and outputs, at the new time.
    t0 = Clock::now();
    MetricsSample sample;
    sample.dt = dt;
    sample.target_value.assign(n_targets, 0.0);
    sample.target_observed.assign(n_targets, false);
    std::vector<double> robot_e_true(n_robots, 0.0), robot_e_est(n_robots, 0.0);
    for (size_t i = 0; i < n_robots; ++i) {
      sample.robot_distance.push_back(state.world.robots[i].distance - before.robots[i].distance);
      sample.robot_energy.push_back(state.world.robots[i].energy - before.robots[i].energy);
      // A robot that asked to move but stood still was stopped by the world at an obstacle.
      const double asked = commands[i].velocity_W.norm() + std::abs(commands[i].forward_speed);
      const bool blocked =
          asked > 0.05 && sample.robot_distance.back() < 1e-9 && state.world.robots[i].charge > 0.0;
      if (blocked && !robot_blocked[i]) {
        ++collisions;
        event(state.world.time, "blocked", scenario.robots[i].id, "",
              "stopped at an obstacle or wall");
      }
      robot_blocked[i] = blocked;
      for (size_t j = 0; j < i; ++j) {
        const double d =
            (state.world.robots[i].base.position() - state.world.robots[j].base.position()).norm();
        const double d_before =
            (before.robots[i].base.position() - before.robots[j].base.position()).norm();
        if (d < 2.0 * kRobotRadius && d_before >= 2.0 * kRobotRadius) {
          ++collisions;
          event(state.world.time, "contact", scenario.robots[i].id, "",
                "robot " + std::to_string(scenario.robots[j].id));
        }
      }
      const Assignment* job = AssignmentOf(state.decision, scenario.robots[i].id);
      if (!job) continue;
      const Eigen::Isometry3d& X_WC = next_truth.robots[i].X_WC;
      const Vector2 p_WC = X_WC.translation().head<2>();
      double e_true = 1.0, e_est = 1.0;
      for (int id : job->target_ids) {
        for (size_t k = 0; k < n_targets; ++k) {
          if (next_truth.targets[k].id != id) continue;
          const Pose2& pose = next_truth.targets[k].pose;
          const bool in_view = InView(scenario.region, X_WC, fov, pose.position());
          const double e = in_view ? ETotal(p_WC, pose, scheduler.evaluation) : 0.0;
          e_true *= e;
          if (in_view) sample.target_observed[k] = true;
          sample.target_value[k] = std::max(sample.target_value[k], e);
        }
        const auto est = estimate_of.find(id);
        e_est *= est == estimate_of.end() ? 0.0 : ETotal(p_WC, est->second, scheduler.evaluation);
      }
      robot_e_true[i] = e_true;
      robot_e_est[i] = e_est;
    }
    int step_handoffs = 0;
    if (!handoff_times.empty() && std::abs(handoff_times.back() - t) < 1e-9) {
      step_handoffs =
          static_cast<int>(std::count_if(handoff_times.begin(), handoff_times.end(),
                                         [&](double h) { return std::abs(h - t) < 1e-9; }));
    }
    sample.handoffs = step_handoffs;
    totals = Accumulate(totals, sample);

    std::ostringstream row;
    row << FormatNumber(state.world.time, 8);
    for (size_t i = 0; i < n_robots; ++i) {
      const sim::RobotWorldState& r = state.world.robots[i];
      const Assignment* job = AssignmentOf(state.decision, r.id);
      const servo::ServoCommand& c = state.command[i];
      row << "," << FormatNumber(r.base.x, 7) << "," << FormatNumber(r.base.y, 7) << ","
          << FormatNumber(r.base.theta, 7) << "," << FormatNumber(r.pan, 7) << ","
          << (job ? Join(job->target_ids) : "") << ","
          << (job ? FormatNumber(robot_e_true[i], 5) : "") << ","
          << (job ? FormatNumber(robot_e_est[i], 5) : "") << "," << FormatNumber(r.charge, 7) << ","
          << FormatNumber(c.camera_on ? c.frame_rate : 0.0, 4);
      robot_paths[i].push_back(r.base.position());
      if (job) robot_evaluation[i].emplace_back(state.world.time, robot_e_true[i]);
    }
    for (size_t k = 0; k < n_targets; ++k) {
      const sim::TargetTruth& tt = next_truth.targets[k];
      row << "," << FormatNumber(tt.pose.x, 7) << "," << FormatNumber(tt.pose.y, 7) << ","
          << FormatNumber(tt.pose.theta, 7);
      const auto est = estimate_of.find(tt.id);
      if (est != estimate_of.end()) {
        row << "," << FormatNumber(est->second.x, 7) << "," << FormatNumber(est->second.y, 7) << ","
            << FormatNumber(est->second.theta, 7);
        if (!options.oracle) {
          // The estimate is of time t, the truth of t + dt: compare with the truth at t.
          for (const sim::TargetTruth& old : truth.targets) {
            if (old.id == tt.id)
              facing_errors.push_back(std::abs(WrapAngle(est->second.theta - old.pose.theta)));
          }
        }
      } else {
        row << ",,,";
      }
      row << "," << FormatNumber(sample.target_value[k], 5);
      target_paths[k].push_back(tt.pose.position());
      target_evaluation[k].emplace_back(state.world.time, sample.target_value[k]);
      if (step % static_cast<int>(std::max(1.0, std::round(scenario.parameters.rate * 3.0))) == 0) {
        sampled_targets.emplace_back(tt.id, tt.pose);
      }
    }
    timeline.Row(row.str());

    if (video_frame) {
      CanvasScene canvas;
      canvas.region = scenario.region;
      canvas.time = state.world.time;
      canvas.title = std::filesystem::path(scenario.source).filename().string() + ", " +
                     PolicyName(options.policy) + (options.oracle ? ", oracle" : ", vision");
      std::vector<std::pair<std::string, cv::Mat>> images;
      for (size_t i = 0; i < n_robots; ++i) {
        const sim::RobotWorldState& r = state.world.robots[i];
        const Assignment* job = AssignmentOf(state.decision, r.id);
        CanvasRobot cr;
        cr.id = r.id;
        cr.position = r.base.position();
        cr.view_direction = WrapAngle(r.base.theta + r.pan);
        cr.fov = fov;
        cr.active = job != nullptr;
        if (job) cr.target_ids = job->target_ids;
        canvas.robots.push_back(cr);
        if (job && !frames[i].image.empty()) {
          images.emplace_back("R" + std::to_string(r.id) + " -> T" + Join(job->target_ids, " T"),
                              frames[i].image);
        }
      }
      for (const sim::TargetTruth& tt : next_truth.targets) {
        CanvasTarget ct;
        ct.id = tt.id;
        ct.truth = tt.pose;
        const auto est = estimate_of.find(tt.id);
        if (est != estimate_of.end()) ct.estimate = est->second;
        canvas.targets.push_back(ct);
      }
      canvas.robot_paths = robot_paths;
      canvas.target_paths = target_paths;
      const cv::Mat composed = ComposeVideoFrame(DrawTopDown(canvas, 720, 480), images, 480);
      if (video_step) video->Write(composed);
      if (snapshot_step) WriteImageAtomically(options.out + "/snapshot.png", composed);
    }
    timing.output += Seconds(Clock::now() - t0);
    char note[64];
    std::snprintf(note, sizeof(note), "t = %.1f s", state.world.time);
    progress.Update(step + 1, note);
  }
  progress.Finish();
  if (video) video->Finish();

  // Figures.
  const MetricsSummary summary = Summarize(totals);
  const std::string name = std::filesystem::path(scenario.source).stem().string();
  if (options.plots) {
    MapFigure map;
    map.region = scenario.region;
    map.title = name + ", " + PolicyName(options.policy) + (options.oracle ? ", oracle" : "") +
                ": targets every 3 s";
    // Wide regions get a short page, so the map fills it.
    const Box2 box = BoundingBox(scenario.region.boundary);
    map.height_px =
        static_cast<int>(std::clamp(1000.0 * box.height() / box.width() + 260.0, 420.0, 900.0));
    for (const auto& [id, p] : sampled_targets) map.targets.push_back(MapTarget{id, p});
    for (size_t i = 0; i < n_robots; ++i) {
      map.robots.push_back(
          MapRobot{scenario.robots[i].id, scenario.robots[i].start.position(), 0.0, 0.0, false});
      map.paths.push_back(MapPath{MapPath::Kind::kRobot, robot_paths[i]});
    }
    for (size_t k = 0; k < n_targets; ++k) {
      map.paths.push_back(MapPath{MapPath::Kind::kTarget, target_paths[k]});
    }
    map.paths.push_back(MapPath{MapPath::Kind::kOptimum, optimum_path});
    WriteMapPng(map, options.out + "/topdown.png");

    LineFigure figure;
    figure.title = name + ": evaluation over time (" + PolicyName(options.policy) +
                   (options.oracle ? ", oracle)" : ", from images)");
    figure.width_px = 1100;
    figure.height_px = 800;
    LinePanel cameras;
    cameras.title = "each camera's evaluation of its group (true poses)";
    cameras.x_label = "time [s]";
    cameras.y_label = "E";
    cameras.y_range = std::pair{0.0, 1.05};
    cameras.x_range = std::pair{0.0, scenario.parameters.duration};
    cameras.horizontal_lines.push_back({scenario.parameters.threshold, "threshold"});
    for (double h : handoff_times) cameras.vertical_marks.push_back({h, "handoff"});
    for (size_t i = 0; i < n_robots; ++i) {
      if (robot_evaluation[i].empty()) continue;
      PlotSeries s;
      s.label = "camera " + std::to_string(scenario.robots[i].id);
      s.colour = static_cast<int>(i);
      // Gaps (released periods) split the line.
      s.points = robot_evaluation[i];
      cameras.series.push_back(s);
    }
    LinePanel targets_panel = cameras;
    targets_panel.title = "each target's evaluation by its best camera";
    targets_panel.series.clear();
    targets_panel.vertical_marks.clear();
    for (size_t k = 0; k < n_targets; ++k) {
      PlotSeries s;
      s.label = "object " + std::to_string(scenario.targets[k].id);
      s.colour = static_cast<int>(k);
      s.points = target_evaluation[k];
      targets_panel.series.push_back(s);
    }
    figure.panels = {cameras, targets_panel};
    WriteLineFigurePng(figure, options.out + "/evaluation.png");
  }

  const double wall = Seconds(Clock::now() - wall_start);
  SimulationResult result;
  result.scenario = scenario.source;
  result.policy = PolicyName(options.policy);
  result.oracle = options.oracle;
  result.seed = scenario.parameters.seed;
  result.duration = summary.duration;
  result.mean_evaluation = summary.mean_evaluation;
  double above = 0.0;
  for (double f : summary.fraction_above) above += f;
  result.fraction_above =
      summary.fraction_above.empty() ? 0.0 : above / summary.fraction_above.size();
  result.total_distance = summary.total_distance;
  result.total_energy = summary.total_energy;
  result.handoffs = summary.handoffs;
  result.collisions = collisions;
  double sum = 0.0;
  for (double e : facing_errors) sum += e;
  result.facing_error_mean_deg = facing_errors.empty() ? 0.0 : sum / facing_errors.size() / kRadPerDeg;
  result.facing_error_p95_deg =
      facing_errors.empty() ? 0.0 : Percentile(facing_errors, 0.95) / kRadPerDeg;
  result.frames_rendered = frames_rendered;
  result.wall_time = wall;
  result.realtime_factor = wall > 0 ? summary.duration / wall : 0.0;

  nlohmann::json j;
  j["scenario"] = scenario.source;
  j["policy"] = result.policy;
  j["oracle"] = options.oracle;
  j["seed"] = scenario.parameters.seed;
  j["duration_s"] = summary.duration;
  j["mean_evaluation"] = summary.mean_evaluation;
  nlohmann::json per_target = nlohmann::json::array();
  for (size_t k = 0; k < n_targets; ++k) {
    per_target.push_back({{"id", scenario.targets[k].id},
                          {"mean_evaluation", summary.target_mean[k]},
                          {"time_above_threshold_s", totals.time_above[k]},
                          {"fraction_above_threshold", summary.fraction_above[k]},
                          {"time_unobserved_s", summary.time_unobserved[k]}});
  }
  j["targets"] = per_target;
  nlohmann::json per_robot = nlohmann::json::array();
  for (size_t i = 0; i < n_robots; ++i) {
    per_robot.push_back({{"id", scenario.robots[i].id},
                         {"distance", summary.distance[i]},
                         {"energy", summary.energy[i]},
                         {"frames", state.frames[i]}});
  }
  j["robots"] = per_robot;
  j["handoffs"] = summary.handoffs;
  j["collisions"] = collisions;
  j["total_distance"] = summary.total_distance;
  j["total_energy"] = summary.total_energy;
  j["energy_gini"] = summary.energy_gini;
  j["facing_error_deg"] = {{"mean", result.facing_error_mean_deg},
                           {"p95", result.facing_error_p95_deg},
                           {"samples", facing_errors.size()}};
  j["frames_rendered"] = frames_rendered;
  j["frames_processed"] = frames_processed;
  j["wall_time_s"] = wall;
  j["realtime_factor"] = result.realtime_factor;
  j["step_cost_s"] = {{"render", timing.render},   {"vision", timing.vision},
                      {"tracker", timing.tracker}, {"scheduler", timing.scheduler},
                      {"servo", timing.servo},     {"world", timing.world},
                      {"outputs", timing.output}};
  WriteFileAtomically(options.out + "/summary.json", j.dump(2) + "\n");
  return result;
}

}  // namespace vantage::cli
