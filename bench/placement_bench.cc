// Eq. (4) search versus the dense-grid baseline named by the project: a 1 cm grid over a
// 10 m x 10 m region with obstacles, for 1, 2, 4 and 8 targets. Each benchmark checks that the
// search and the grid agree on the optimum before timing.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "vantage/placement/placement.h"

namespace vantage {
namespace {

Region BenchRegion() {
  Region region = MakeBoxRegion(-5, -5, 5, 5);
  auto square = [](double cx, double cy, double hx, double hy) {
    return MakeObstacle(
        Polygon{{{cx - hx, cy - hy}, {cx + hx, cy - hy}, {cx + hx, cy + hy}, {cx - hx, cy + hy}}},
        1.0, "obstacle");
  };
  region.obstacles.push_back(square(-3.0, 3.0, 0.4, 0.4));
  region.obstacles.push_back(square(3.0, -2.5, 0.3, 1.0));
  region.obstacles.push_back(square(0.5, -3.5, 1.5, 0.2));
  return region;
}

// Targets in a loose group near the centre, facing roughly the same way (a crowd walking), seeded.
std::vector<Pose2> BenchTargets(int count) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-1.5, 1.5);
  std::uniform_real_distribution<double> heading(M_PI / 2 - 0.6, M_PI / 2 + 0.6);
  std::vector<Pose2> targets;
  while (static_cast<int>(targets.size()) < count) {
    const Pose2 t{coord(rng), coord(rng) - 1.0, heading(rng)};
    if (IsFree(BenchRegion(), t.position())) targets.push_back(t);
  }
  return targets;
}

const EvaluationParams kParams{2.0, 0.4, 0.0, 0.0};

void BM_Search(benchmark::State& state) {
  const Region region = BenchRegion();
  const std::vector<Pose2> targets = BenchTargets(static_cast<int>(state.range(0)));
  const Placement check = OptimalPlacement(targets, kParams, region);
  const LocalMaximum grid = GridMaximum(
      SampleEvaluation(targets, kParams, region, BoundingBox(region.boundary), 0.01), targets);
  // Same answer: the grid's best node lies within one grid cell of the search's optimum, and the
  // search is at least as good as the grid.
  if ((check.p_WC - grid.p_WC).norm() > 0.015 || check.value < grid.value) {
    state.SkipWithError("search and 1 cm grid disagree");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(OptimalPlacement(targets, kParams, region));
  state.counters["value"] = check.value;
  state.counters["boxes"] = check.boxes_examined;
}

void BM_DenseGrid1cm(benchmark::State& state) {
  const Region region = BenchRegion();
  const std::vector<Pose2> targets = BenchTargets(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(GridMaximum(
        SampleEvaluation(targets, kParams, region, BoundingBox(region.boundary), 0.01), targets));
  }
}

BENCHMARK(BM_Search)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DenseGrid1cm)
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Arg(8)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace
}  // namespace vantage

BENCHMARK_MAIN();
