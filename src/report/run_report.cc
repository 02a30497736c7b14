#include "vantage/report/run_report.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "vantage/core/error.h"
#include "vantage/core/numbers.h"
#include "vantage/io/output_files.h"
#include "vantage/loop/stages.h"
#include "vantage/placement/placement.h"
#include "vantage/report/plot.h"
#include "vantage/report/progress.h"
#include "vantage/report/simulation_video.h"

namespace vantage::report {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

std::string Join(const std::vector<int>& ids, const char* separator = " ") {
  std::string out;
  for (int id : ids) out += (out.empty() ? "" : separator) + std::to_string(id);
  return out;
}

std::string TimelineHeader(const Scenario& scenario, bool localizing) {
  std::string header = "time_s";
  for (const RobotSpec& r : scenario.robots) {
    const std::string p = "r" + std::to_string(r.id) + "_";
    header += "," + p + "x," + p + "y," + p + "theta," + p + "pan," + p + "targets," + p +
              "e_true," + p + "e_est," + p + "charge_j," + p + "camera_hz";
    if (localizing) {
      header += "," + p + "est_x," + p + "est_y," + p + "est_theta," + p + "cov_xx," + p +
                "cov_xy," + p + "cov_yy," + p + "cov_thth";
    }
  }
  for (const TargetSpec& t : scenario.targets) {
    const std::string p = "t" + std::to_string(t.id) + "_";
    header += "," + p + "x," + p + "y," + p + "phi," + p + "est_x," + p + "est_y," + p +
              "est_phi," + p + "e_true";
  }
  return header;
}

std::string TimelineRow(const loop::StepRecord& r) {
  std::ostringstream row;
  row << FormatNumber(r.time, 8);
  for (size_t i = 0; i < r.world.robots.size(); ++i) {
    const sim::RobotWorldState& robot = r.world.robots[i];
    const Assignment* job = loop::AssignmentOf(r.decision, robot.id);
    const servo::ServoCommand& c = r.command[i];
    row << "," << FormatNumber(robot.base.x, 7) << "," << FormatNumber(robot.base.y, 7) << ","
        << FormatNumber(robot.base.theta, 7) << "," << FormatNumber(robot.pan, 7) << ","
        << (job ? Join(job->target_ids) : "") << ","
        << (job ? FormatNumber(r.robots[i].e_true, 5) : "") << ","
        << (job ? FormatNumber(r.robots[i].e_est, 5) : "") << "," << FormatNumber(robot.charge, 7)
        << "," << FormatNumber(c.camera_on ? c.frame_rate : 0.0, 4);
    if (!r.belief.empty()) {
      const sim::DeadReckoning& b = r.belief[i];
      row << "," << FormatNumber(b.X_WB.x, 7) << "," << FormatNumber(b.X_WB.y, 7) << ","
          << FormatNumber(b.X_WB.theta, 7) << "," << FormatNumber(b.covariance(0, 0), 5) << ","
          << FormatNumber(b.covariance(0, 1), 5) << "," << FormatNumber(b.covariance(1, 1), 5)
          << "," << FormatNumber(b.covariance(2, 2), 5);
    }
  }
  for (size_t k = 0; k < r.truth.targets.size(); ++k) {
    const sim::TargetTruth& tt = r.truth.targets[k];
    if (!tt.present) {  // not in the region: no pose, no estimate, no E
      row << ",,,,,,,";
      continue;
    }
    row << "," << FormatNumber(tt.pose.x, 7) << "," << FormatNumber(tt.pose.y, 7) << ","
        << FormatNumber(tt.pose.theta, 7);
    if (const Pose2* est = loop::EstimateOf(r.estimates, tt.id)) {
      row << "," << FormatNumber(est->x, 7) << "," << FormatNumber(est->y, 7) << ","
          << FormatNumber(est->theta, 7);
    } else {
      row << ",,,";
    }
    row << "," << FormatNumber(r.sample.target_value[k], 5);
  }
  return row.str();
}

std::string EventRow(const loop::LoopEvent& e) {
  return FormatNumber(e.time, 6) + "," + e.kind + "," +
         (e.robot_id > 0 ? std::to_string(e.robot_id) : "") + "," + Join(e.targets) + "," +
         e.detail;
}

std::string RunTitle(const loop::LoopSetup& setup) {
  return PolicyName(setup.config.policy) + std::string(setup.config.oracle ? ", oracle" : "");
}

// Draws and encodes the video's frames on a thread of its own, in order, so that the loop does not
// wait for them: at most kQueued frames wait (each holds its camera images), and a failure is
// rethrown by the next Push, or by Finish.
class VideoWorker {
 public:
  struct Job {
    TopDownScene scene;
    std::vector<std::pair<std::string, cv::Mat>> images;
  };

