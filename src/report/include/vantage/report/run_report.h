#pragma once

/// @file
/// The report of a closed-loop run (vantage/loop/loop.h): a recorder that consumes the step
/// records and writes timeline.csv and events.csv row by row (so an interrupted run keeps every
/// finished step), the video, and at the end the figures and summary.json; and `Simulate`, the
/// one call behind `vantage simulate`. Formats: docs/simulate.md.

#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vantage/loop/loop.h"
#include "vantage/report/traffic.h"
#include "vantage/schedule/metrics.h"

namespace vantage::report {

/// How to run and report one simulation. Plain value.
struct SimulationOptions {
  std::string out;          ///< output folder (created)
  loop::LoopConfig loop;    ///< policy, oracle, search regions
  bool video = true;        ///< write simulation.mp4 (top-down view beside the cameras)
  bool plots = true;        ///< write topdown.png and evaluation.png
  bool progress = true;     ///< a progress bar on stderr when it is a terminal
  double duration = -1.0;   ///< simulated time (s); < 0 keeps the scenario's
  long long seed = -1;      ///< < 0 keeps the scenario's
  double video_fps = 10.0;  ///< video frames per simulated second (Hz), in (0, rate]
  /// Also write the video frame at this simulated time (s) as snapshot.png; < 0 writes none.
  double snapshot = -1.0;
  /// Asked before every step; true ends the run there (an interrupt), with everything so far
  /// written and the summary marked `interrupted`. Empty: the run goes to its end.
  std::function<bool()> stop;
  /// When the robots localize themselves (the scenario's localization section, without
  /// loop.perfect_localization): also run the same scenario and seed with every robot knowing
  /// its pose, on a thread of its own and writing nothing, so that summary.json states what
  /// localizing cost in mean evaluation. Costs a second run's CPU time; false skips it.
  bool localization_cost = true;
};

/// The headline numbers of a run, for batch tables. Plain value.
struct SimulationResult {
  std::string scenario;            ///< the scenario's source
  std::string policy;              ///< paper or balanced
  bool oracle = false;             ///< ground-truth estimates
  unsigned seed = 0;               ///< the run's seed
  double duration = 0.0;           ///< simulated s
  double mean_evaluation = 0.0;    ///< [0, 1]
  double fraction_above = 0.0;     ///< mean over targets of the time fraction with E >= threshold
  double total_distance = 0.0;     ///< m
  double total_energy = 0.0;       ///< J
  int handoffs = 0;                ///< targets that changed camera
  int collisions = 0;              ///< robot-robot contacts plus robots stopped by an obstacle
  int contacts = 0;                ///< robot discs touching another robot or a target's body
  int camera_count_reversals = 0;  ///< camera-count changes against the direction of the last
  double longest_gap = 0.0;        ///< longest time a present target had E < kGapLevel (s)
  /// longest time a target had E < kGapLevel during a handoff made while its old camera still
  /// saw it (s)
  double longest_handoff_gap = 0.0;
  int broken_handoffs = 0;   ///< such handoff gaps longer than one scheduling period
  double energy_gini = 0.0;  ///< Gini coefficient of the robots' energy use, [0, 1)
  /// mean over the targets observed of the delay from entry to first observation (s); 0 if none
  double first_observation_delay = 0.0;
  int never_observed = 0;              ///< targets present at some time but never observed
  double facing_error_mean_deg = 0.0;  ///< image estimate vs truth, over tracked target-steps
  double facing_error_p95_deg = 0.0;   ///< the 95th percentile of the same
  long frames_rendered = 0;            ///< camera images rendered
  double wall_time = 0.0;              ///< s
  double realtime_factor = 0.0;        ///< simulated s / wall s
  bool interrupted = false;            ///< SimulationOptions::stop ended the run early
  /// The mean evaluation of the same run with perfect localization
  /// (SimulationOptions::localization_cost), in [0, 1]; NaN when it was not run.
  double mean_evaluation_perfect_localization = std::nan("");
};

/// The files a run writes into its folder (timeline.csv, events.csv, summary.json, the figures,
/// the video and the snapshot), whichever of them a run was asked for.
const std::vector<std::string>& RunFiles();

/// Consumes a run's step records and writes its report into an output folder. Not copyable (it
/// holds open files); one per run.
class RunRecorder {
 public:
  /// Creates `options.out` and writes the run into its staging folder (OutputFolder), so the
  /// folder never holds a mix of two runs: Finish() (or, after an error, the destructor) replaces
  /// an earlier run's files (RunFiles) with this run's. Opens timeline.csv, events.csv and (with
  /// options.video) the video.
  /// @throws InputError naming the path when the folder or a file cannot be written, or a video
  /// frame rate outside (0, rate].
  RunRecorder(const loop::LoopSetup& setup, const SimulationOptions& options);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  /// Whether the step with index `step` needs the camera images (a video or snapshot frame).
  bool WantsImages(int step) const;
  /// Writes the step's timeline row and events, and its video frame when due.
  /// @throws InputError when a file cannot be written.
  void Record(const loop::StepRecord& record);
  /// Finishes the video, writes the figures and summary.json (with the final `state`'s frame
  /// counts; `interrupted` when the run was stopped before its end), moves the files into
  /// options.out and returns the headline numbers. `perfect_localization_mean_evaluation`, when
  /// not NaN, is the same run's mean evaluation with perfect localization, reported beside it.
  /// `traffic`, when given (a team over DDS), is summed per topic into summary.json's `team`.
  /// @throws InputError when a file cannot be written.
  SimulationResult Finish(const loop::LoopState& state, bool interrupted = false,
                          double perfect_localization_mean_evaluation = std::nan(""),
                          const std::vector<NodeTraffic>& traffic = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs `scenario` through the closed loop with `options` and reports it into options.out:
/// timeline.csv, events.csv, summary.json, the figures and the video.
/// @throws InputError for a scenario the loop cannot run, options out of range, or outputs that
/// cannot be written.
SimulationResult Simulate(const Scenario& scenario, const SimulationOptions& options);

}  // namespace vantage::report
