// The estimate stage: the tracker over every camera's measurements, or the truth as an oracle.

#include "vantage/loop/adapters.h"
#include "vantage/loop/stages.h"

namespace vantage::loop {

EstimateOutput Estimate(const LoopSetup& setup, const LoopState& state,
                        const std::vector<vision::TargetMeasurement>& measurements) {
  EstimateOutput out;
  out.tracker = state.tracker;
  out.target_known = state.target_known;
  const double t = state.world.time;
  if (setup.config.oracle) {
    out.estimates = TrueTargetEstimates(state.world);
  } else {
    out.tracker = vision::UpdateTracker(state.tracker, measurements, setup.tracker).state;
    const std::vector<vision::TrackedTarget> tracked =
        vision::TrackedTargets(out.tracker, t, setup.tracker);
    // The paper knows no search: its lost targets leave the schedule at once. A search never
    // takes a camera from a target in view: at most one per robot with charge to spare.
    const double search = setup.config.policy == Policy::kBalanced ? setup.config.search_time : 0.0;
    int spare = 0;
    for (const sim::RobotWorldState& r : state.world.robots) spare += r.charge > 0.0 ? 1 : 0;
    for (const vision::TrackedTarget& tt : tracked) spare -= tt.lost ? 0 : 1;
    out.estimates =
        SchedulerEstimates(tracked, setup.tracker.lost_after, search, std::max(spare, 0));
    for (const vision::TrackedTarget& tt : tracked) {
      const bool known = !tt.lost;
      const auto was = state.target_known.find(tt.target_id);
      if (known != (was != state.target_known.end() && was->second)) {
        out.events.push_back(
            LoopEvent{t, known ? "target_found" : "target_lost", 0, {tt.target_id}, ""});
      }
      out.target_known[tt.target_id] = known;
    }
  }
  // Predicted one step ahead at constant velocity, for the next frame's search regions.
  for (const TargetEstimate& e : out.estimates) {
    out.predicted[e.id] = Pose2{e.pose.x + e.velocity.x() * setup.dt,
                                e.pose.y + e.velocity.y() * setup.dt, e.pose.theta};
  }
  return out;
}

}  // namespace vantage::loop
