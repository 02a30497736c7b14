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
                                               double lost_after, double search_time,
                                               int max_searched) {
  std::vector<TargetEstimate> out;
  std::vector<const vision::TrackedTarget*> lost;
  for (const vision::TrackedTarget& t : targets) {
    if (!t.lost) {
      out.push_back(TargetEstimate{t.target_id, t.pose, t.velocity});
    } else if (t.since_update - lost_after < search_time) {
      lost.push_back(&t);
    }
  }
  std::stable_sort(lost.begin(), lost.end(),
                   [](const vision::TrackedTarget* a, const vision::TrackedTarget* b) {
                     return a->since_update < b->since_update;
                   });
  if (static_cast<int>(lost.size()) > max_searched) lost.resize(std::max(max_searched, 0));
  for (const vision::TrackedTarget* l : lost) {
    const vision::TrackedTarget& t = *l;
    const double searched = t.since_update - lost_after;
    // Back along the prediction to where the track was lost, facing as it faced then: a stale
    // velocity or facing rate extrapolated for seconds sends the search away from the last
    // evidence (a target that stopped facing a wall turns on, as predicted, and the search is
    // planned from the side it turned toward).
    const double back = std::max(searched, 0.0);
    Pose2 where = t.pose;
    where.x -= back * t.velocity.x();
    where.y -= back * t.velocity.y();
    where.theta = WrapAngle(where.theta - back * t.facing_rate);
    out.push_back(TargetEstimate{t.target_id, where, Vector2::Zero(), /*searched=*/true});
  }
  std::sort(out.begin(), out.end(),
            [](const TargetEstimate& a, const TargetEstimate& b) { return a.id < b.id; });
  return out;
}

}  // namespace vantage::loop
