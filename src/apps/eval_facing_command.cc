#include "eval_facing_command.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "eval_facing_compare.h"
#include "vantage/core/error.h"
#include "vantage/core/frames.h"
#include "vantage/core/numbers.h"
#include "vantage/core/random.h"
#include "vantage/model/body_frames.h"
#include "vantage/model/tag_bundle.h"
#include "vantage/report/plot.h"
#include "vantage/sim/render_scene.h"
#include "vantage/sim/renderer.h"
#include "vantage/vision/observe.h"
#include "vantage/vision/target_pose.h"
#include "vantage/vision/tracker.h"

namespace vantage::cli {
namespace {

// The target stands at the origin facing this way (rad): off the axes, so tag edges are not
// aligned with the pixel grid in any view.
constexpr double kTargetFacing = 0.3;
constexpr double kTagHeight = 1.2;   // tag centres above the floor (m); cameras at this height
constexpr double kFrameRate = 30.0;  // frames per second of a cell's sequence (Hz)
// Per-frame camera jitter: position (m, uniform per axis) and aim (rad, uniform), so the frames
// of a cell are not the same image with different noise.
constexpr double kPositionJitter = 0.02;
constexpr double kAimJitter = 1.5 * kRadPerDeg;
// The tracked error is taken over frames after this many (the filter's warm-up).
constexpr int kWarmUpFrames = 5;
// Two hypotheses closer than this in facing are not an ambiguity worth counting a flip on.
constexpr double kFlipGap = 1.0 * kRadPerDeg;
// The accuracy goal, checked on the reference condition.
constexpr double kGoalRmsDeg = 1.0;
constexpr double kGoalMaxAngleDeg = 75.0;
constexpr double kGoalMaxDistance = 3.0;

struct EvalFlags {
  std::string out = "out/eval-facing";
  std::string distances = "0.5,1,1.5,2,3,4,5,6";
  std::string angles = "-85,-75,-60,-45,-30,-15,-5,0,5,15,30,45,60,75,85";
  std::string noises = "2,6";
  std::string resolutions = "640x480,1280x960";
  std::string bodies = "single,bundle";
  int frames = 12;
  int threads = 2;
  double tag_size = 0.2;
  std::uint64_t seed = 1;
  bool quick = false;
  // The independent check (eval_facing_compare.h): osmesa alone runs the tracked sweep above.
  std::string renderer = "osmesa";
  std::string sampling = "both";
  std::string family = "tag36h11";
  double tilt = 10.0;
  int area_samples = 8;
};

struct Resolution {
  int width = 640;
  int height = 480;
};

// One cell of the sweep.
struct Cell {
  std::string body;  // "single" or "bundle"
  Resolution resolution;
  double noise = 0.0;     // grey levels
  double distance = 0.0;  // camera to front tag centre (m)
  double angle = 0.0;     // relative facing angle (rad): the camera's bearing from the facing
  bool reference = false;
  size_t index = 0;
};

struct CellResult {
  Cell cell;
  int frames = 0;
  int detected = 0;
  std::vector<double> single_errors;   // |facing error| of the best hypothesis (rad)
  std::vector<double> tracked_errors;  // |facing error| of the track after warm-up (rad)
  int single_wrong = 0;                // frames where the best-fitting hypothesis was the wrong one
  int flips = 0;                       // tracked frames nearer the wrong hypothesis than the truth
  int ambiguous = 0;                   // frames with two hypotheses over kFlipGap apart
};

std::vector<Resolution> ParseResolutions(const std::string& text) {
  std::vector<Resolution> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    Resolution r;
    char x = 0;
    std::istringstream parse(item);
    const bool ok =
        static_cast<bool>(parse >> r.width >> x >> r.height) && x == 'x' && parse.peek() == EOF;
    VANTAGE_THROW_UNLESS(
        ok && r.width >= 64 && r.height >= 48 && r.width <= 8192 && r.height <= 8192,
        "--resolutions '" << text << "': '" << item
                          << "' is not WIDTHxHEIGHT in 64x48 .. 8192x8192");
    out.push_back(r);
  }
  VANTAGE_THROW_UNLESS(!out.empty(), "--resolutions is empty");
  return out;
}

// The intrinsics of a resolution: the field of view of 640x480 at fx = 600, scaled.
CameraIntrinsics IntrinsicsOf(const Resolution& r) {
  CameraIntrinsics k;
  k.width = r.width;
  k.height = r.height;
  k.fx = k.fy = 600.0 * r.width / 640.0;
  k.cx = 0.5 * (r.width - 1);
  k.cy = 0.5 * (r.height - 1);
  return k;
}

// A 0.3 m x 0.5 m x 1.7 m box with a front tag, and for the bundle also tags on both sides.
TargetBody BodyOf(const std::string& body, double tag_size) {
  TargetBody b;
  b.length = 0.3;
  b.width = 0.5;
  b.height = 1.7;
  b.tags.push_back(TagSpec{0, Face::kFront, tag_size, kTagHeight});
  if (body == "bundle") {
    b.tags.push_back(TagSpec{1, Face::kLeft, tag_size, kTagHeight});
    b.tags.push_back(TagSpec{2, Face::kRight, tag_size, kTagHeight});
  }
  return b;
}

double Rms(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s / v.size());
}