  explicit VideoWorker(VideoSink sink) : sink_(std::move(sink)), thread_([this] { Run(); }) {}
  ~VideoWorker() { Stop(); }  // the sink, unfinished, discards its temporary
  VideoWorker(const VideoWorker&) = delete;
  VideoWorker& operator=(const VideoWorker&) = delete;

  void Push(Job job) {
    std::unique_lock<std::mutex> lock(mutex_);
    space_.wait(lock, [this] { return queue_.size() < kQueued || failure_; });
    if (failure_) std::rethrow_exception(failure_);
    queue_.push_back(std::move(job));
    work_.notify_one();
  }

  // Writes the frames still queued and closes the video.
  void Finish() {
    Stop();
    if (failure_) std::rethrow_exception(failure_);
    sink_.Finish();
  }

 private:
  static constexpr std::size_t kQueued = 8;

  void Run() {
    for (;;) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        work_.wait(lock, [this] { return stop_ || !queue_.empty(); });
        if (queue_.empty()) return;
        job = std::move(queue_.front());
        queue_.pop_front();
      }
      space_.notify_one();
      try {
        sink_.Write(ComposeVideoFrame(DrawTopDown(job.scene, 720, 480), job.images, 480));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        failure_ = std::current_exception();
        queue_.clear();
        space_.notify_all();
        return;
      }
    }
  }

  void Stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    work_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

  VideoSink sink_;
  std::mutex mutex_;
  std::condition_variable work_, space_;
  std::deque<Job> queue_;
  bool stop_ = false;
  std::exception_ptr failure_;
  std::thread thread_;  // last: starts once the rest is made
};

}  // namespace

struct RunRecorder::Impl {
  loop::LoopSetup setup;
  SimulationOptions options;
  OutputFolder folder;  // first: published after the files below are closed
  CsvWriter timeline;
  CsvWriter events;
  std::unique_ptr<VideoWorker> video;
  int video_every = 1;
  int snapshot_step = -1;
  Clock::time_point start = Clock::now();
  MetricsTotals totals;
  loop::StageCost cost;
  double output_s = 0.0;
  long frames_rendered = 0, frames_processed = 0;
  int collisions = 0;
  int robot_contacts = 0, target_contacts = 0, depletions = 0;
  int last_count = -1, last_count_change = 0, count_changes = 0, count_reversals = 0;
  std::vector<double> facing_errors;
  // Localization, every robot every step: |believed - true| position (m) and heading (rad), and
  // the position's NEES against its covariance.
  std::vector<double> position_errors, heading_errors, position_nees;
  int fixes = 0;
  int sightings_fused = 0;  // wall-tag sightings fused, over every robot
  std::vector<std::vector<Vector2>> robot_paths, believed_paths, target_paths;
  std::vector<Vector2> optimum_path;
  std::vector<std::vector<Vector2>> robot_evaluation, target_evaluation;  // (t, E)
  std::vector<double> handoff_times;
  std::vector<std::pair<int, Pose2>> sampled_targets;  // (id, pose) every 3 s

