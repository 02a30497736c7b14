#pragma once

/// @file
/// Batch files of `vantage simulate --batch` (docs/simulate.md): a list of runs, each a scenario
/// with its policy, seed (or seeds), oracle flag and duration.

#include <string>
#include <vector>

#include "vantage/schedule/scheduler.h"

namespace vantage {

/// One run of a batch file. Plain value.
struct BatchRun {
  std::string scenario;            ///< scenario path, resolved against the batch file's folder
  Policy policy = Policy::kPaper;  ///< scheduling policy
  bool oracle = false;             ///< ground-truth estimates
  bool preposition = false;        ///< balanced: released robots drive to standby points
  bool full_frames = false;        ///< the reference path (LoopConfig::full_frames)
  long long seed = -1;             ///< < 0 keeps the scenario's
  double duration = -1.0;          ///< simulated time (s); < 0 keeps the scenario's
};

/// Reads a batch file: `runs: [{scenario, policy, seed, seeds, oracle, duration, preposition,
/// full_frames}]`,
/// paths relative to the file; `seeds: [a, b]` expands to one run per seed.
/// @throws InputError naming the file, line and key of the first problem.
std::vector<BatchRun> LoadBatch(const std::string& path);

/// LoadBatch of the text of a batch file at `path` (which names it in messages and resolves the
/// scenario paths).
/// @throws InputError naming the file, line and key of the first problem.
std::vector<BatchRun> ParseBatch(const std::string& text, const std::string& path);

}  // namespace vantage