double Max(const std::vector<double>& v) {
  return v.empty() ? NAN : *std::max_element(v.begin(), v.end());
}

// Each worker thread owns its renderers (one per resolution) and its detector.
struct Worker {
  std::map<std::pair<int, int>, std::unique_ptr<sim::Renderer>> renderers;
  vision::TagDetector detector;

  sim::Renderer& RendererFor(const CameraIntrinsics& k) {
    auto& r = renderers[{k.width, k.height}];
    if (!r) r = std::make_unique<sim::Renderer>(k);
    return *r;
  }
};

CellResult RunCell(const Cell& cell, const EvalFlags& flags, Worker& worker) {
  CellResult result;
  result.cell = cell;
  const CameraIntrinsics k = IntrinsicsOf(cell.resolution);
  CameraModel camera;
  camera.intrinsics = k;
  sim::RenderScene scene;
  scene.region = MakeBoxRegion(-30.0, -30.0, 30.0, 30.0);
  scene.wall_height = 2.5;
  TargetSpec target;
  target.id = 1;
  target.body = BodyOf(cell.body, flags.tag_size);
  const Eigen::Isometry3d X_WG = TargetPose(Pose2{0.0, 0.0, kTargetFacing});
  scene.targets.push_back(sim::RenderTarget{1, X_WG, target.body});
  const std::vector<TagBundle> bundles = {BundleFromTarget(target)};
  const Eigen::Vector3d p_WT =
      X_WG * TagPoseInTarget(target.body, target.body.tags[0]).translation();

  std::uint64_t rng = Mix64(flags.seed * 0x9E3779B97F4A7C15ull + cell.index);
  vision::TrackerState tracker;
  const vision::TrackerConfig tracker_config;
  for (int f = 0; f < flags.frames; ++f) {
    const double bearing = kTargetFacing + cell.angle;
    Vector2 p_WC = p_WT.head<2>() + cell.distance * UnitVector(bearing);
    // Braces: the two draws in this order whichever the compiler.
    p_WC += kPositionJitter * Vector2{2.0 * NextUniform(rng) - 1.0, 2.0 * NextUniform(rng) - 1.0};
    const Vector2 to_tag = p_WT.head<2>() - p_WC;
    const double aim =
        std::atan2(to_tag.y(), to_tag.x()) + kAimJitter * (2.0 * NextUniform(rng) - 1.0);
    const Eigen::Isometry3d X_WC = CameraPose(Pose2{p_WC.x(), p_WC.y(), aim}, 0.0, kTagHeight);
    cv::Mat image = worker.RendererFor(k).Render(scene, X_WC);
    Degradations noise;
    noise.noise_sigma = cell.noise;
    if (cell.noise > 0.0) {
      image = sim::Degrade(image, noise, Eigen::Vector2d::Zero(),
                           static_cast<std::uint32_t>(NextUniform(rng) * 4294967295.0));
    }
    ++result.frames;
    const vision::FrameObservation seen =
        vision::ObserveFrame(worker.detector, image, bundles, 0.0, camera);
    if (seen.targets.empty()) continue;
    const vision::TargetObservation obs = vision::UprightHypotheses(seen.targets.front(), X_WC);
    if (obs.hypotheses.empty()) continue;
    ++result.detected;
    std::vector<double> facings;
    for (const auto& h : obs.hypotheses) facings.push_back(vision::FacingFromTarget(X_WC, h.X_CG));
    const auto error_of = [](double phi) { return std::abs(WrapAngle(phi - kTargetFacing)); };
    result.single_errors.push_back(error_of(facings[0]));
    const double time = f / kFrameRate;
    const auto update = vision::UpdateTracker(
        tracker, {vision::MeasurementFromObservation(obs, X_WC, time, 0)}, tracker_config);
    tracker = update.state;
    const double tracked = vision::TrackedTargets(tracker, time, tracker_config).front().pose.theta;
    if (f >= kWarmUpFrames) result.tracked_errors.push_back(error_of(tracked));
    if (facings.size() >= 2 && std::abs(WrapAngle(facings[0] - facings[1])) > kFlipGap) {
      ++result.ambiguous;
      const size_t right = error_of(facings[0]) <= error_of(facings[1]) ? 0 : 1;
      const size_t wrong = 1 - right;
      if (right != 0) ++result.single_wrong;
      // A flip: the track sits nearer the wrong solution than the truth (it followed it).
      if (std::abs(WrapAngle(tracked - facings[wrong])) < error_of(tracked)) {
        ++result.flips;
      }
    }
  }
  return result;
}

