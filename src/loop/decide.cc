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

std::vector<int> WatchList(const Assignment& job) {
  std::vector<int> ids = job.target_ids;
  ids.insert(ids.end(), job.watching.begin(), job.watching.end());
  return ids;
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
    if (a.target_ids.empty()) {  // only watching targets it handed over
      if (!was || was->watching != a.watching) {
        events.push_back(LoopEvent{time, "watch", a.robot_id, a.watching,
                                   "keeps watching until the new camera sees better"});
      }
      continue;
    }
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

namespace {

// Whether a robot the decision in force relies on has run out of charge: its targets are then
// reassigned at once rather than at the next period.
bool Lost(const LoopState& state, size_t i) { return i < state.lost.size() && state.lost[i]; }

// Whether robot i can serve: it has charge and the team has not lost it.
bool Usable(const LoopState& state, size_t i) {
  return state.world.robots[i].charge > 0.0 && !Lost(state, i);
}

bool ObserverDepleted(const LoopSetup& setup, const LoopState& state) {
  if (!state.decided) return false;
  for (size_t i = 0; i < state.world.robots.size(); ++i) {
    if (!Usable(state, i) && AssignmentOf(state.decision, setup.scenario.robots[i].id) != nullptr) {
      return true;
    }
  }
  return false;
}

// The scheduler's robots: a lost robot counts as one with an empty battery.
std::vector<RobotState> UsableRobots(const LoopSetup& setup, const LoopState& state) {
  std::vector<RobotState> robots = SchedulerRobots(setup.scenario, state.world);
  for (size_t i = 0; i < robots.size(); ++i) {
    if (Lost(state, i)) robots[i].charge = 0.0;
  }
  return robots;
}

}  // namespace

DecideOutput Decide(const LoopSetup& setup, const LoopState& state,
                    const std::vector<TargetEstimate>& estimates) {
  DecideOutput out;
  std::vector<Vector2> seen;
  for (const TargetEstimate& e : estimates) seen.push_back(e.pose.position());
  out.density = UpdateTransitDensity(state.density, seen, setup.dt, setup.config.density);
  out.decision = state.decision;
  out.memory = state.memory;
  out.next_schedule = state.next_schedule;
  out.observer = state.observer;
  const double t = state.world.time;
  const bool due = t >= state.next_schedule - 1e-9;
  if (!due && !ObserverDepleted(setup, state)) return out;
  out.decided_now = true;
  if (due) out.next_schedule = state.next_schedule + setup.scenario.parameters.period;
  // Only estimates the scheduler can place (inside the region, clear of obstacles).
  std::vector<TargetEstimate> placeable;
  for (const TargetEstimate& e : estimates) {
    if (IsFree(setup.scenario.region, e.pose.position())) placeable.push_back(e);
  }
  Decision decision;
  if (!placeable.empty()) {
    const bool balanced = setup.config.policy == Policy::kBalanced;
    const ScheduleResult result =
        Schedule(UsableRobots(setup, state), placeable, setup.scenario.region, setup.scheduler,
                 state.memory, balanced ? &out.density : nullptr);
    decision = result.decision;
    out.memory = result.memory;
  } else {
    for (size_t i = 0; i < setup.scenario.robots.size(); ++i) {
      const int id = setup.scenario.robots[i].id;
      (Usable(state, i) ? decision.released : decision.depleted).push_back(id);
    }
  }
  out.events =
      DecisionEvents(t, state.decided ? &state.decision : nullptr, decision, state.observer);
  out.observer.clear();
  for (const Assignment& a : decision.assignments) {
    for (int id : a.target_ids) out.observer[id] = a.robot_id;
  }
  for (const auto& [target, robot] : out.observer) {
    const auto old = state.observer.find(target);
    if (old != state.observer.end() && old->second != robot) out.handed_over[target] = old->second;
  }
  out.decision = decision;
  return out;
}

}  // namespace vantage::loop
