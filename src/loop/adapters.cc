#include "vantage/loop/adapters.h"

#include <algorithm>

#include "vantage/core/error.h"

namespace vantage::loop {

std::vector<TargetEstimate> TrueTargetEstimates(const sim::WorldState& state) {
  std::vector<TargetEstimate> estimates;
  for (const sim::TargetState& t : state.targets) {
    if (t.present) estimates.push_back({t.id, t.X_WG, t.velocity});
  }
  return estimates;
}

std::vector<RobotState> SchedulerRobots(const Scenario& scenario, const sim::WorldState& state) {
  VANTAGE_THROW_UNLESS(state.robots.size() == scenario.robots.size(),
                       "the world has " << state.robots.size() << " robots, the scenario "
                                        << scenario.robots.size());
  std::vector<RobotState> robots;
  for (size_t i = 0; i < state.robots.size(); ++i) {
    const sim::RobotWorldState& r = state.robots[i];
    const RobotSpec& spec = scenario.robots[i];
    VANTAGE_THROW_UNLESS(r.id == spec.id, "world robot " << i << " is robot " << r.id
                                                         << ", the scenario's is " << spec.id);
    RobotState s;
    s.id = r.id;
    s.pose = {r.base.x, r.base.y, WrapAngle(r.base.theta + r.pan)};
    s.max_speed = spec.max_speed;
    s.charge = r.charge;
    s.energy = spec.energy;
    robots.push_back(s);
  }
  return robots;
}

std::vector<TargetEstimate> SchedulerEstimates(const std::vector<vision::TrackedTarget>& targets,
                                               double lost_after, double search_time) {
  std::vector<TargetEstimate> out;
  for (const vision::TrackedTarget& t : targets) {
    if (!t.lost) {
      out.push_back(TargetEstimate{t.target_id, t.pose, t.velocity});
      continue;
    }
    const double searched = t.since_update - lost_after;
    if (searched >= search_time) continue;
    // Back along the prediction to where the track was lost: a stale velocity extrapolated
    // for seconds sends the search away from the last evidence.
    const double back = std::max(searched, 0.0);
    Pose2 where = t.pose;
    where.x -= back * t.velocity.x();
    where.y -= back * t.velocity.y();
    out.push_back(TargetEstimate{t.target_id, where, Vector2::Zero()});
  }
  return out;
}

}  // namespace vantage::loop