std::string CellRow(const CellResult& r) {
  const auto deg = [](double rad) { return FormatNumber(rad / kRadPerDeg, 4); };
  std::vector<double> single_deg = r.single_errors;
  std::ostringstream row;
  const Cell& c = r.cell;
  row << c.body << "," << c.resolution.width << "," << c.resolution.height << ","
      << FormatNumber(600.0 * c.resolution.width / 640.0) << "," << FormatNumber(c.noise) << ","
      << FormatNumber(c.distance) << "," << FormatNumber(c.angle / kRadPerDeg) << ","
      << (c.reference ? 1 : 0) << "," << r.frames << "," << r.detected << ","
      << FormatNumber(r.frames ? static_cast<double>(r.detected) / r.frames : 0.0, 4) << ","
      << deg(Percentile(r.single_errors, 0.5)) << "," << deg(Percentile(r.single_errors, 0.95))
      << "," << deg(Max(r.single_errors)) << "," << deg(Rms(r.single_errors)) << ","
      << deg(Rms(r.tracked_errors)) << "," << deg(Max(r.tracked_errors)) << "," << r.ambiguous
      << "," << r.single_wrong << "," << r.flips;
  return row.str();
}

constexpr const char* kCellHeader =
    "body,width_px,height_px,fx_px,noise_sigma,distance_m,angle_deg,reference,frames,detected,"
    "detection_rate,single_median_deg,single_p95_deg,single_max_deg,single_rms_deg,"
    "tracked_rms_deg,tracked_max_deg,ambiguous_frames,single_wrong_choices,tracked_flips";

