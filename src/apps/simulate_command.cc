#include "simulate_command.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_util.h"
#include "vantage/core/error.h"
#include "vantage/io/batch_io.h"
#include "vantage/io/scenario_io.h"
#include "vantage/report/run_report.h"

namespace vantage::cli {
namespace {

using report::SimulationOptions;
using report::SimulationResult;

struct SimulateFlags {
  std::string scenario;
  std::string out = "out/simulate";
  std::string policy = "paper";
  bool oracle = false;
  bool no_video = false;
  bool no_plots = false;
  double duration = -1.0;
  long long seed = -1;
  std::string batch;
  int threads = 0;  // 0: every core
  double snapshot = -1.0;
  bool no_roi = false;
  bool full_frames = false;
  bool perfect_localization = false;
  bool no_localization_cost = false;
  bool preposition = false;
};

// --threads: the count given, or with 0 every core (at most 64).
int CoresOr(int threads) {
  if (threads > 0) return threads;
  return std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, 64);
}

// The bundled default: the paper's hallway (Fig. 6).
std::string DefaultScenario() { return DataDir() + "/scenarios/paper_fig6_hallway.yaml"; }

void PrintResult(const SimulationResult& r, const SimulationOptions& o) {
  std::string files = "timeline.csv, events.csv, summary.json";
  if (o.plots) files += ", topdown.png, evaluation.png";
  if (o.video) files += ", simulation.mp4";
  if (o.snapshot >= 0.0) files += ", snapshot.png";
  std::printf(
      "simulate %s (%s%s, seed %u): %.1f s simulated in %.1f s (%.2fx real time), %ld frames "
      "rendered\n  mean evaluation %.3f, time above threshold %.0f %%, handoffs %d, distance "
      "%.1f m, energy %.0f J, collisions %d, facing error mean %.2f deg (p95 %.2f)\n  wrote "
      "%s/: %s\n",
      std::filesystem::path(r.scenario).filename().c_str(), r.policy.c_str(),
      r.oracle ? ", oracle" : "", r.seed, r.duration, r.wall_time, r.realtime_factor,
      r.frames_rendered, r.mean_evaluation, 100.0 * r.fraction_above, r.handoffs, r.total_distance,
      r.total_energy, r.collisions, r.facing_error_mean_deg, r.facing_error_p95_deg, o.out.c_str(),
      files.c_str());
  if (!std::isnan(r.mean_evaluation_perfect_localization)) {
    std::printf("  localizing cost %.3f of mean evaluation (%.3f with perfect localization)\n",
                r.mean_evaluation_perfect_localization - r.mean_evaluation,
                r.mean_evaluation_perfect_localization);
  }
}

void RunBatch(const SimulateFlags& f) {
  const std::vector<BatchRun> runs = LoadBatch(f.batch);
  // Every scenario is read first, so a bad one fails the batch before any run.
  std::vector<Scenario> scenarios;
  for (const BatchRun& r : runs) scenarios.push_back(LoadScenario(r.scenario));
  // The batch is one run: its table and run folders replace an earlier batch's at the end.
  std::vector<std::string> owned = {"batch_summary.csv"};
  for (size_t i = 0; i < runs.size(); ++i) owned.push_back("run_" + std::to_string(i));
  OutputFolder folder(f.out, "--out", owned);
  CsvWriter table(folder.Path("batch_summary.csv"),
                  "run,scenario,policy,oracle,seed,duration_s,mean_evaluation,fraction_above,"
                  "handoffs,total_distance_m,total_energy_j,collisions,facing_error_mean_deg,"
                  "facing_error_p95_deg,frames_rendered,wall_time_s,realtime_factor,contacts,"
                  "camera_count_reversals,longest_gap_s,energy_gini,first_observation_delay_s,"
                  "never_observed,preposition,longest_handoff_gap_s,broken_handoffs,full_frames");
  std::atomic<size_t> next{0};
  std::mutex lock;
  std::string failure;
  long done = 0;
  Progress progress("simulate --batch", static_cast<long>(runs.size()));
  long interrupted = 0;
  const auto work = [&] {
    for (size_t i = next++; i < runs.size() && InterruptSignal() == 0; i = next++) {
      try {
        SimulationOptions o;
        o.stop = [] { return InterruptSignal() != 0; };
        o.out = folder.Path("run_" + std::to_string(i));
        o.loop.policy = runs[i].policy;
        o.loop.oracle = runs[i].oracle;
        o.loop.preposition = runs[i].preposition;
        o.loop.full_frames = runs[i].full_frames;
        o.seed = runs[i].seed;
        o.duration = runs[i].duration;
        o.video = !f.no_video;
        o.plots = !f.no_plots;
        o.localization_cost = !f.no_localization_cost;
        o.progress = false;
        const SimulationResult r = report::Simulate(scenarios[i], o);
        if (r.interrupted) {  // its own summary.json says so; the table holds finished runs
          std::lock_guard<std::mutex> guard(lock);
          ++interrupted;
          continue;
        }
        char row[1024];
        std::snprintf(
            row, sizeof(row),
            "%zu,%s,%s,%d,%u,%.3f,%.6f,%.6f,%d,%.4f,%.3f,%d,%.4f,%.4f,%ld,%.3f,%.4f,%d,%d,"
            "%.3f,%.4f,%.3f,%d,%d,%.3f,%d,%d",
            i, r.scenario.c_str(), r.policy.c_str(), r.oracle ? 1 : 0, r.seed, r.duration,
            r.mean_evaluation, r.fraction_above, r.handoffs, r.total_distance, r.total_energy,
            r.collisions, r.facing_error_mean_deg, r.facing_error_p95_deg, r.frames_rendered,
            r.wall_time, r.realtime_factor, r.contacts, r.camera_count_reversals, r.longest_gap,
            r.energy_gini, r.first_observation_delay, r.never_observed, runs[i].preposition ? 1 : 0,
            r.longest_handoff_gap, r.broken_handoffs, runs[i].full_frames ? 1 : 0);
        std::lock_guard<std::mutex> guard(lock);
        table.Row(row);
        progress.Update(++done);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> guard(lock);
        if (failure.empty())
          failure = "run " + std::to_string(i) + " (" + runs[i].scenario + "): " + e.what();
      }
    }
  };
  const int threads = std::max(1, std::min<int>(CoresOr(f.threads), static_cast<int>(runs.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  progress.Finish();
  folder.Publish();
  VANTAGE_THROW_UNLESS(failure.empty(), failure);
  if (InterruptSignal() != 0) {
    throw Interrupted(InterruptSignal(), "simulate --batch interrupted: " + std::to_string(done) +
                                             " of " + std::to_string(runs.size()) +
                                             " runs finished, " + std::to_string(interrupted) +
                                             " stopped part-way; wrote " + f.out +
                                             "/batch_summary.csv");
  }
  std::printf("simulate --batch: %zu runs on %d threads; wrote %s/batch_summary.csv\n", runs.size(),
              threads, f.out.c_str());
}

void Run(const SimulateFlags& f) {
  VANTAGE_THROW_UNLESS(f.threads >= 0 && f.threads <= 64, "--threads is " << f.threads);
  InstallInterruptHandlers();
  if (!f.batch.empty()) {
    VANTAGE_THROW_UNLESS(f.scenario.empty(), "pass a SCENARIO or --batch FILE, not both");
    VANTAGE_THROW_UNLESS(f.policy == "paper" && !f.oracle && f.duration < 0.0 && f.seed < 0 &&
                             f.snapshot < 0.0 && !f.no_roi && !f.full_frames && !f.preposition &&
                             !f.perfect_localization,
                         "--batch takes each run's policy, oracle, duration, seed and "
                         "preposition from the batch file; drop --policy, --oracle, --duration, "
                         "--seed, --snapshot, --no-roi, --full-frames, --preposition and "
                         "--perfect-localization");
    RunBatch(f);
    return;
  }
  const Scenario scenario = LoadScenario(f.scenario.empty() ? DefaultScenario() : f.scenario);
  SimulationOptions o;
  o.out = f.out;
  o.loop.policy = ParsePolicy(f.policy);
  o.loop.oracle = f.oracle;
  o.video = !f.no_video;
  o.plots = !f.no_plots;
  o.duration = f.duration;
  o.seed = f.seed;
  o.snapshot = f.snapshot;
  o.loop.no_roi = f.no_roi;
  o.loop.full_frames = f.full_frames;
  o.loop.perfect_localization = f.perfect_localization;
  o.localization_cost = !f.no_localization_cost;
  o.loop.threads = CoresOr(f.threads);
  o.loop.preposition = f.preposition;
  o.stop = [] { return InterruptSignal() != 0; };
  const SimulationResult result = report::Simulate(scenario, o);
  PrintResult(result, o);
  if (result.interrupted) {
    throw Interrupted(InterruptSignal(),
                      "simulate interrupted at t = " + FormatNumber(result.duration, 4) +
                          " s; everything up to there is written");
  }
}

}  // namespace

void AddSimulateCommand(CLI::App& app) {
  auto flags = std::make_shared<SimulateFlags>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Run the closed loop on a scenario: the simulator renders every active camera, vision "
      "estimates the targets from those images, the scheduler decides every period, ViSP servo "
      "controllers drive pan and base, the world steps. Writes timeline.csv, events.csv, "
      "summary.json, figures and a video. Without a scenario: the paper's hallway.");
  cmd->add_option(
      "scenario", flags->scenario,
      "Scenario YAML (docs/scenario.md) [default data/scenarios/paper_fig6_hallway.yaml]");
  cmd->add_option("--out", flags->out, "Output folder [default out/simulate]");
  cmd->add_option("--policy", flags->policy, "Scheduling policy: paper or balanced [default paper]")
      ->check(CLI::IsMember({"paper", "balanced"}));
  cmd->add_flag("--oracle", flags->oracle,
                "Use ground-truth target estimates instead of vision (for comparison)");
  cmd->add_flag("--no-video", flags->no_video, "Skip simulation.mp4");
  cmd->add_flag("--no-plots", flags->no_plots, "Skip the PNG figures");
  cmd->add_option("--duration", flags->duration, "Simulated time (s) [default: the scenario's]")
      ->check(DecimalNumber() & Within(0.0, HUGE_VAL, /*above=*/true));
  cmd->add_option("--seed", flags->seed, "Seed [default: the scenario's]")
      ->check(DecimalNumber(true) & Within(0.0, UINT32_MAX));
  cmd->add_option("--batch", flags->batch,
                  "A batch file of runs (docs/simulate.md); writes DIR/batch_summary.csv");
  cmd->add_option("--threads", flags->threads,
                  "Threads: a run's cameras rendered and detected in parallel (the results do "
                  "not depend on it), or a batch's runs in parallel [default: every core]")
      ->check(DecimalNumber(true) & Within(0, 64));
  cmd->add_flag("--no-roi", flags->no_roi,
                "Detect tags in whole frames only (default: tracking cameras search around the "
                "tracker's predictions, with a full frame every 10 frames)");
  cmd->add_flag("--full-frames", flags->full_frames,
                "The reference path: every frame rendered whole, whole-frame passes at full "
                "resolution, every released frame searched (default: the fast path, which "
                "skips what could show nothing new; docs/simulate.md)");
  cmd->add_flag("--perfect-localization", flags->perfect_localization,
                "Every robot knows its pose exactly, as the paper assumes, even when the scenario "
                "has a localization section (default: robots localize by odometry and beacons)");
  cmd->add_flag("--no-localization-cost", flags->no_localization_cost,
                "Skip the run with perfect localization that a localizing scenario's run makes "
                "beside it to report what localizing cost (summary.json's "
                "localization.mean_evaluation_cost), halving the CPU time");
  cmd->add_flag("--preposition", flags->preposition,
                "balanced: released robots drive to where targets are likely to come (learned "
                "from where targets have been, doors first) instead of stopping where they are");
  cmd->add_option("--snapshot", flags->snapshot,
                  "Also write the video frame at this simulated time (s) as snapshot.png")
      ->check(DecimalNumber());
  cmd->callback([flags] { Run(*flags); });
}

}  // namespace vantage::cli
