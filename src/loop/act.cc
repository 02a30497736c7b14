// The act stage: servo inputs from the estimates and each camera's own view, robot commands.

#include "vantage/core/error.h"
#include "vantage/loop/stages.h"
#include "vantage/model/body_frames.h"

namespace vantage::loop {
namespace {

// The other robots as moving discs for robot i's navigation layer.
std::vector<servo::DiscObstacle> OtherRobots(const LoopSetup& setup, const LoopState& state,
                                             size_t i) {
  std::vector<servo::DiscObstacle> others;
  for (size_t j = 0; j < state.world.robots.size(); ++j) {
    if (j == i) continue;
    servo::DiscObstacle other;
    other.position = state.world.robots[j].base.position();
    other.radius = setup.config.robot_radius;
    other.velocity = state.world.robots[j].velocity_W;
    other.max_acceleration = setup.scenario.robots[j].max_acceleration;
    others.push_back(other);
  }
  return others;
}

// A body that keeps its course as a moving disc: robots keep out of it plus a margin.
servo::DiscObstacle Walker(const LoopSetup& setup, const Vector2& p_W, const Vector2& v_W,
                           double footprint_radius) {
  servo::DiscObstacle walker;
  walker.position = p_W;
  walker.radius = footprint_radius + setup.config.target_margin;
  walker.velocity = v_W;
  walker.max_acceleration = setup.config.target_acceleration;
  walker.gives_way = false;
  return walker;
}

// The bodies robot i's navigation keeps out of: what its proximity sensor reports, and the
// estimated targets it does not report (out of its range or behind a wall), whose discs let the
// robot step aside from walkers early.
void AddTargets(const LoopSetup& setup, const std::vector<TargetEstimate>& estimates,
                const std::vector<sim::ProximityDetection>& near,
                std::vector<servo::DiscObstacle>& others) {
  for (const sim::ProximityDetection& d : near)
    others.push_back(Walker(setup, d.p_W, d.v_W, d.radius));
  for (const TargetEstimate& e : estimates) {
    for (const TargetSpec& spec : setup.scenario.targets) {
      if (spec.id != e.id) continue;
      const double radius = FootprintRadius(spec.body);
      const Vector2 p_W = e.pose.position();
      bool reported = false;
      for (const sim::ProximityDetection& d : near)
        reported |= (d.p_W - p_W).norm() < d.radius + radius;
      if (!reported) others.push_back(Walker(setup, p_W, e.velocity, radius));
    }
  }
}

const Standby* StandbyOf(const Decision& decision, int robot_id) {
  for (const Standby& s : decision.standby) {
    if (s.robot_id == robot_id) return &s;
  }
  return nullptr;
}

// The goal of a robot tracking `job`: the scheduler's camera goal, the estimates of its group
// and of the targets it keeps watching during a handover, and the aim point at their centroid
// (the goal's position when none is estimated). A robot that only watches holds its goal.
servo::ServoGoal TrackingGoal(const LoopSetup& setup, const Assignment& job,
                              const std::vector<TargetEstimate>& estimates) {
  servo::ServoGoal goal;
  goal.camera_goal = job.goal;
  goal.meet = job.meet;
  const std::vector<int> watch = WatchList(job);
  Vector2 centroid = Vector2::Zero();
  int n = 0;
  for (int id : watch) {
    for (const TargetEstimate& e : estimates) {
      if (e.id != id) continue;
      if (!job.target_ids.empty())
        goal.targets.push_back(servo::GoalTarget{id, e.pose, e.velocity});
      centroid += e.pose.position();
      ++n;
    }
  }
  goal.aim_W = n > 0 ? Vector2(centroid / n) : job.goal.position();
  goal.aim_height = watch.empty() ? 1.0 : setup.aim_height.at(watch[0]);
  return goal;
}

}  // namespace

std::optional<servo::VisualMeasurement> GroupMeasurement(
    const LoopSetup& setup, const std::vector<int>& group, const CameraFrame& frame,
    const std::vector<TargetEstimate>& estimates, const Eigen::Isometry3d& X_WC) {
  if (!frame.captured) return std::nullopt;
  Vector2 sum = Vector2::Zero();
  int points = 0;
  double depth = 0.0;
  std::optional<Eigen::Isometry3d> X_CG;
  int seen_id = 0;
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  for (int id : group) {
    std::optional<Eigen::Isometry3d> pose;
    for (const auto& [target_id, X] : frame.seen) {
      if (target_id == id) pose = X;
    }
    const double height = setup.aim_height.at(id);
    Eigen::Vector3d p_C;
    if (pose) {
      p_C = *pose * Eigen::Vector3d(0.0, 0.0, height);
      if (p_C.z() <= 0.05) continue;
      if (!X_CG) {
        X_CG = *pose;
        seen_id = id;
      }
    } else {
      // Out of the frame or hidden: the estimate keeps it in the aim, so that centring the
      // members in view does not turn the others out of it for good.
      const Pose2* estimate = EstimateOf(estimates, id);
      if (estimate == nullptr) continue;
      p_C = X_CW * Eigen::Vector3d(estimate->x, estimate->y, height);
      if (p_C.z() <= 0.05) return std::nullopt;  // behind: turn toward the estimates (search)
    }
    sum += Vector2(p_C.x() / p_C.z(), p_C.y() / p_C.z());
    depth += p_C.z();
    ++points;
  }
  if (!X_CG) return std::nullopt;
  servo::VisualMeasurement m;
  m.target_id = seen_id;
  m.center = sum / points;
  m.depth = depth / points;
  if (seen_id == group[0]) m.X_CG = X_CG;
  return m;
}

sim::RobotCommand ToRobotCommand(int robot_id, const servo::ServoCommand& command) {
  sim::RobotCommand rc;
  rc.robot_id = robot_id;
  rc.velocity_W = command.velocity_W;
  rc.forward_speed = command.forward_speed;
  rc.turn_rate = command.turn_rate;
  rc.pan_rate = command.pan_rate;
  rc.camera_on = command.camera_on;
  return rc;
}

ActOutput Act(const LoopSetup& setup, const LoopState& state,
              const std::vector<TargetEstimate>& estimates, const SenseOutput& sensed,
              const std::vector<Eigen::Isometry3d>& X_WC) {
  const size_t n = setup.scenario.robots.size();
  const std::vector<CameraFrame>& frames = sensed.frames;
  VANTAGE_THROW_UNLESS(frames.size() == n && X_WC.size() == n && sensed.proximity.size() == n,
                       "act: " << frames.size() << " frames, " << sensed.proximity.size()
                               << " proximity scans and " << X_WC.size() << " camera poses for "
                               << n << " robots");
  ActOutput out;
  out.servo = state.servo;
  out.command = state.command;
  for (size_t i = 0; i < n; ++i) {
    const RobotSpec& spec = setup.scenario.robots[i];
    const sim::RobotWorldState& r = state.world.robots[i];
    servo::ServoInput in;
    in.base = r.base;
    in.pan = r.pan;
    in.velocity_W = r.velocity_W;
    in.forward_speed = r.forward_speed;
    in.others = OtherRobots(setup, state, i);
    AddTargets(setup, estimates, sensed.proximity[i], in.others);
    const Assignment* job = state.decided ? AssignmentOf(state.decision, spec.id) : nullptr;
    if (r.charge <= 0.0 || !state.decided) {
      in.mode = servo::ServoMode::kIdle;  // empty, or surveying until the first decision
    } else if (!job) {
      in.mode = servo::ServoMode::kReleased;
      const Standby* wait = StandbyOf(state.decision, spec.id);
      if (wait != nullptr && wait->move) in.standby = wait->p_W;
    } else {
      in.mode = servo::ServoMode::kTrack;
      in.goal = TrackingGoal(setup, *job, estimates);
      in.measurement = GroupMeasurement(setup, WatchList(*job), frames[i], estimates, X_WC[i]);
    }
    const servo::ServoOutput step =
        servo::ServoStep(setup.servo, spec, setup.scenario.region, state.servo[i], in, setup.dt);
    out.servo[i] = step.next;
    servo::ServoCommand command = step.command;
    if (!state.decided && r.charge > 0.0) {  // survey before the first decision
      command.camera_on = true;
      command.frame_rate = setup.scenario.frame_rate;
    }
    const Standby* wait = job ? nullptr : StandbyOf(state.decision, spec.id);
    if (state.decided && wait != nullptr && !wait->watching) {  // another camera covers it
      command.camera_on = false;
      command.frame_rate = 0.0;
    }
    out.command[i] = command;
    out.robot_commands.push_back(ToRobotCommand(spec.id, command));
  }
  return out;
}

}  // namespace vantage::loop
