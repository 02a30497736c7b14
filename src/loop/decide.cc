// The decide stage: the scheduler every period, and the events of a change of decision.

#include "vantage/core/numbers.h"
#include "vantage/loop/adapters.h"
#include "vantage/loop/stages.h"

namespace vantage::loop {

const Pose2* EstimateOf(const std::vector<TargetEstimate>& estimates, int id) {
  const Pose2* pose = nullptr;
  for (const TargetEstimate& e : estimates) {
    if (e.id == id) pose = &e.pose;
  }
  return pose;
}

const Assignment* AssignmentOf(const Decision& decision, int robot_id) {
  for (const Assignment& a : decision.assignments) {
    if (a.robot_id == robot_id) return &a;
  }
  return nullptr;
}

std::vector<LoopEvent> DecisionEvents(double time, const Decision* before, const Decision& after,
                                      const std::map<int, int>& observer_before) {
  std::vector<LoopEvent> events;
  if (!before || after.camera_count != before->camera_count) {
    events.push_back(LoopEvent{time,
                               "camera_count",
                               0,
                               {},
                               std::to_string(before ? before->camera_count : 0) + " -> " +
                                   std::to_string(after.camera_count)});
  }
  std::map<int, int> observer;
  for (const Assignment& a : after.assignments) {
    const Assignment* was = before ? AssignmentOf(*before, a.robot_id) : nullptr;
    if (!was || was->target_ids != a.target_ids) {
      events.push_back(LoopEvent{time, "assign", a.robot_id, a.target_ids,
                                 "goal " + FormatNumber(a.goal.x, 4) + " " +
                                     FormatNumber(a.goal.y, 4) + " predicted E " +
                                     FormatNumber(a.predicted_value, 3)});
    }
    for (int id : a.target_ids) observer[id] = a.robot_id;
  }
  for (const auto& [target, robot] : observer) {
    const auto old = observer_before.find(target);
    if (old != observer_before.end() && old->second != robot) {
      events.push_back(
          LoopEvent{time, "handoff", robot, {target}, "from robot " + std::to_string(old->second)});
    }
  }
  for (int id : after.released) {
    if (!before || AssignmentOf(*before, id) != nullptr) {
      events.push_back(LoopEvent{time, "release", id, {}, ""});
    }
  }
  return events;
}

DecideOutput Decide(const LoopSetup& setup, const LoopState& state,
                    const std::vector<TargetEstimate>& estimates) {
  DecideOutput out;
  out.decision = state.decision;
  out.memory = state.memory;
  out.next_schedule = state.next_schedule;
  out.observer = state.observer;
  const double t = state.world.time;
  if (t < state.next_schedule - 1e-9) return out;
  out.decided_now = true;
  out.next_schedule = state.next_schedule + setup.scenario.parameters.period;
  // Only estimates the scheduler can place (inside the region, clear of obstacles).
  std::vector<TargetEstimate> placeable;
  for (const TargetEstimate& e : estimates) {
    if (IsFree(setup.scenario.region, e.pose.position())) placeable.push_back(e);
  }
  Decision decision;
  if (!placeable.empty()) {
    const ScheduleResult result = Schedule(SchedulerRobots(setup.scenario, state.world), placeable,
                                           setup.scenario.region, setup.scheduler, state.memory);
    decision = result.decision;
    out.memory = result.memory;
  } else {
    for (const RobotSpec& r : setup.scenario.robots) decision.released.push_back(r.id);
  }
  out.events =
      DecisionEvents(t, state.decided ? &state.decision : nullptr, decision, state.observer);
  out.observer.clear();
  for (const Assignment& a : decision.assignments) {
    for (int id : a.target_ids) out.observer[id] = a.robot_id;
  }
  for (const LoopEvent& e : out.events) out.handoffs += e.kind == "handoff" ? 1 : 0;
  out.decision = decision;
  return out;
}

}  // namespace vantage::loop