  Impl(const loop::LoopSetup& s, const SimulationOptions& o)
      : setup(s),
        options(o),
        folder(o.out, "--out", RunFiles()),
        timeline(folder.Path("timeline.csv"), TimelineHeader(s.scenario, loop::Localizing(s))),
        events(folder.Path("events.csv"), "time_s,event,robot,targets,detail") {}

  void Accumulate(const loop::StepRecord& r);
  // A reversal is a change of the camera count against the direction of the change before it.
  void CountCameras(int count) {
    if (last_count >= 0 && count != last_count) {
      const int direction = count > last_count ? 1 : -1;
      if (last_count_change != 0 && direction != last_count_change) ++count_reversals;
      last_count_change = direction;
      ++count_changes;
    }
    last_count = count;
  }
  std::vector<TopDownPath> Paths(bool with_optimum) const;
  void VideoFrame(const loop::StepRecord& r, bool video_step, bool snapshot);
  void WriteMap(const std::string& name) const;
  void WriteEvaluation(const std::string& name) const;
  nlohmann::json Summary(const MetricsSummary& summary, const SimulationResult& result,
                         const loop::LoopState& state) const;
  nlohmann::json LocalizationSummary() const;
};

const std::vector<std::string>& RunFiles() {
  static const std::vector<std::string> kFiles = {
      "timeline.csv",   "events.csv",     "summary.json", "topdown.png",
      "evaluation.png", "simulation.mp4", "snapshot.png"};
  return kFiles;
}

RunRecorder::RunRecorder(const loop::LoopSetup& setup, const SimulationOptions& options) {
  const double rate = setup.scenario.parameters.rate;
  VANTAGE_THROW_UNLESS(
      options.video_fps > 0.0 && options.video_fps <= rate,
      "video frame rate is " << options.video_fps << " Hz, expected in (0, " << rate << "]");
  impl_ = std::make_unique<Impl>(setup, options);
  Impl& m = *impl_;
  if (options.video) {
    m.video = std::make_unique<VideoWorker>(
        VideoSink(m.folder.Path("simulation.mp4"), options.video_fps));
  }
  m.video_every = std::max(1, static_cast<int>(std::lround(rate / options.video_fps)));
  if (options.snapshot >= 0.0)
    m.snapshot_step = static_cast<int>(std::lround(options.snapshot * rate));
  const size_t n_robots = setup.scenario.robots.size(), n_targets = setup.scenario.targets.size();
  m.totals = MakeTotals(static_cast<int>(n_targets), static_cast<int>(n_robots),
                        setup.scenario.parameters.threshold, setup.scenario.parameters.period);
  m.robot_paths.resize(n_robots);
  m.believed_paths.resize(n_robots);
  m.robot_evaluation.resize(n_robots);
  m.target_paths.resize(n_targets);
  m.target_evaluation.resize(n_targets);
}

RunRecorder::~RunRecorder() = default;

bool RunRecorder::WantsImages(int step) const {
  return (impl_->options.video && step % impl_->video_every == 0) || step == impl_->snapshot_step;
}

