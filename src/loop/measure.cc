// The measure stage: what a step achieved, against the truth.

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "vantage/core/error.h"
#include "vantage/core/numbers.h"
#include "vantage/loop/stages.h"
#include "vantage/model/body_frames.h"
#include "vantage/placement/evaluation.h"

namespace vantage::loop {
namespace {

// Robot i stopped at an obstacle (asked to move, stood still) or came into contact with a robot
// it was clear of before: the events, and whether it is blocked now.
bool ContactEvents(const LoopSetup& setup, const sim::WorldState& before,
                   const sim::WorldState& after, const std::vector<sim::RobotCommand>& commands,
                   double distance, bool was_blocked, size_t i, std::vector<LoopEvent>& events) {
  const double asked = commands[i].velocity_W.norm() + std::abs(commands[i].forward_speed);
  const bool blocked = asked > 0.05 && distance < 1e-9 && after.robots[i].charge > 0.0;
  const int id = setup.scenario.robots[i].id;
  if (blocked && !was_blocked) {
    events.push_back(LoopEvent{after.time, "blocked", id, {}, "stopped at an obstacle or wall"});
  }
  const double contact = 2.0 * setup.config.robot_radius;
  for (size_t j = 0; j < i; ++j) {
    const double d = (after.robots[i].base.position() - after.robots[j].base.position()).norm();
    const double d_before =
        (before.robots[i].base.position() - before.robots[j].base.position()).norm();
    if (d < contact && d_before >= contact) {
      events.push_back(LoopEvent{
          after.time, "contact", id, {}, "robot " + std::to_string(setup.scenario.robots[j].id)});
    }
  }
  return blocked;
}

// Targets that entered or left the region, and robots whose battery ran out, over the step.
void PresenceEvents(const sim::WorldState& before, const sim::WorldState& after,
                    std::vector<LoopEvent>& events) {
  for (size_t k = 0; k < after.targets.size(); ++k) {
    const sim::TargetState& t = after.targets[k];
    if (t.present == before.targets[k].present) continue;
    events.push_back(
        LoopEvent{after.time,
                  t.present ? "target_entered" : "target_left",
                  0,
                  {t.id},
                  "at " + FormatNumber(t.X_WG.x, 4) + " " + FormatNumber(t.X_WG.y, 4)});
  }
  for (size_t i = 0; i < after.robots.size(); ++i) {
    if (before.robots[i].charge > 0.0 && after.robots[i].charge <= 0.0) {
      events.push_back(
          LoopEvent{after.time,
                    "depleted",
                    after.robots[i].id,
                    {},
                    "battery empty after " + FormatNumber(after.robots[i].energy, 5) + " J"});
    }
  }
}

// Robot i's disc came into contact with a target's body it was clear of before.
void TargetContactEvents(const LoopSetup& setup, const sim::WorldState& before,
                         const sim::WorldState& after, size_t i, std::vector<LoopEvent>& events) {
  const double radius = setup.config.robot_radius;
  for (size_t k = 0; k < after.targets.size(); ++k) {
    if (!after.targets[k].present) continue;
    const TargetBody& body = setup.scenario.targets[k].body;
    const double d =
        FootprintDistance(body, after.targets[k].X_WG, after.robots[i].base.position());
    const double d_before =
        before.targets[k].present
            ? FootprintDistance(body, before.targets[k].X_WG, before.robots[i].base.position())
            : radius;
    if (d < radius && d_before >= radius) {
      events.push_back(LoopEvent{after.time,
                                 "contact",
                                 after.robots[i].id,
                                 {after.targets[k].id},
                                 "target " + std::to_string(after.targets[k].id) + " at " +
                                     FormatNumber(d + radius, 3) + " m"});
    }
  }
}

// E of robot i's group (true and estimated) from its camera at the step's end; each target's
// best E and whether it is observed go into the sample.
RobotRecord GroupEvaluation(const LoopSetup& setup, const Assignment& job,
                            const Eigen::Isometry3d& X_WC, const sim::GroundTruth& truth,
                            const std::vector<TargetEstimate>& estimates, MetricsSample& sample) {
  const Vector2 p_WC = X_WC.translation().head<2>();
  const EvaluationParams& evaluation = setup.scheduler.evaluation;
  RobotRecord record;
  record.assigned = true;
  record.e_true = 1.0;
  record.e_est = 1.0;
  // E of present target `id` from this camera (0 out of view), recorded as the target's best.
  auto view = [&](int id) -> std::optional<double> {
    for (size_t k = 0; k < truth.targets.size(); ++k) {
      if (truth.targets[k].id != id || !truth.targets[k].present) continue;
      const Pose2& pose = truth.targets[k].pose;
      const bool in_view = InView(setup.scenario.region, X_WC, setup.fov, pose.position());
      const double e = in_view ? ETotal(p_WC, pose, evaluation) : 0.0;
      if (in_view) sample.target_observed[k] = true;
      sample.target_value[k] = std::max(sample.target_value[k], e);
      return e;
    }
    return std::nullopt;
  };
  // Its watched targets count for their best E, not for the camera's group.
  for (int id : job.watching) view(id);
  if (job.target_ids.empty()) record.assigned = false;
  for (int id : job.target_ids) {
    if (const std::optional<double> e = view(id)) record.e_true *= *e;
    const Pose2* estimate = EstimateOf(estimates, id);
    record.e_est *= estimate == nullptr ? 0.0 : ETotal(p_WC, *estimate, evaluation);
  }
  return record;
}

// E of the target with truth `target` from the camera at X_WC; 0 out of its view.
double ViewOf(const LoopSetup& setup, const Eigen::Isometry3d& X_WC,
              const sim::TargetTruth& target) {
  if (!InView(setup.scenario.region, X_WC, setup.fov, target.pose.position())) return 0.0;
  return ETotal(X_WC.translation().head<2>(), target.pose, setup.scheduler.evaluation);
}

// E of the target with truth `target` from a camera at p_WC that turned toward it: 0 where a
// wall or an obstacle hides it.
double ViewFrom(const LoopSetup& setup, const Vector2& p_WC, const sim::TargetTruth& target) {
  EvaluationParams evaluation = setup.scheduler.evaluation;
  evaluation.clearance = 0.0;  // where the robot stands is where it stands
  return EvaluateInRegion(p_WC, {target.pose}, evaluation, setup.scenario.region);
}

// Handoffs in progress: opened when a target changes robots while its old camera still sees it,
// closed once the new camera sees it too, the target leaves, or it is no longer the new robot's.
// Marks the targets of the open ones in the sample while the old camera could still see them
// from where it stands (E >= kGapLevel turned toward them, its battery not empty): a gap then is
// the handoff's, not the target's walking out of every view the old camera had.
std::map<int, OpenHandoff> OpenHandoffs(
    const LoopSetup& setup, const LoopState& state, const sim::WorldState& after,
    const sim::GroundTruth& truth_before, const sim::GroundTruth& truth_after,
    const Decision& decision, const std::map<int, int>& handed_over, MetricsSample& sample) {
  std::map<int, OpenHandoff> open = state.open_handoffs;
  for (const auto& [id, from] : handed_over) {
    open.erase(id);
    for (const sim::TargetTruth& t : truth_before.targets) {
      if (t.id != id || !t.present) continue;
      const Eigen::Isometry3d& X_WC = truth_before.robots[RobotIndex(setup, from)].X_WC;
      if (ViewOf(setup, X_WC, t) < kGapLevel) continue;
      for (const Assignment& a : decision.assignments) {
        for (int target : a.target_ids) {
          if (target == id) open[id] = OpenHandoff{a.robot_id, from};
        }
      }
    }
  }
  sample.target_in_handoff.assign(truth_after.targets.size(), false);
  for (size_t k = 0; k < truth_after.targets.size(); ++k) {
    const sim::TargetTruth& t = truth_after.targets[k];
    const auto it = open.find(t.id);
    if (it == open.end()) continue;
    const Assignment* job = AssignmentOf(decision, it->second.to_robot);
    const bool still_its =
        job != nullptr &&
        std::find(job->target_ids.begin(), job->target_ids.end(), t.id) != job->target_ids.end();
    if (!t.present || !still_its) {
      open.erase(it);
      continue;
    }
    const size_t from = RobotIndex(setup, it->second.from_robot);
    sample.target_in_handoff[k] =
        after.robots[from].charge > 0.0 &&
        ViewFrom(setup, truth_after.robots[from].X_WC.translation().head<2>(), t) >= kGapLevel;
    const Eigen::Isometry3d& X_WC = truth_after.robots[RobotIndex(setup, it->second.to_robot)].X_WC;
    if (ViewOf(setup, X_WC, t) >= kGapLevel) open.erase(it);
  }
  return open;
}

}  // namespace

MeasureOutput Measure(const LoopSetup& setup, const LoopState& state, const sim::WorldState& after,
                      const sim::GroundTruth& truth_before, const sim::GroundTruth& truth_after,
                      const Decision& decision, const std::vector<TargetEstimate>& estimates,
                      const std::vector<sim::RobotCommand>& commands,
                      const std::map<int, int>& handed_over) {
  const sim::WorldState& before = state.world;
  const size_t n_robots = after.robots.size();
  const size_t n_targets = truth_after.targets.size();
  VANTAGE_THROW_UNLESS(commands.size() == n_robots && before.robots.size() == n_robots,
                       "measure: " << commands.size() << " commands for " << n_robots << " robots");
  MeasureOutput out;
  MetricsSample& sample = out.sample;
  sample.dt = setup.dt;
  sample.target_value.assign(n_targets, 0.0);
  sample.target_observed.assign(n_targets, false);
  sample.handoffs = static_cast<int>(handed_over.size());
  for (const sim::TargetState& t : after.targets) sample.target_present.push_back(t.present);
  PresenceEvents(before, after, out.events);
  out.robots.resize(n_robots);
  out.blocked.assign(n_robots, false);
  for (size_t i = 0; i < n_robots; ++i) {
    sample.robot_distance.push_back(after.robots[i].distance - before.robots[i].distance);
    sample.robot_energy.push_back(after.robots[i].energy - before.robots[i].energy);
    out.blocked[i] = ContactEvents(setup, before, after, commands, sample.robot_distance.back(),
                                   state.blocked[i], i, out.events);
    TargetContactEvents(setup, before, after, i, out.events);
    const Assignment* job = AssignmentOf(decision, setup.scenario.robots[i].id);
    if (job == nullptr) continue;
    out.robots[i] =
        GroupEvaluation(setup, *job, truth_after.robots[i].X_WC, truth_after, estimates, sample);
  }
  out.open_handoffs =
      OpenHandoffs(setup, state, after, truth_before, truth_after, decision, handed_over, sample);
  if (!setup.config.oracle) {
    // The estimate is of the step's start: compare with the truth then.
    for (const sim::TargetTruth& tt : truth_after.targets) {
      if (!tt.present) continue;
      const Pose2* estimate = EstimateOf(estimates, tt.id);
      if (estimate == nullptr) continue;
      for (const sim::TargetTruth& old : truth_before.targets) {
        if (old.id == tt.id) {
          out.facing_errors.push_back(std::abs(WrapAngle(estimate->theta - old.pose.theta)));
        }
      }
    }
  }
  return out;
}

size_t RobotIndex(const LoopSetup& setup, int id) {
  for (size_t i = 0; i < setup.scenario.robots.size(); ++i) {
    if (setup.scenario.robots[i].id == id) return i;
  }
  VANTAGE_THROW("no robot " << id << " in the scenario");
}

}  // namespace vantage::loop
