#include "vantage/schedule/kinematic.h"

#include <algorithm>
#include <cmath>

#include "vantage/core/error.h"
#include "vantage/core/random.h"

namespace vantage {
namespace {

void MoveTarget(TargetEstimate& t, const Region& region, double dt, double manoeuvre,
                std::uint64_t& rng) {
  const double speed = t.velocity.norm();
  if (speed <= 0.0) return;
  double heading = std::atan2(t.velocity.y(), t.velocity.x());
  if (manoeuvre > 0.0) heading += manoeuvre * std::sqrt(dt) * NextGaussian(rng);
  Vector2 next = t.pose.position() + dt * speed * UnitVector(heading);
  if (!IsFree(region, next)) {
    // Turn back from walls and obstacles.
    heading += M_PI;
    next = t.pose.position();
  }
  t.velocity = speed * UnitVector(heading);
  t.pose = {next.x(), next.y(), WrapAngle(heading)};
}

}  // namespace

KinematicState StartKinematic(const KinematicScene& scene) {
  VANTAGE_THROW_UNLESS(std::isfinite(scene.dt) && scene.dt > 0.0, "dt is " << scene.dt << " s");
  VANTAGE_THROW_UNLESS(std::isfinite(scene.duration) && scene.duration > 0.0,
                       "duration is " << scene.duration << " s");
  VANTAGE_THROW_UNLESS(
      scene.dt <= scene.scheduler.period,
      "dt " << scene.dt << " s exceeds the scheduling period " << scene.scheduler.period << " s");
  VANTAGE_THROW_UNLESS(std::isfinite(scene.manoeuvre) && scene.manoeuvre >= 0.0,
                       "manoeuvre is " << scene.manoeuvre);
  Validate(scene.scheduler);
  KinematicState state;
  state.robots = scene.robots;
  state.targets = scene.targets;
  state.rng_state = scene.seed;
  return state;
}

std::pair<KinematicState, KinematicRecord> StepKinematic(const KinematicState& state,
                                                         const KinematicScene& scene) {
  KinematicState next = state;
  KinematicRecord record;
  const double dt = scene.dt;
  if (state.time + 1e-9 >= state.next_schedule) {
    ScheduleResult result =
        Schedule(state.robots, state.targets, scene.region, scene.scheduler, state.memory);
    record.scheduled = true;
    record.decision = result.decision;
    next.assignments = result.decision.assignments;
    next.memory = result.memory;
    next.next_schedule = state.next_schedule + scene.scheduler.period;
    for (const Assignment& a : result.decision.assignments) record.sample.handoffs += a.handoff;
  }

  // Robots: straight to the goal at the speed limit; unassigned robots stop, camera off.
  const size_t n_robots = next.robots.size();
  record.sample.dt = dt;
  record.sample.robot_distance.assign(n_robots, 0.0);
  record.sample.robot_energy.assign(n_robots, 0.0);
  std::vector<const Assignment*> job(n_robots, nullptr);
  for (size_t r = 0; r < n_robots; ++r) {
    for (const Assignment& a : next.assignments) {
      if (a.robot_id == next.robots[r].id) job[r] = &a;
    }
  }
  for (size_t r = 0; r < n_robots; ++r) {
    RobotState& robot = next.robots[r];
    if (robot.charge <= 0.0) {
      job[r] = nullptr;
      continue;
    }
    double moved = 0.0;
    double panned = 0.0;
    if (job[r]) {
      const Vector2 goal(job[r]->goal.x, job[r]->goal.y);
      const Vector2 to_goal = goal - robot.pose.position();
      moved = std::min(to_goal.norm(), robot.max_speed * dt);
      const Vector2 p = moved > 0.0 ? Vector2(robot.pose.position() + moved * to_goal.normalized())
                                    : robot.pose.position();
      // Aim the camera at the group from where the robot now is.
      std::vector<Pose2> group;
      for (int id : job[r]->target_ids) {
        for (const TargetEstimate& t : next.targets) {
          if (t.id == id) group.push_back(t.pose);
        }
      }
      const double aim = group.empty() ? robot.pose.theta : AimAtGroup(p, group).aim;
      panned = std::abs(WrapAngle(aim - robot.pose.theta));
      robot.pose = {p.x(), p.y(), aim};
    }
    const double energy = EnergyDrawn(robot.energy, moved, panned, dt, job[r] != nullptr);
    robot.charge -= energy;
    record.sample.robot_distance[r] = moved;
    record.sample.robot_energy[r] = energy;
  }

  for (TargetEstimate& t : next.targets) {
    MoveTarget(t, scene.region, dt, scene.manoeuvre, next.rng_state);
  }

  // Each target counts once, by its best observing camera.
  record.sample.target_value.assign(next.targets.size(), 0.0);
  record.sample.target_observed.assign(next.targets.size(), false);
  for (size_t r = 0; r < n_robots; ++r) {
    if (!job[r]) continue;
    const Vector2 p = next.robots[r].pose.position();
    for (size_t k = 0; k < next.targets.size(); ++k) {
      const TargetEstimate& t = next.targets[k];
      if (std::find(job[r]->target_ids.begin(), job[r]->target_ids.end(), t.id) ==
          job[r]->target_ids.end()) {
        continue;
      }
      record.sample.target_observed[k] = true;
      record.sample.target_value[k] =
          std::max(record.sample.target_value[k],
                   EvaluateInRegion(p, {t.pose}, scene.scheduler.evaluation, scene.region));
    }
  }
  next.time = state.time + dt;
  record.time = next.time;
  return {next, record};
}

KinematicRun RunKinematic(const KinematicScene& scene) {
  KinematicState state = StartKinematic(scene);
  KinematicRun run;
  MetricsTotals totals =
      MakeTotals(static_cast<int>(scene.targets.size()), static_cast<int>(scene.robots.size()),
                 scene.scheduler.threshold, scene.scheduler.period);
  const int steps = static_cast<int>(std::round(scene.duration / scene.dt));
  for (int i = 0; i < steps; ++i) {
    auto [next, record] = StepKinematic(state, scene);
    totals = Accumulate(std::move(totals), record.sample);
    run.records.push_back(std::move(record));
    state = std::move(next);
  }
  run.summary = Summarize(totals);
  return run;
}

}  // namespace vantage
