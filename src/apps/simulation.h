#pragma once

// The closed loop of `vantage simulate` (issue 6): the world renders every active camera, vision
// estimates the targets from those images (or ground truth with `oracle`), the scheduler decides
// every period, the servo controllers drive pan and base, and the world steps. Lives in the CLI,
// the one place that links every module.

#include <string>
#include <vector>

#include "vantage/model/scenario.h"
#include "vantage/schedule/scheduler.h"

namespace vantage::cli {

/// How to run one simulation. Plain value.
struct SimulationOptions {
  std::string out;                 ///< output folder (created)
  Policy policy = Policy::kPaper;  ///< scheduling policy
  /// Ground-truth target estimates instead of vision (for comparison); no camera is rendered
  /// except for the video.
  bool oracle = false;
  bool video = true;        ///< write simulation.mp4 (top-down view beside the cameras)
  /// Detect in whole frames only (no search regions around the tracker's predictions).
  bool no_roi = false;
  bool plots = true;        ///< write the PNG figures
  bool progress = true;     ///< a progress bar on stderr when it is a terminal
  double duration = -1.0;   ///< s; < 0 keeps the scenario's
  long long seed = -1;      ///< < 0 keeps the scenario's
  double video_fps = 10.0;  ///< video frames per simulated second (Hz)
  /// Also write the video frame at this simulated time (s) as snapshot.png; < 0 writes none.
  double snapshot = -1.0;
};

/// The headline numbers of a run, for batch tables. Plain value.
struct SimulationResult {
  std::string scenario;
  std::string policy;
  bool oracle = false;
  unsigned seed = 0;
  double duration = 0.0;         ///< simulated s
  double mean_evaluation = 0.0;  ///< [0, 1]
  double fraction_above = 0.0;   ///< mean over targets of the time fraction with E >= threshold
  double total_distance = 0.0;   ///< m
  double total_energy = 0.0;     ///< J
  int handoffs = 0;
  int collisions = 0;                  ///< robot-robot contacts plus robots stopped by an obstacle
  double facing_error_mean_deg = 0.0;  ///< image estimate vs truth, over tracked target-steps
  double facing_error_p95_deg = 0.0;
  long frames_rendered = 0;
  double wall_time = 0.0;        ///< s
  double realtime_factor = 0.0;  ///< simulated s / wall s
};

/// Runs `scenario` with `options`, writing timeline.csv, events.csv, summary.json, the figures
/// and the video into options.out; returns the headline numbers.
/// @throws InputError for a scenario the loop cannot run (no camera section, no robots), or
/// outputs that cannot be written.
SimulationResult RunSimulation(const Scenario& scenario, const SimulationOptions& options);

}  // namespace vantage::cli
