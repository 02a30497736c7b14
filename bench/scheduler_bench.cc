// Scheduling step time for (robots, targets) = (8, 2), (100, 20), (1000, 200), both policies.
// Targets and robots are spread uniformly at a fixed density (region side 6 m * sqrt(targets)),
// seeded.

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "vantage/schedule/scheduler.h"

namespace vantage {
namespace {

struct Scene {
  Region region;
  std::vector<RobotState> robots;
  std::vector<TargetEstimate> targets;
};

Scene MakeScene(int robots, int targets, std::uint32_t seed) {
  std::mt19937 rng(seed);
  const double side = 6.0 * std::sqrt(static_cast<double>(targets));
  std::uniform_real_distribution<double> coord(-0.5 * side, 0.5 * side);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::uniform_real_distribution<double> charge(200.0, 2000.0);
  Scene s;
  s.region = MakeBoxRegion(-0.5 * side - 3, -0.5 * side - 3, 0.5 * side + 3, 0.5 * side + 3);
  for (int r = 0; r < robots; ++r) {
    RobotState robot;
    robot.id = r;
    robot.pose = {coord(rng), coord(rng), angle(rng)};
    robot.charge = charge(rng);
    s.robots.push_back(robot);
  }
  for (int t = 0; t < targets; ++t) {
    TargetEstimate target;
    target.id = t;
    const double heading = angle(rng);
    target.pose = {coord(rng), coord(rng), heading};
    target.velocity = 0.4 * UnitVector(heading);
    s.targets.push_back(target);
  }
  return s;
}

void BM_Schedule(benchmark::State& state) {
  const Scene scene =
      MakeScene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), 42);
  SchedulerConfig config;
  config.policy = state.range(2) == 0 ? Policy::kPaper : Policy::kBalanced;
  state.SetLabel(PolicyName(config.policy));
  int cameras = 0;
  for (auto _ : state) {
    const ScheduleResult result = Schedule(scene.robots, scene.targets, scene.region, config);
    cameras = result.decision.camera_count;
    benchmark::DoNotOptimize(result);
  }
  state.counters["cameras"] = cameras;
}

BENCHMARK(BM_Schedule)
    ->Args({8, 2, 0})
    ->Args({8, 2, 1})
    ->Args({100, 20, 0})
    ->Args({100, 20, 1})
    ->Args({1000, 200, 0})
    ->Args({1000, 200, 1})
    ->ArgNames({"robots", "targets", "balanced"})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vantage

BENCHMARK_MAIN();