void RunRecorder::Impl::Accumulate(const loop::StepRecord& r) {
  totals = vantage::Accumulate(totals, r.sample);
  cost.render += r.cost.render;
  cost.vision += r.cost.vision;
  cost.tracker += r.cost.tracker;
  cost.scheduler += r.cost.scheduler;
  cost.servo += r.cost.servo;
  cost.world += r.cost.world;
  frames_rendered += r.frames_rendered;
  frames_processed += r.frames_processed;
  facing_errors.insert(facing_errors.end(), r.facing_errors.begin(), r.facing_errors.end());
  fixes += r.fixed_now ? 1 : 0;
  sightings_fused += r.sightings_fused;
  for (size_t i = 0; i < r.belief.size(); ++i) {
    const Pose2& truth = r.truth.robots[i].base;
    const Vector2 e = r.belief[i].X_WB.position() - truth.position();
    position_errors.push_back(e.norm());
    heading_errors.push_back(std::abs(WrapAngle(r.belief[i].X_WB.theta - truth.theta)));
    const Eigen::Matrix2d P = r.belief[i].covariance.topLeftCorner<2, 2>();
    if (P.determinant() > 1e-18) position_nees.push_back(e.dot(P.inverse() * e));
  }
  for (const loop::LoopEvent& e : r.events) {
    if (e.kind == "blocked" || e.kind == "contact") ++collisions;
    if (e.kind == "contact") ++(e.targets.empty() ? robot_contacts : target_contacts);
    if (e.kind == "depleted") ++depletions;
    if (e.kind == "handoff") handoff_times.push_back(e.time);
  }
  if (r.decided_now) CountCameras(r.decision.camera_count);
  const double dt = setup.dt;
  // The single-camera optimum of the targets present at each decision, for the top-down figure.
  std::vector<Pose2> poses;
  for (const sim::TargetTruth& tt : r.truth_before.targets) {
    if (tt.present && IsFree(setup.scenario.region, tt.pose.position())) poses.push_back(tt.pose);
  }
  if (options.plots && r.time_before >= r.schedule_time - 1e-9 &&
      r.time_before < r.schedule_time + 0.5 * dt && !poses.empty()) {
    const PlacementOptions po = setup.scheduler.placement;
    optimum_path.push_back(
        OptimalPlacement(poses, setup.scheduler.evaluation, setup.scenario.region, po).p_WC);
  }
  for (size_t i = 0; i < r.world.robots.size(); ++i) {
    robot_paths[i].push_back(r.world.robots[i].base.position());
    if (!r.belief.empty()) believed_paths[i].push_back(r.belief[i].X_WB.position());
    if (r.robots[i].assigned) robot_evaluation[i].emplace_back(r.time, r.robots[i].e_true);
  }
  const int every =
      static_cast<int>(std::max(1.0, std::round(setup.scenario.parameters.rate * 3.0)));
  for (size_t k = 0; k < r.truth.targets.size(); ++k) {
    const sim::TargetTruth& tt = r.truth.targets[k];
    if (!tt.present) continue;
    target_paths[k].push_back(tt.pose.position());
    target_evaluation[k].emplace_back(r.time, r.sample.target_value[k]);
    if (r.step % every == 0) sampled_targets.emplace_back(tt.id, tt.pose);
  }
}

std::vector<TopDownPath> RunRecorder::Impl::Paths(bool with_optimum) const {
  std::vector<TopDownPath> paths;
  for (const auto& path : robot_paths) paths.push_back({TopDownPath::Kind::kRobot, path});
  for (const auto& path : believed_paths) {
    if (!path.empty()) paths.push_back({TopDownPath::Kind::kBelief, path});
  }
  for (const auto& path : target_paths) paths.push_back({TopDownPath::Kind::kTarget, path});
  if (with_optimum) paths.push_back({TopDownPath::Kind::kOptimum, optimum_path});
  return paths;
}

namespace {

// The scenario's localization landmarks, for the top-down views.
std::vector<TopDownLandmark> Landmarks(const Scenario& scenario) {
  std::vector<TopDownLandmark> out;
  if (!scenario.localization.enabled) return out;
  for (const BeaconSpec& b : scenario.localization.beacons) {
    out.push_back({TopDownLandmark::Kind::kRangeBeacon, b.p_WU, 0.0});
  }
  for (const WallTagSpec& t : scenario.localization.wall_tags) {
    out.push_back({TopDownLandmark::Kind::kWallTag, t.p_W, t.facing});
  }
  return out;
}

}  // namespace

