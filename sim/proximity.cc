#include "vantage/sim/proximity.h"

#include <cmath>

#include "vantage/core/error.h"
#include "vantage/core/random.h"
#include "vantage/model/body_frames.h"

namespace vantage::sim {

void Validate(const ProximityConfig& config) {
  VANTAGE_THROW_UNLESS(std::isfinite(config.range) && config.range >= 0.0,
                       "proximity range is " << config.range << " m, must be >= 0");
  VANTAGE_THROW_UNLESS(
      std::isfinite(config.position_sigma) && config.position_sigma >= 0.0,
      "proximity position_sigma is " << config.position_sigma << " m, must be >= 0");
  VANTAGE_THROW_UNLESS(
      std::isfinite(config.velocity_sigma) && config.velocity_sigma >= 0.0,
      "proximity velocity_sigma is " << config.velocity_sigma << " m/s, must be >= 0");
}

std::vector<ProximityDetection> SenseProximity(const Scenario& scenario, const GroundTruth& truth,
                                               size_t robot, const ProximityConfig& config,
                                               std::uint64_t seed) {
  Validate(config);
  VANTAGE_THROW_UNLESS(truth.robots.size() == scenario.robots.size() &&
                           truth.targets.size() == scenario.targets.size(),
                       "proximity: the truth has "
                           << truth.robots.size() << " robots and " << truth.targets.size()
                           << " targets, the scenario " << scenario.robots.size() << " and "
                           << scenario.targets.size());
  VANTAGE_THROW_UNLESS(robot < truth.robots.size(), "proximity: no robot at index " << robot);
  std::vector<ProximityDetection> detections;
  if (config.range <= 0.0) return detections;
  const Vector2 p_WB = truth.robots[robot].base.position();
  std::uint64_t state = Mix64(seed);
  for (size_t k = 0; k < truth.targets.size(); ++k) {
    const TargetTruth& t = truth.targets[k];
    // Draw for every target, seen or not, so one target's errors do not depend on the others.
    // Braces: x before y whichever the compiler (the order of a call's arguments is its own).
    const Vector2 dp{NextGaussian(state), NextGaussian(state)};
    const Vector2 dv{NextGaussian(state), NextGaussian(state)};
    if (!t.present) continue;
    const Vector2 p_WG = t.pose.position();
    if ((p_WG - p_WB).norm() > config.range) continue;
    if (!HasLineOfSight(scenario.region, p_WB, p_WG)) continue;
    ProximityDetection d;
    d.p_W = p_WG + config.position_sigma * dp;
    d.v_W = t.velocity + config.velocity_sigma * dv;
    d.radius = FootprintRadius(scenario.targets[k].body);
    detections.push_back(d);
  }
  return detections;
}

}  // namespace vantage::sim
