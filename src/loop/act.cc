// The act stage: servo inputs from the estimates and each camera's own view, robot commands.

#include <cmath>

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
// and of the targets it keeps watching during a handover, and the aim point at the centroid of
// its group's estimates (of the watched targets' when none of the group is estimated, the
// goal's position when none is). A robot that only watches holds its goal.
servo::ServoGoal TrackingGoal(const LoopSetup& setup, const Assignment& job,
                              const std::vector<TargetEstimate>& estimates, bool on_the_way) {
  servo::ServoGoal goal;
  goal.camera_goal = job.goal;
  goal.meet = job.meet;
  const std::vector<int> watch = WatchList(job);
  for (int id : watch) {
    const TargetEstimate* e = nullptr;
    for (const TargetEstimate& candidate : estimates) {
      if (candidate.id == id) e = &candidate;
    }
    if (e != nullptr && !job.target_ids.empty())
      goal.targets.push_back(servo::GoalTarget{id, e->pose, e->velocity});
  }
  // In the image the watched targets join the aim where they fit (GroupMeasurement).
  const auto centroid_of = [&](const std::vector<int>& ids, int& n) {
    Vector2 sum = Vector2::Zero();
    for (int id : ids) {
      const Pose2* e = EstimateOf(estimates, id);
      if (e == nullptr) continue;
      sum += e->position();
      ++n;
    }
    return n > 0 ? Vector2(sum / n) : Vector2(job.goal.position());
  };
  int n = 0;
  Vector2 centroid = on_the_way ? Vector2::Zero() : centroid_of(job.target_ids, n);
  if (n == 0) centroid = centroid_of(job.watching, n);
  goal.aim_W = centroid;
  goal.aim_height = watch.empty() ? 1.0 : setup.aim_height.at(watch[0]);
  return goal;
}

// A target's aim point in the camera frame C: measured when the camera sees it, else projected
// from its estimate with the camera pose.
struct AimPoint {
  Eigen::Vector3d p_C;                    // m, in C
  std::optional<Eigen::Isometry3d> X_CG;  // the measured pose, when seen
};

// Where `id`'s aim point is in C: none when it is neither seen nor estimated, or seen behind
// the camera. `behind` is set when only its estimate is known and that lies behind the camera.
std::optional<AimPoint> AimPointOf(const LoopSetup& setup, int id, const CameraFrame& frame,
                                   const std::vector<TargetEstimate>& estimates,
                                   const Eigen::Isometry3d& X_CW, bool& behind) {
  const double height = setup.aim_height.at(id);
  for (const auto& [target_id, X] : frame.seen) {
    if (target_id != id) continue;
    AimPoint a{X * Eigen::Vector3d(0.0, 0.0, height), X};
    if (a.p_C.z() <= 0.05) return std::nullopt;
    return a;
  }
  const Pose2* estimate = EstimateOf(estimates, id);
  if (estimate == nullptr) return std::nullopt;
  AimPoint a{X_CW * Eigen::Vector3d(estimate->x, estimate->y, height), std::nullopt};
  if (a.p_C.z() <= 0.05) {
    behind = true;
    return std::nullopt;
  }
  return a;
}

// Whether the camera can centre `points` (their mean on the axis) and keep each inside the
// horizontal field of view, with a margin so that a tag at the edge stays whole.
bool FitsTheView(const std::vector<AimPoint>& points, double fov) {
  constexpr double kUsableFraction = 0.8;  // of the half-width: a 0.2 m tag at 2 m is 10% of it
  const double half = kUsableFraction * std::tan(0.5 * fov);
  double mean = 0.0;
  for (const AimPoint& a : points) mean += a.p_C.x() / a.p_C.z();
  mean /= static_cast<double>(points.size());
  for (const AimPoint& a : points) {
    if (std::abs(a.p_C.x() / a.p_C.z() - mean) > half) return false;
  }
  return true;
}

}  // namespace

std::optional<servo::VisualMeasurement> GroupMeasurement(
    const LoopSetup& setup, const std::vector<int>& group, const std::vector<int>& watching,
    const CameraFrame& frame, const std::vector<TargetEstimate>& estimates,
    const Eigen::Isometry3d& X_WC) {
  if (!frame.captured) return std::nullopt;
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  std::vector<AimPoint> points;
  std::vector<int> ids;
  bool behind = false;
  for (int id : group) {
    // Members out of the frame or hidden count through their estimates, so that centring the
    // members in view does not turn the others out of it for good.
    const std::optional<AimPoint> a = AimPointOf(setup, id, frame, estimates, X_CW, behind);
    if (behind) return std::nullopt;  // turn toward the estimates (search)
    if (a) {
      points.push_back(*a);
      ids.push_back(id);
    }
  }
  for (int id : watching) {
    // A target handed over is kept in view only where that keeps the group in view.
    bool ignored = false;
    const std::optional<AimPoint> a = AimPointOf(setup, id, frame, estimates, X_CW, ignored);
    if (!a) continue;
    points.push_back(*a);
    if (!FitsTheView(points, setup.fov)) {
      points.pop_back();
      continue;
    }
    ids.push_back(id);
  }
  size_t first_seen = points.size();
  for (size_t k = 0; k < points.size() && first_seen == points.size(); ++k) {
    if (points[k].X_CG) first_seen = k;
  }
  if (first_seen == points.size()) return std::nullopt;
  servo::VisualMeasurement m;
  m.target_id = ids[first_seen];
  Vector2 sum = Vector2::Zero();
  double depth = 0.0;
  for (const AimPoint& a : points) {
    sum += Vector2(a.p_C.x() / a.p_C.z(), a.p_C.y() / a.p_C.z());
    depth += a.p_C.z();
  }
  m.center = sum / static_cast<double>(points.size());
  m.depth = depth / static_cast<double>(points.size());
  if (!group.empty() && m.target_id == group[0]) m.X_CG = points[first_seen].X_CG;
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
      // On its way to a new group it cannot see yet, a camera that hands targets over aims at
      // them (make before break, as the scheduler kept the watch).
      const bool on_the_way = !job->watching.empty() && !job->target_ids.empty() &&
                              OutOfViewOfGroup(r.base.position(), job->target_ids, estimates,
                                               setup.scenario.region, setup.scheduler);
      in.goal = TrackingGoal(setup, *job, estimates, on_the_way);
      in.measurement = GroupMeasurement(setup, on_the_way ? std::vector<int>{} : job->target_ids,
                                        job->watching, frames[i], estimates, X_WC[i]);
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