void RunRecorder::Impl::VideoFrame(const loop::StepRecord& r, bool video_step, bool snapshot) {
  TopDownScene scene;
  scene.region = setup.scenario.region;
  scene.landmarks = Landmarks(setup.scenario);
  scene.time = r.time;
  scene.title = std::filesystem::path(setup.scenario.source).filename().string() + ", " +
                PolicyName(setup.config.policy) + (setup.config.oracle ? ", oracle" : ", vision");
  std::vector<std::pair<std::string, cv::Mat>> images;
  for (size_t i = 0; i < r.world.robots.size(); ++i) {
    const sim::RobotWorldState& robot = r.world.robots[i];
    const Assignment* job = loop::AssignmentOf(r.decision, robot.id);
    TopDownRobot drawn{
        robot.id,  robot.base.position(), WrapAngle(robot.base.theta + robot.pan),
        setup.fov, job != nullptr,        job ? job->target_ids : std::vector<int>{}};
    scene.robots.push_back(drawn);
    if (job && !r.frames[i].image.empty()) {
      images.emplace_back("R" + std::to_string(robot.id) + " -> T" + Join(job->target_ids, " T"),
                          r.frames[i].image);
    }
  }
  for (const sim::TargetTruth& tt : r.truth.targets) {
    if (!tt.present) continue;
    TopDownTarget drawn{tt.id, tt.pose, std::nullopt};
    if (const Pose2* est = loop::EstimateOf(r.estimates, tt.id)) drawn.estimate = *est;
    scene.targets.push_back(drawn);
  }
  scene.paths = Paths(/*with_optimum=*/false);
  if (snapshot) {
    WriteImageAtomically(folder.Path("snapshot.png"),
                         ComposeVideoFrame(DrawTopDown(scene, 720, 480), images, 480));
  }
  if (video_step) video->Push({std::move(scene), std::move(images)});
}

void RunRecorder::Record(const loop::StepRecord& record) {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  for (const loop::LoopEvent& e : record.events) m.events.Row(EventRow(e));
  m.Accumulate(record);
  m.timeline.Row(TimelineRow(record));
  const bool video_step = m.options.video && record.step % m.video_every == 0;
  const bool snapshot = record.step == m.snapshot_step;
  if (video_step || snapshot) m.VideoFrame(record, video_step, snapshot);
  m.output_s += Seconds(Clock::now() - t0);
}

void RunRecorder::Impl::WriteMap(const std::string& name) const {
  const Scenario& scenario = setup.scenario;
  MapFigure map;
  map.scene.region = scenario.region;
  map.scene.landmarks = Landmarks(scenario);
  map.scene.title = name + ", " + RunTitle(setup) + ": targets every 3 s";
  // Wide regions get a short page, so the map fills it.
  const Box2 box = BoundingBox(scenario.region.boundary);
  map.height_px =
      static_cast<int>(std::clamp(1000.0 * box.height() / box.width() + 260.0, 420.0, 900.0));
  for (const auto& [id, p] : sampled_targets) map.scene.targets.push_back({id, p, std::nullopt});
  for (const RobotSpec& robot : scenario.robots) {
    map.scene.robots.push_back({robot.id, robot.start.position(), 0.0, 0.0, false, {}});
  }
  map.scene.paths = Paths(/*with_optimum=*/true);
  WriteMapPng(map, folder.Path("topdown.png"));
}

void RunRecorder::Impl::WriteEvaluation(const std::string& name) const {
  const Scenario& scenario = setup.scenario;
  LineFigure figure;
  figure.title = name + ": evaluation over time (" + PolicyName(setup.config.policy) +
                 (setup.config.oracle ? ", oracle)" : ", from images)");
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
  for (size_t i = 0; i < scenario.robots.size(); ++i) {
    if (robot_evaluation[i].empty()) continue;
    PlotSeries s;
    s.label = "camera " + std::to_string(scenario.robots[i].id);
    s.colour = static_cast<int>(i);
    s.points = robot_evaluation[i];  // gaps (released periods) split the line
    cameras.series.push_back(s);
  }
  LinePanel targets_panel = cameras;
  targets_panel.title = "each target's evaluation by its best camera";
  targets_panel.series.clear();
  targets_panel.vertical_marks.clear();
  for (size_t k = 0; k < scenario.targets.size(); ++k) {
    PlotSeries s;
    s.label = "object " + std::to_string(scenario.targets[k].id);
    s.colour = static_cast<int>(k);
    s.points = target_evaluation[k];
    targets_panel.series.push_back(s);
  }
  figure.panels = {cameras, targets_panel};
  WriteLineFigurePng(figure, folder.Path("evaluation.png"));
}