void WritePlot(const std::vector<CellResult>& results, const std::vector<std::string>& bodies,
               const std::vector<double>& distances, const std::string& path) {
  LineFigure figure;
  figure.title = "Facing error from rendered images (reference condition)";
  figure.columns = static_cast<int>(bodies.size());
  figure.width_px = 600 * figure.columns;
  figure.height_px = 900;
  for (const bool tracked : {false, true}) {
    for (const std::string& body : bodies) {
      LinePanel panel;
      panel.title = (body == "single" ? std::string("one front tag") : "bundle: front + sides") +
                    (tracked ? ", tracked" : ", single frame");
      panel.x_label = "relative facing angle [deg]";
      panel.y_label = tracked ? "tracked RMS error [deg]" : "single-frame RMS error [deg]";
      panel.log_y = true;
      panel.y_range = std::pair{0.01, 30.0};
      panel.x_range = std::pair{-90.0, 90.0};
      panel.horizontal_lines.push_back({kGoalRmsDeg, "goal 1 deg"});
      int colour = 0;
      for (double d : distances) {
        PlotSeries series;
        char label[32];
        std::snprintf(label, sizeof(label), "%.1f m", d);
        series.label = label;
        series.colour = colour++;
        series.markers = true;
        for (const CellResult& r : results) {
          if (!r.cell.reference || r.cell.body != body || r.cell.distance != d) continue;
          const double rms = tracked ? Rms(r.tracked_errors) : Rms(r.single_errors);
          if (std::isfinite(rms)) {
            series.points.emplace_back(r.cell.angle / kRadPerDeg, std::max(rms / kRadPerDeg, 0.01));
          }
        }
        std::sort(series.points.begin(), series.points.end(),
                  [](const Vector2& a, const Vector2& b) { return a.x() < b.x(); });
        panel.series.push_back(series);
      }
      figure.panels.push_back(panel);
    }
  }
  WriteLineFigurePng(figure, path);
}

// --quick: the small sweep, keeping --noise when it was given and at most 10 frames.
EvalFlags WithQuickSweep(EvalFlags flags) {
  if (!flags.quick) return flags;
  flags.distances = "1,3";
  flags.angles = "-60,0,60";
  flags.noises = flags.noises == EvalFlags{}.noises ? "2" : flags.noises;
  flags.resolutions = "640x480";
  flags.frames = std::min(flags.frames, 10);
  return flags;
}

// The sweep's axes as the flags give them (angles in deg); the first noise and resolution are
// the reference condition.
struct Sweep {
  std::vector<double> distances;  // m
  std::vector<double> angles;     // deg
  std::vector<double> noises;     // grey levels
  std::vector<Resolution> resolutions;
  std::vector<std::string> bodies;  // "single", "bundle"
};

std::vector<std::string> ParseBodies(const std::string& text) {
  std::vector<std::string> bodies;
  std::stringstream in(text);
  std::string b;
  while (std::getline(in, b, ',')) {
    VANTAGE_THROW_UNLESS(b == "single" || b == "bundle",
                         "--bodies '" << text << "': '" << b << "' is not one of single, bundle");
    bodies.push_back(b);
  }
  VANTAGE_THROW_UNLESS(!bodies.empty(), "--bodies is empty");
  return bodies;
}

// Parses the sweep and checks it and the other flags.
Sweep ParseSweep(const EvalFlags& flags) {
  Sweep sweep;
  sweep.distances = ParseNumberList(flags.distances, 0, "--distances");
  sweep.angles = ParseNumberList(flags.angles, 0, "--angles");
  sweep.noises = ParseNumberList(flags.noises, 0, "--noise");
  sweep.resolutions = ParseResolutions(flags.resolutions);
  sweep.bodies = ParseBodies(flags.bodies);
  for (double d : sweep.distances) {
    VANTAGE_THROW_UNLESS(d >= 0.3 && d <= 50.0,
                         "--distances: " << d << " m is outside 0.3 .. 50 m");
  }
  for (double a : sweep.angles) {
    VANTAGE_THROW_UNLESS(std::abs(a) < 90.0, "--angles: " << a << " deg is not in (-90, 90)");
  }
  for (double n : sweep.noises) {
    VANTAGE_THROW_UNLESS(n >= 0.0 && n <= 100.0, "--noise: " << n << " is outside 0 .. 100");
  }
  VANTAGE_THROW_UNLESS(flags.frames >= 1 && flags.frames <= 10000,
                       "--frames is " << flags.frames << ", expected 1 .. 10000");
  VANTAGE_THROW_UNLESS(flags.threads >= 1 && flags.threads <= 64,
                       "--threads is " << flags.threads << ", expected 1 .. 64");
  VANTAGE_THROW_UNLESS(
      std::isfinite(flags.tag_size) && flags.tag_size > 0.0 && flags.tag_size <= 0.3 * 0.8,
      "--tag-size is " << flags.tag_size << " m, expected > 0 and <= 0.24 m (the 0.3 m side face)");
  return sweep;
}

