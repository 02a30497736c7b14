// Policy comparison: `paper` versus `balanced` over seeded random kinematic scenarios
// (no rendering). Prints a Markdown table per scenario and the means; exit code 0.
//   policy_comparison [scenarios=24] [duration_s=300] [battery_capacity_J=2000] [battery_weight]

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "vantage/schedule/kinematic.h"

namespace vantage {
namespace {

KinematicScene RandomScene(std::uint32_t seed, double duration, double capacity) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  KinematicScene s;
  const double width = 16.0;
  const double height = 12.0;
  s.region = MakeBoxRegion(0.0, 0.0, width, height);
  const int robots = 6 + static_cast<int>(unit(rng) * 5);   // 6..10
  const int targets = 1 + static_cast<int>(unit(rng) * 3);  // 1..3
  for (int r = 0; r < robots; ++r) {
    RobotState robot;
    robot.id = r + 1;
    robot.pose = {width * unit(rng), height * unit(rng), 0.0};
    robot.max_speed = 0.5;
    // Small batteries, so that over a run the charge left matters to who should work next.
    robot.energy.capacity = capacity;
    robot.charge = capacity;
    s.robots.push_back(robot);
  }
  for (int t = 0; t < targets; ++t) {
    TargetEstimate target;
    target.id = t + 1;
    const double heading = 2.0 * M_PI * unit(rng);
    target.pose = {2.0 + (width - 4.0) * unit(rng), 2.0 + (height - 4.0) * unit(rng), heading};
    target.velocity = (0.15 + 0.25 * unit(rng)) * UnitVector(heading);
    s.targets.push_back(target);
  }
  s.manoeuvre = 0.3;
  s.seed = seed;
  s.dt = 0.1;
  s.duration = duration;
  s.scheduler.period = 0.5;
  return s;
}

}  // namespace
}  // namespace vantage

int main(int argc, char** argv) {
  using namespace vantage;
  const int scenarios = argc > 1 ? std::atoi(argv[1]) : 24;
  const double duration = argc > 2 ? std::atof(argv[2]) : 300.0;
  const double capacity = argc > 3 ? std::atof(argv[3]) : 2000.0;
  const double battery_weight = argc > 4 ? std::atof(argv[4]) : SchedulerConfig{}.battery_weight;
  std::printf(
      "| seed | robots | targets | mean E paper | mean E balanced | energy paper (J) | "
      "energy balanced (J) | Gini paper | Gini balanced | max/mean paper | "
      "max/mean balanced | handoffs paper | handoffs balanced |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  double sum[2][4] = {};
  int wins_eval = 0;
  int wins_energy = 0;
  int wins_spread = 0;
  for (int i = 0; i < scenarios; ++i) {
    const std::uint32_t seed = 1000 + i;
    KinematicScene scene = RandomScene(seed, duration, capacity);
    MetricsSummary result[2];
    for (int p = 0; p < 2; ++p) {
      scene.scheduler.policy = p == 0 ? Policy::kPaper : Policy::kBalanced;
      scene.scheduler.battery_weight = battery_weight;
      result[p] = RunKinematic(scene).summary;
      sum[p][0] += result[p].mean_evaluation;
      sum[p][1] += result[p].total_energy;
      sum[p][2] += result[p].energy_gini;
      sum[p][3] += result[p].energy_max_over_mean;
    }
    wins_eval += result[1].mean_evaluation > result[0].mean_evaluation;
    wins_energy += result[1].total_energy <= result[0].total_energy;
    wins_spread += result[1].energy_gini < result[0].energy_gini;
    std::printf(
        "| %u | %zu | %zu | %.3f | %.3f | %.0f | %.0f | %.3f | %.3f | %.2f | %.2f | %d | %d |\n",
        seed, scene.robots.size(), scene.targets.size(), result[0].mean_evaluation,
        result[1].mean_evaluation, result[0].total_energy, result[1].total_energy,
        result[0].energy_gini, result[1].energy_gini, result[0].energy_max_over_mean,
        result[1].energy_max_over_mean, result[0].handoffs, result[1].handoffs);
  }
  const double n = scenarios;
  std::printf(
      "| **mean** | | | **%.3f** | **%.3f** | **%.0f** | **%.0f** | **%.3f** | **%.3f** | "
      "**%.2f** | **%.2f** | | |\n",
      sum[0][0] / n, sum[1][0] / n, sum[0][1] / n, sum[1][1] / n, sum[0][2] / n, sum[1][2] / n,
      sum[0][3] / n, sum[1][3] / n);
  std::printf(
      "\nbalanced vs paper over %d scenarios of %.0f s: higher mean E in %d, no more "
      "energy in %d, lower Gini in %d; mean E ratio %.3f, energy ratio %.3f, Gini ratio "
      "%.3f\n",
      scenarios, duration, wins_eval, wins_energy, wins_spread, sum[1][0] / sum[0][0],
      sum[1][1] / sum[0][1], sum[1][2] / sum[0][2]);
  return 0;
}