nlohmann::json RunRecorder::Impl::LocalizationSummary() const {
  const auto mean = [](const std::vector<double>& v) {
    double sum = 0.0;
    for (double x : v) sum += x;
    return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
  };
  const auto most = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  };
  return {{"position_error_m",
           {{"mean", mean(position_errors)},
            {"p95", position_errors.empty() ? 0.0 : Percentile(position_errors, 0.95)},
            {"max", most(position_errors)}}},
          {"heading_error_rad", {{"mean", mean(heading_errors)}, {"max", most(heading_errors)}}},
          {"position_nees_mean", mean(position_nees)},
          {"fixes", fixes},
          {"wall_tag_fixes", sightings_fused},
          {"wall_tags", setup.scenario.localization.wall_tags.size()},
          {"beacons", setup.scenario.localization.beacons.size()},
          {"beacon_robots", setup.scenario.localization.beacon_robots.size()}};
}

nlohmann::json RunRecorder::Impl::Summary(const MetricsSummary& summary,
                                          const SimulationResult& result,
                                          const loop::LoopState& state) const {
  const Scenario& scenario = setup.scenario;
  nlohmann::json j;
  j["scenario"] = scenario.source;
  j["policy"] = result.policy;
  j["oracle"] = result.oracle;
  j["seed"] = scenario.parameters.seed;
  j["interrupted"] = result.interrupted;
  j["duration_s"] = summary.duration;
  j["mean_evaluation"] = summary.mean_evaluation;
  nlohmann::json per_target = nlohmann::json::array();
  for (size_t k = 0; k < scenario.targets.size(); ++k) {
    const double delay = summary.first_observation_delay[k];
    per_target.push_back({{"id", scenario.targets[k].id},
                          {"mean_evaluation", summary.target_mean[k]},
                          {"time_present_s", summary.time_present[k]},
                          {"time_above_threshold_s", totals.time_above[k]},
                          {"fraction_above_threshold", summary.fraction_above[k]},
                          {"time_unobserved_s", summary.time_unobserved[k]},
                          {"longest_gap_s", summary.longest_gap[k]},
                          {"longest_handoff_gap_s", summary.longest_handoff_gap[k]},
                          {"first_observation_delay_s",
                           std::isnan(delay) ? nlohmann::json() : nlohmann::json(delay)}});
  }
  j["targets"] = per_target;
  nlohmann::json per_robot = nlohmann::json::array();
  for (size_t i = 0; i < scenario.robots.size(); ++i) {
    per_robot.push_back({{"id", scenario.robots[i].id},
                         {"distance", summary.distance[i]},
                         {"energy", summary.energy[i]},
                         {"frames", state.frames[i]}});
  }
  j["robots"] = per_robot;
  j["handoffs"] = summary.handoffs;
  j["broken_handoffs"] = summary.broken_handoffs;
  j["collisions"] = collisions;
  j["contacts"] = {{"robots", robot_contacts}, {"targets", target_contacts}};
  j["depleted"] = depletions;
  j["camera_count_changes"] = count_changes;
  j["camera_count_reversals"] = count_reversals;
  j["total_distance"] = summary.total_distance;
  j["total_energy"] = summary.total_energy;
  j["energy_gini"] = summary.energy_gini;
  if (loop::Localizing(setup)) {
    j["localization"] = LocalizationSummary();
    const double perfect = result.mean_evaluation_perfect_localization;
    if (!std::isnan(perfect)) {
      j["localization"]["mean_evaluation_perfect_localization"] = perfect;
      j["localization"]["mean_evaluation_cost"] = perfect - summary.mean_evaluation;
    }
  }
  j["facing_error_deg"] = {{"mean", result.facing_error_mean_deg},
                           {"p95", result.facing_error_p95_deg},
                           {"samples", facing_errors.size()}};
  j["frames_rendered"] = frames_rendered;
  j["frames_processed"] = frames_processed;
  j["wall_time_s"] = result.wall_time;
  j["realtime_factor"] = result.realtime_factor;
  // With several threads, render and vision are the threads' summed time, up to threads x wall.
  j["threads"] = setup.config.threads;
  j["step_cost_s"] = {{"render", cost.render},   {"vision", cost.vision},
                      {"tracker", cost.tracker}, {"scheduler", cost.scheduler},
                      {"servo", cost.servo},     {"world", cost.world},
                      {"outputs", output_s}};
  return j;
}