// Every cell of the sweep, numbered in order: body, resolution, noise, distance, angle.
std::vector<Cell> MakeCells(const Sweep& sweep) {
  std::vector<Cell> cells;
  for (const std::string& body : sweep.bodies) {
    for (size_t r = 0; r < sweep.resolutions.size(); ++r) {
      for (size_t n = 0; n < sweep.noises.size(); ++n) {
        for (double d : sweep.distances) {
          for (double a : sweep.angles) {
            Cell c;
            c.body = body;
            c.resolution = sweep.resolutions[r];
            c.noise = sweep.noises[n];
            c.distance = d;
            c.angle = a * kRadPerDeg;
            c.reference = r == 0 && n == 0;
            c.index = cells.size();
            cells.push_back(c);
          }
        }
      }
    }
  }
  return cells;
}

// The sweep's results, in cell order (a cell not run for an interrupt has no frames), and its
// wall time (s) including facing_cells.csv.
struct SweepResults {
  std::vector<CellResult> results;
  long cells_done = 0;
  double wall_time = 0.0;
};

// Runs the cells on --threads workers, writing each cell's row of facing_cells.csv as it
// finishes (so in completion order); after SIGINT or SIGTERM no new cell starts.
SweepResults RunCells(const std::vector<Cell>& cells, const EvalFlags& flags,
                      const std::string& csv_path) {
  const auto start = std::chrono::steady_clock::now();
  CsvWriter csv(csv_path, kCellHeader);
  SweepResults sweep;
  std::vector<CellResult>& results = sweep.results;
  results.resize(cells.size());
  for (size_t i = 0; i < cells.size(); ++i) results[i].cell = cells[i];
  std::atomic<size_t> next{0};
  std::atomic<long> done{0};
  std::mutex output;
  Progress progress("eval-facing", static_cast<long>(cells.size()));
  std::string failure;
  const auto work = [&] {
    try {
      Worker worker;
      for (size_t i = next++; i < cells.size() && InterruptSignal() == 0; i = next++) {
        results[i] = RunCell(cells[i], flags, worker);
        std::lock_guard<std::mutex> lock(output);
        csv.Row(CellRow(results[i]));
        progress.Update(++done);
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(output);
      if (failure.empty()) failure = e.what();
      next = cells.size();
    }
  };
  const int threads = std::min<int>(flags.threads, static_cast<int>(cells.size()));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  progress.Finish();
  VANTAGE_THROW_UNLESS(failure.empty(), "eval-facing: " << failure);
  sweep.cells_done = done;
  sweep.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sweep;
}

// Per body, the reference condition's tracked RMS (deg) by distance and angle.
void PrintTable(const std::vector<CellResult>& results, const Sweep& sweep) {
  for (const std::string& body : sweep.bodies) {
    std::printf("%-7s  d\\angle", body.c_str());
    for (double a : sweep.angles) std::printf(" %6.0f", a);
    std::printf("\n");
    for (double d : sweep.distances) {
      std::printf("         %5.1f m", d);
      for (const CellResult& r : results) {
        if (!r.cell.reference || r.cell.body != body || r.cell.distance != d) continue;
        const double rms = Rms(r.tracked_errors) / kRadPerDeg;
        if (std::isfinite(rms)) {
          std::printf(" %6.2f", rms);
        } else {
          std::printf(" %6s", "-");
        }
      }
      std::printf("\n");
    }
  }
}

// The accuracy goal over the reference cells within its angles and distances.
struct GoalVerdict {
  bool met = true;      // no goal cell failed (also true when there is none)
  int cells = 0;        // goal cells
  int failed = 0;       // goal cells over kGoalRmsDeg, without a track or with a flip
  int total_flips = 0;  // over every cell
  double worst = 0.0;   // the worst goal cell's tracked RMS (deg); infinite without a track
  std::string worst_cell;
};

GoalVerdict JudgeGoal(const std::vector<CellResult>& results) {
  GoalVerdict v;
  for (const CellResult& r : results) {
    v.total_flips += r.flips;
    if (!r.cell.reference) continue;
    const double rms = Rms(r.tracked_errors) / kRadPerDeg;
    const bool in_goal = std::abs(r.cell.angle / kRadPerDeg) <= kGoalMaxAngleDeg + 1e-9 &&
                         r.cell.distance <= kGoalMaxDistance + 1e-9;
    if (!in_goal) continue;
    ++v.cells;
    const bool ok = std::isfinite(rms) && rms <= kGoalRmsDeg && r.flips == 0;
    if (!ok) {
      ++v.failed;
      v.met = false;
    }
    if (!std::isfinite(rms) || rms > v.worst) {
      v.worst = std::isfinite(rms) ? rms : INFINITY;
      char text[128];
      std::snprintf(text, sizeof(text), "%s at %.1f m, %.0f deg", r.cell.body.c_str(),
                    r.cell.distance, r.cell.angle / kRadPerDeg);
      v.worst_cell = text;
    }
  }
  return v;
}

// facing_summary.json: the conditions, the goal's verdict, the flips and the wall time.
nlohmann::json SummaryJson(const EvalFlags& flags, const Sweep& sweep, const GoalVerdict& goal,
                           const SweepResults& run) {
  nlohmann::json summary;
  summary["conditions"] = {
      {"target",
       "0.3 m x 0.5 m x 1.7 m box, tags 0.2 m (tag36h11) centred 1.2 m up; bundle adds "
       "the two 0.3 m side faces"},
      {"camera",
       "level at the tag height, aimed at the front tag +-1.5 deg, position jittered "
       "+-2 cm per frame; fx = 600 px per 640 px of width"},
      {"reference",
       {{"width_px", sweep.resolutions[0].width},
        {"height_px", sweep.resolutions[0].height},
        {"noise_sigma", sweep.noises[0]}}},
      {"frames_per_cell", flags.frames},
      {"frame_rate_hz", kFrameRate},
      {"tracker_warm_up_frames", kWarmUpFrames},
      {"seed", flags.seed},
      {"distances_m", sweep.distances},
      {"angles_deg", sweep.angles},
      {"noise_sigmas", sweep.noises},
  };
  summary["goal"] = {
      {"statement",
       "tracked facing RMS <= 1 deg and no flips for |angle| <= 75 "
       "deg, distance <= 3 m, reference condition, each body"},
      {"cells", goal.cells},
      {"cells_failed", goal.failed},
      {"met", goal.met && goal.cells > 0},
      {"worst_tracked_rms_deg",
       std::isfinite(goal.worst) ? nlohmann::json(goal.worst) : nlohmann::json(nullptr)},
      {"worst_cell", goal.worst_cell}};
  summary["tracked_flips_total"] = goal.total_flips;
  summary["cells"] = run.results.size();
  summary["cells_done"] = run.cells_done;
  summary["interrupted"] = run.cells_done < static_cast<long>(run.results.size());
  summary["wall_time_s"] = run.wall_time;
  return summary;
}

// The comparison's sweep from the flags: the tracked sweep's axes when given, else the
// comparison's own (1-3 m, +-60 deg, noise 0 and 2).
CompareSettings CompareSettingsOf(const EvalFlags& flags) {
  const EvalFlags defaults;
  CompareSettings s;
  if (flags.distances != defaults.distances) {
    s.distances = ParseNumberList(flags.distances, 0, "--distances");
  }
  if (flags.angles != defaults.angles) s.angles = ParseNumberList(flags.angles, 0, "--angles");
  if (flags.noises != defaults.noises) s.noises = ParseNumberList(flags.noises, 0, "--noise");
  VANTAGE_THROW_UNLESS(flags.renderer == "visp" || flags.renderer == "both",
                       "--renderer is '" << flags.renderer << "', expected osmesa, visp or both");
  VANTAGE_THROW_UNLESS(
      flags.sampling == "point" || flags.sampling == "area" || flags.sampling == "both",
      "--sampling is '" << flags.sampling << "', expected point, area or both");
  s.renderers.clear();
  if (flags.renderer == "both") s.renderers.push_back("osmesa");
  if (flags.sampling != "area") s.renderers.push_back("visp-point");
  if (flags.sampling != "point") s.renderers.push_back("visp-area");
  s.frames = flags.frames;
  s.tag_size = flags.tag_size;
  s.family = flags.family;
  s.tilt = flags.tilt;
  s.area_samples = flags.area_samples;
  s.seed = flags.seed;
  s.threads = flags.threads;
  const std::vector<Resolution> resolutions = ParseResolutions(flags.resolutions);
  s.width = resolutions.front().width;
  return s;
}

// --renderer visp|both: single frames of one tag, vantage against bare libapriltag + IPPE.
void RunCompare(const EvalFlags& flags) {
  const CompareSettings settings = CompareSettingsOf(flags);
  OutputFolder folder(flags.out, "--out", {"facing_compare.csv"});
  const auto start = std::chrono::steady_clock::now();
  const std::vector<CompareCell> cells = RunComparison(settings);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  {
    CsvWriter csv(folder.Path("facing_compare.csv"), kCompareHeader);
    for (const CompareCell& c : cells) csv.Row(CompareRow(c));
  }
  folder.Publish();
  std::printf(
      "eval-facing comparison: %zu cells x %d frames in %.1f s, %s, %dx%d, tilt <= %g deg, "
      "area pixels of %dx%d samples\n",
      cells.size(), settings.frames, wall, settings.family.c_str(), settings.width,
      settings.width * 3 / 4, settings.tilt, settings.area_samples, settings.area_samples);
  PrintComparison(cells);
  std::printf("wrote %s/facing_compare.csv\n", flags.out.c_str());
}

void Run(const EvalFlags& in) {
  if (in.renderer != "osmesa") {
    RunCompare(in);
    return;
  }
  const EvalFlags flags = WithQuickSweep(in);
  const Sweep sweep = ParseSweep(flags);
  OutputFolder folder(flags.out, "--out",
                      {"facing_cells.csv", "facing_summary.json", "facing_error.png"});
  const std::vector<Cell> cells = MakeCells(sweep);
  InstallInterruptHandlers();
  const SweepResults run = RunCells(cells, flags, folder.Path("facing_cells.csv"));
  const GoalVerdict goal = JudgeGoal(run.results);
  WriteFileAtomically(folder.Path("facing_summary.json"),
                      SummaryJson(flags, sweep, goal, run).dump(2) + "\n");
  WritePlot(run.results, sweep.bodies, sweep.distances, folder.Path("facing_error.png"));
  folder.Publish();
  if (InterruptSignal() != 0 && run.cells_done < static_cast<long>(cells.size())) {
    throw Interrupted(InterruptSignal(),
                      "eval-facing interrupted: " + std::to_string(run.cells_done) + " of " +
                          std::to_string(cells.size()) + " cells done; wrote " + flags.out +
                          "/facing_cells.csv, facing_summary.json, facing_error.png");
  }

  std::printf(
      "eval-facing: %zu cells x %d frames in %.1f s; tracked facing RMS (deg), %dx%d, "
      "noise %g\n",
      cells.size(), flags.frames, run.wall_time, sweep.resolutions[0].width,
      sweep.resolutions[0].height, sweep.noises[0]);
  PrintTable(run.results, sweep);
  std::printf(
      "goal (tracked RMS <= %.0f deg, no flips, |angle| <= %.0f deg, d <= %.0f m): %s "
      "(%d of %d cells fail; worst %.2f deg: %s); flips in all cells: %d\n",
      kGoalRmsDeg, kGoalMaxAngleDeg, kGoalMaxDistance, goal.met ? "met" : "NOT met", goal.failed,
      goal.cells, goal.worst, goal.worst_cell.c_str(), goal.total_flips);
  std::printf("wrote %s/facing_cells.csv, facing_summary.json, facing_error.png\n",
              flags.out.c_str());
}

}  // namespace

