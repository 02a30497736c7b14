// The closed loop's speed: simulated seconds per wall second of `vantage simulate` on the
// bundled hallway's 15 s (8 robots, 640x480 at 30 Hz per active camera, released cameras at
// 5 Hz), start-up included,
// from images and with the oracle, and the per-step cost split (render, vision, tracker,
// scheduler, servo, world, outputs) from the run's summary.json. One thread, and the fast path
// and the reference on two (--threads 2).
//
//   build/bench/simulate_bench --benchmark_repetitions=3

#include <filesystem>
#include <fstream>
#include <string>

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include "vantage/io/scenario_io.h"
#include "vantage/report/run_report.h"

namespace {

void Run(benchmark::State& state, bool oracle, bool roi, bool full_frames, int threads = 1) {
  const vantage::Scenario scenario = vantage::LoadScenario(
      std::string(VANTAGE_SOURCE_DIR) + "/data/scenarios/paper_fig6_hallway.yaml");
  vantage::report::SimulationOptions options;
  options.out = (std::filesystem::temp_directory_path() / "vantage_simulate_bench").string();
  options.loop.oracle = oracle;
  options.loop.no_roi = !roi;
  options.loop.full_frames = full_frames;
  options.loop.threads = threads;
  options.video = false;
  options.plots = false;
  options.progress = false;
  options.duration = scenario.parameters.duration;
  double realtime = 0.0;
  nlohmann::json cost;
  for (auto _ : state) {
    const vantage::report::SimulationResult r = vantage::report::Simulate(scenario, options);
    realtime = r.realtime_factor;
    std::ifstream in(options.out + "/summary.json");
    cost = nlohmann::json::parse(in)["step_cost_s"];
  }
  state.counters["realtime_factor"] = realtime;
  const double steps = scenario.parameters.duration * scenario.parameters.rate;
  for (const auto& [stage, seconds] : cost.items()) {
    state.counters[stage + "_ms_per_step"] = 1e3 * seconds.get<double>() / steps;
  }
}

// From images: the default (the fast path, docs/simulate.md), the reference (--full-frames),
// whole frames searched whole (--no-roi), and the oracle (no rendering).
void BM_SimulateFromImages(benchmark::State& state) { Run(state, false, true, false); }
void BM_SimulateFromImagesRenderFullFrames(benchmark::State& state) {
  Run(state, false, true, true);
}
void BM_SimulateFromImagesNoRoi(benchmark::State& state) { Run(state, false, false, false); }
void BM_SimulateFromImagesTwoThreads(benchmark::State& state) { Run(state, false, true, false, 2); }
void BM_SimulateFromImagesRenderFullFramesTwoThreads(benchmark::State& state) {
  Run(state, false, true, true, 2);
}
void BM_SimulateOracle(benchmark::State& state) { Run(state, true, true, false); }

BENCHMARK(BM_SimulateFromImages)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_SimulateFromImagesRenderFullFrames)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_SimulateFromImagesNoRoi)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_SimulateFromImagesTwoThreads)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_SimulateFromImagesRenderFullFramesTwoThreads)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_SimulateOracle)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