namespace {

// summary.json's `team`: the processes that reported their traffic and, per topic, the samples
// written and taken, the rates over the run's wall time and the delivery times' quantiles.
nlohmann::json TrafficSummary(const std::vector<NodeTraffic>& traffic, double wall_s) {
  nlohmann::json j;
  nlohmann::json nodes = nlohmann::json::array();
  std::vector<TopicTraffic> all;
  for (const NodeTraffic& n : traffic) {
    nodes.push_back(n.node);
    all.insert(all.end(), n.topics.begin(), n.topics.end());
  }
  j["nodes_reporting"] = nodes;
  const auto ms = [](double s) {
    return std::isnan(s) ? nlohmann::json() : nlohmann::json(1e3 * s);
  };
  nlohmann::json topics = nlohmann::json::object();
  for (const TopicTraffic& t : MergeTopics(all)) {
    topics[t.topic] = {{"written", t.written},
                       {"received", t.received},
                       {"late", t.late},
                       {"missing", t.missing},
                       {"written_per_s", wall_s > 0.0 ? t.written / wall_s : 0.0},
                       {"received_per_s", wall_s > 0.0 ? t.received / wall_s : 0.0},
                       {"latency_ms",
                        {{"p50", ms(t.latency.Quantile(0.5))},
                         {"p99", ms(t.latency.Quantile(0.99))},
                         {"max", ms(t.latency.count() > 0 ? t.latency.max() : std::nan(""))}}}};
  }
  j["topics"] = topics;
  return j;
}

}  // namespace

SimulationResult RunRecorder::Finish(const loop::LoopState& state, bool interrupted,
                                     double perfect_localization_mean_evaluation,
                                     const std::vector<NodeTraffic>& traffic) {
  Impl& m = *impl_;
  if (m.video) m.video->Finish();
  const Scenario& scenario = m.setup.scenario;
  const MetricsSummary summary = Summarize(m.totals);
  const std::string name = std::filesystem::path(scenario.source).stem().string();
  if (m.options.plots) {
    m.WriteMap(name);
    m.WriteEvaluation(name);
  }
  const double wall = Seconds(Clock::now() - m.start);
  SimulationResult result;
  result.scenario = scenario.source;
  result.policy = PolicyName(m.setup.config.policy);
  result.oracle = m.setup.config.oracle;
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
  result.collisions = m.collisions;
  result.contacts = m.robot_contacts + m.target_contacts;
  result.camera_count_reversals = m.count_reversals;
  for (double gap : summary.longest_gap) result.longest_gap = std::max(result.longest_gap, gap);
  for (double gap : summary.longest_handoff_gap) {
    result.longest_handoff_gap = std::max(result.longest_handoff_gap, gap);
  }
  result.broken_handoffs = summary.broken_handoffs;
  result.energy_gini = summary.energy_gini;
  double delays = 0.0;
  int observed = 0;
  for (size_t k = 0; k < summary.first_observation_delay.size(); ++k) {
    const double delay = summary.first_observation_delay[k];
    if (!std::isnan(delay)) {
      delays += delay;
      ++observed;
    } else if (summary.time_present[k] > 0.0) {
      ++result.never_observed;
    }
  }
  result.first_observation_delay = observed > 0 ? delays / observed : 0.0;
  double sum = 0.0;
  for (double e : m.facing_errors) sum += e;
  const bool none = m.facing_errors.empty();
  result.facing_error_mean_deg = none ? 0.0 : sum / m.facing_errors.size() / kRadPerDeg;
  result.facing_error_p95_deg = none ? 0.0 : Percentile(m.facing_errors, 0.95) / kRadPerDeg;
  result.frames_rendered = m.frames_rendered;
  result.wall_time = wall;
  result.realtime_factor = wall > 0 ? summary.duration / wall : 0.0;
  result.interrupted = interrupted;
  result.mean_evaluation_perfect_localization = perfect_localization_mean_evaluation;
  nlohmann::json j = m.Summary(summary, result, state);
  if (!traffic.empty()) j["team"] = TrafficSummary(traffic, wall);
  WriteFileAtomically(m.folder.Path("summary.json"), j.dump(2) + "\n");
  m.folder.Publish();
  return result;
}