void AddEvalFacingCommand(CLI::App& app) {
  auto flags = std::make_shared<EvalFlags>();
  CLI::App* cmd = app.add_subcommand(
      "eval-facing",
      "The accuracy benchmark of the vision pipeline: render a tagged target (one tag, and a "
      "bundle) over a sweep of distance, relative facing angle, image noise and resolution; "
      "estimate its facing from the images, frame by frame and tracked; write per-cell error "
      "statistics (CSV), a plot (PNG) and a summary.");
  cmd->add_option("--out", flags->out, "Output folder [default out/eval-facing]");
  cmd->add_option("--distances", flags->distances,
                  "Camera-to-tag distances (m), comma-separated [default 0.5,1,1.5,2,3,4,5,6]");
  cmd->add_option("--angles", flags->angles,
                  "Relative facing angles (deg, the camera's bearing from the target's facing; "
                  "0 is head-on), comma-separated [default -85,-75,...,85]");
  cmd->add_option("--noise", flags->noises,
                  "Gaussian image noise sigmas (grey levels); the first is the reference "
                  "[default 2,6]");
  cmd->add_option("--resolutions", flags->resolutions,
                  "Image sizes WxH (fx = 600 px per 640 px); the first is the reference "
                  "[default 640x480,1280x960]");
  cmd->add_option("--bodies", flags->bodies, "single, bundle or both [default single,bundle]");
  cmd->add_option("--frames", flags->frames, "Frames per cell (30 Hz) [default 12]")
      ->check(DecimalNumber(true));
  cmd->add_option("--tag-size", flags->tag_size, "Tag size across the black border (m) [0.2]")
      ->check(DecimalNumber());
  cmd->add_option("--threads", flags->threads, "Worker threads [default 2]")
      ->check(DecimalNumber(true));
  cmd->add_option("--seed", flags->seed, "Seed of the jitter and noise [default 1]")
      ->check(DecimalNumber(true));
  cmd->add_flag("--quick", flags->quick,
                "A small sweep (1 and 3 m; -60, 0, 60 deg; 640x480; 10 frames) for a smoke test");
  cmd->add_option("--renderer", flags->renderer,
                  "osmesa: the tracked sweep above; visp or both: single frames of one tag drawn "
                  "by ViSP's vpImageSimulator (and OSMesa), vantage's corners and pose against "
                  "bare libapriltag + IPPE, to facing_compare.csv [default osmesa]");
  cmd->add_option("--sampling", flags->sampling,
                  "ViSP's pixels: point (one sample per pixel, aliased), area (--area-samples "
                  "squared, averaged) or both [default both]");
  cmd->add_option("--family", flags->family,
                  "Tag family of the comparison (--renderer visp|both) [default tag36h11]");
  cmd->add_option("--tilt", flags->tilt,
                  "Comparison only: each frame's camera rolls and pitches by up to this (deg) "
                  "[default 10]")
      ->check(DecimalNumber());
  cmd->add_option("--area-samples", flags->area_samples,
                  "Comparison only: point samples per pixel side of ViSP's area-integrated "
                  "pixels (1..16; an edge along a pixel row is drawn up to 1/(2n) px off) "
                  "[default 8]")
      ->check(DecimalNumber(true));
  cmd->callback([flags] { Run(*flags); });
}

}  // namespace vantage::cli
