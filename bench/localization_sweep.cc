// Localization sweep: how far robots that localize themselves (dead reckoning and beacons, the
// paper's Appendix A) are from where they are, and what it costs the team's views, over the
// number of fixed beacons (0-4), the range noise and the pings averaged. Each scenario runs
// with the oracle's target estimates, so that only the robots' own poses differ from the
// --perfect-localization run of the same seed. Prints Markdown tables; exit code 0.
//   localization_sweep [seeds=3] [scenario.yaml ...]

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "vantage/core/numbers.h"
#include "vantage/io/scenario_io.h"
#include "vantage/loop/loop.h"

namespace vantage {
namespace {

// Up to `count` beacon places, 0.5 m in from the walls (the bounding box's corners and the
// middles of its sides, those that are free), chosen greedily to hear the most of the region:
// each next one covers the most free cells (0.5 m) not yet within max_range and sight of one.
std::vector<BeaconSpec> WallBeacons(const Region& region, int count, double max_range) {
  const Box2 box = BoundingBox(region.boundary);
  const Vector2 lo = box.min + Vector2(0.5, 0.5), hi = box.max - Vector2(0.5, 0.5);
  const Vector2 mid = 0.5 * (lo + hi);
  std::vector<Vector2> candidates;
  for (const Vector2& p : std::vector<Vector2>{{lo.x(), lo.y()},
                                               {hi.x(), hi.y()},
                                               {hi.x(), lo.y()},
                                               {lo.x(), hi.y()},
                                               {mid.x(), lo.y()},
                                               {mid.x(), hi.y()},
                                               {lo.x(), mid.y()},
                                               {hi.x(), mid.y()}}) {
    if (IsFree(region, p)) candidates.push_back(p);
  }
  std::vector<Vector2> cells;
  for (double x = box.min.x() + 0.25; x < box.max.x(); x += 0.5) {
    for (double y = box.min.y() + 0.25; y < box.max.y(); y += 0.5) {
      if (IsFree(region, {x, y})) cells.push_back({x, y});
    }
  }
  const auto hears = [&](const Vector2& beacon, const Vector2& cell) {
    return (beacon - cell).norm() <= max_range && HasLineOfSight(region, beacon, cell);
  };
  std::vector<bool> covered(cells.size(), false);
  std::vector<BeaconSpec> beacons;
  while (static_cast<int>(beacons.size()) < count && !candidates.empty()) {
    size_t best = 0;
    long best_gain = -1;
    for (size_t c = 0; c < candidates.size(); ++c) {
      long gain = 0;
      for (size_t k = 0; k < cells.size(); ++k)
        gain += !covered[k] && hears(candidates[c], cells[k]);
      if (gain > best_gain) {
        best = c;
        best_gain = gain;
      }
    }
    for (size_t k = 0; k < cells.size(); ++k) {
      covered[k] = covered[k] || hears(candidates[best], cells[k]);
    }
    beacons.push_back({"b" + std::to_string(beacons.size() + 1), candidates[best]});
    candidates.erase(candidates.begin() + static_cast<long>(best));
  }
  return beacons;
}

struct Outcome {
  double mean_e = 0.0;
  std::vector<double> errors;  // position, every robot every step (m)
  double heading_max = 0.0;    // rad
};

Outcome RunOnce(Scenario scenario, bool perfect, std::uint32_t seed) {
  loop::LoopConfig config;
  config.oracle = true;
  config.perfect_localization = perfect;
  const loop::LoopSetup setup = loop::MakeLoopSetup(scenario, config, -1.0, seed);
  loop::Perception perception(setup, false);
  loop::LoopState state = loop::StartLoop(setup);
  Outcome out;
  double sum = 0.0;
  long samples = 0;
  for (int k = 0; k < setup.steps; ++k) {
    loop::StepResult step = loop::Step(setup, perception, state);
    state = std::move(step.next);
    for (double e : step.record.sample.target_value) {
      sum += e;
      ++samples;
    }
    for (size_t i = 0; i < step.record.belief.size(); ++i) {
      const Pose2& truth = step.record.truth.robots[i].base;
      const Pose2& belief = step.record.belief[i].X_WB;
      out.errors.push_back((belief.position() - truth.position()).norm());
      out.heading_max = std::max(out.heading_max, std::abs(WrapAngle(belief.theta - truth.theta)));
    }
  }
  out.mean_e = samples > 0 ? sum / samples : 0.0;
  return out;
}

void Sweep(const std::string& path, int seeds) {
  const Scenario base = LoadScenario(path);
  std::printf("\n### %s (%d seeds, %g s, targets from the oracle)\n\n", path.c_str(), seeds,
              base.parameters.duration);
  std::vector<double> perfect;
  for (int s = 1; s <= seeds; ++s) perfect.push_back(RunOnce(base, true, s).mean_e);
  std::printf(
      "| beacons | range sigma (m) | pings | position error mean / p95 / max (m) | "
      "heading error max (deg) | mean E against perfect: mean, worst seed |\n"
      "|---|---|---|---|---|---|\n");
  struct Noise {
    double sigma;
    int pings;
  };
  // The fixed beacons 0-4 at each noise; then every robot a beacon too (the paper's team), with
  // no fixed beacon and with four, at the default noise.
  struct Case {
    int beacons;
    Noise noise;
    bool robots;
  };
  std::vector<Case> cases;
  for (int beacons = 0; beacons <= 4; ++beacons) {
    for (const Noise noise : {Noise{0.01, 3}, Noise{0.05, 3}, Noise{0.2, 3}, Noise{0.2, 1}}) {
      if (beacons == 0 && noise.sigma != 0.01) continue;  // no ranges: the noise is moot
      cases.push_back({beacons, noise, false});
    }
  }
  cases.push_back({0, Noise{0.02, 3}, true});
  cases.push_back({4, Noise{0.02, 2}, true});  // 12 pinging in the hallway: 2 pings fit in 1 s
  for (const Case& c : cases) {
    {
      const int beacons = c.beacons;
      const Noise noise = c.noise;
      Scenario scenario = base;
      scenario.localization.enabled = true;
      if (c.robots) {
        for (const RobotSpec& r : base.robots) scenario.localization.beacon_robots.push_back(r.id);
      }
      scenario.localization.beacons =
          WallBeacons(base.region, beacons, scenario.localization.ranging.max_range);
      scenario.localization.ranging.sigma = noise.sigma;
      scenario.localization.ranging.pings = noise.pings;
      ValidateScenario(scenario);
      std::vector<double> errors;
      double heading = 0.0, ratio = 0.0, worst = 1e9;
      for (int s = 1; s <= seeds; ++s) {
        const Outcome o = RunOnce(scenario, false, s);
        errors.insert(errors.end(), o.errors.begin(), o.errors.end());
        heading = std::max(heading, o.heading_max);
        const double r = perfect[s - 1] > 0.0 ? o.mean_e / perfect[s - 1] : 1.0;
        ratio += r / seeds;
        worst = std::min(worst, r);
      }
      double mean = 0.0;
      for (double e : errors) mean += e / static_cast<double>(errors.size());
      const bool ranged = beacons > 0 || c.robots;
      const std::string who = std::to_string(beacons) + (c.robots ? " + every robot" : "");
      std::printf("| %s | %s | %s | %.4f / %.4f / %.4f | %.2f | %.3fx, %.3fx |\n", who.c_str(),
                  ranged ? FormatNumber(noise.sigma).c_str() : "-",
                  ranged ? std::to_string(noise.pings).c_str() : "-", mean,
                  Percentile(errors, 0.95), *std::max_element(errors.begin(), errors.end()),
                  heading * 180.0 / M_PI, ratio, worst);
      std::fflush(stdout);
    }
  }
}

}  // namespace
}  // namespace vantage

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  std::vector<std::string> scenarios;
  for (int i = 2; i < argc; ++i) scenarios.push_back(argv[i]);
  if (scenarios.empty()) {
    scenarios = {VANTAGE_SOURCE_DIR "/data/scenarios/paper_fig6_hallway.yaml",
                 VANTAGE_SOURCE_DIR "/data/scenarios/obstacles_four_targets.yaml"};
  }
  try {
    for (const std::string& s : scenarios) vantage::Sweep(s, seeds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "localization_sweep: %s\n", e.what());
    return 2;
  }
  return 0;
}