namespace {

// The mean evaluation of `setup`'s run with every robot knowing its pose, writing nothing; NaN
// when `stop` ended it first.
double PerfectLocalizationMeanEvaluation(loop::LoopSetup setup, std::function<bool()> stop) {
  setup.config.perfect_localization = true;
  loop::Perception perception(setup, !setup.config.oracle);
  loop::LoopState state = loop::StartLoop(setup);
  const Scenario& scenario = setup.scenario;
  MetricsTotals totals = MakeTotals(static_cast<int>(scenario.targets.size()),
                                    static_cast<int>(scenario.robots.size()),
                                    scenario.parameters.threshold, scenario.parameters.period);
  while (!loop::Finished(setup, state)) {
    if (stop && stop()) return std::nan("");
    loop::StepResult step = loop::Step(setup, perception, state, {});
    totals = vantage::Accumulate(totals, step.record.sample);
    state = std::move(step.next);
  }
  return Summarize(totals).mean_evaluation;
}

}  // namespace

SimulationResult Simulate(const Scenario& scenario, const SimulationOptions& options) {
  const loop::LoopSetup setup =
      loop::MakeLoopSetup(scenario, options.loop, options.duration, options.seed);
  RunRecorder recorder(setup, options);
  // The comparison run goes beside this one; an exception there surfaces at the end. Should
  // this run end by an exception, the comparison is abandoned rather than waited for.
  std::atomic<bool> abandon{false};
  std::future<double> perfect;
  struct Abandon {
    std::atomic<bool>& flag;
    ~Abandon() { flag = true; }
  } abandon_on_exit{abandon};
  if (options.localization_cost && loop::Localizing(setup)) {
    const std::function<bool()> stop = options.stop;
    perfect = std::async(std::launch::async, PerfectLocalizationMeanEvaluation, setup,
                         [stop, &abandon] { return abandon || (stop && stop()); });
  }
  const bool render = !setup.config.oracle || options.video || options.snapshot >= 0.0;
  loop::Perception perception(setup, render);
  loop::LoopState state = loop::StartLoop(setup);
  Progress progress("simulate", setup.steps, options.progress);
  bool interrupted = false;
  while (!loop::Finished(setup, state)) {
    if (options.stop && options.stop()) {
      interrupted = true;
      break;
    }
    loop::StepRequest request;
    request.keep_images = recorder.WantsImages(state.step);
    loop::StepResult step = loop::Step(setup, perception, state, request);
    recorder.Record(step.record);
    state = std::move(step.next);
    char note[64];
    std::snprintf(note, sizeof(note), "t = %.1f s", state.world.time);
    progress.Update(state.step, note);
  }
  progress.Finish();
  const double perfect_mean_evaluation =
      perfect.valid() && !interrupted ? perfect.get() : std::nan("");
  return recorder.Finish(state, interrupted, perfect_mean_evaluation);
}

}  // namespace vantage::report
