// The balanced policy's stages beyond the paper's.

#include "balanced.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "vantage/model/energy.h"

namespace vantage {

double InterceptTime(const Vector2& p_R, double speed, const Vector2& p_0,
                     const Vector2& velocity) {
  // |p_0 + velocity t - p_R| = speed t: a t^2 + b t + c = 0 with the smallest root t >= 0.
  const Vector2 d = p_0 - p_R;
  const double c = d.squaredNorm();
  if (c <= 0.0) return 0.0;
  const double a = velocity.squaredNorm() - speed * speed;
  const double b = 2.0 * d.dot(velocity);
  const double inf = std::numeric_limits<double>::infinity();
  if (std::abs(a) < 1e-12) return b < 0.0 ? -c / b : inf;
  const double discriminant = b * b - 4.0 * a * c;
  if (discriminant < 0.0) return inf;
  const double root = std::sqrt(discriminant);
  const double t1 = (-b - root) / (2.0 * a);
  const double t2 = (-b + root) / (2.0 * a);
  double best = inf;
  for (double t : {t1, t2}) {
    if (t >= 0.0) best = std::min(best, t);
  }
  return best;
}

bool OutOfViewOfGroup(const Vector2& p_W, const std::vector<int>& group,
                      const std::vector<TargetEstimate>& targets, const Region& region,
                      const SchedulerConfig& config) {
  std::vector<Pose2> poses;
  for (const TargetEstimate& t : targets) {
    if (std::count(group.begin(), group.end(), t.id)) poses.push_back(t.pose);
  }
  return poses.empty() ||
         EvaluateInRegion(p_W, poses, config.evaluation, region) < config.handover_floor;
}

namespace balanced {

std::vector<Pose2> PosesOf(const std::vector<int>& members,
                           const std::vector<TargetEstimate>& targets) {
  std::vector<Pose2> poses;
  for (int m : members) poses.push_back(targets[m].pose);
  return poses;
}

namespace {

// The weight of a target: the targets served now keep their cameras (a change costs travel
// without a view); a target left out for max_unserved overrides everything when `overdue`
// counts (a robot can get it a good view within max_unserved).
double Weight(const TargetEstimate& target, const SchedulerConfig& config,
              const SchedulerMemory& memory, bool overdue) {
  constexpr double kServedBonus = 0.5;
  constexpr double kSearchedWeight = 0.5;
  const double seen = target.searched ? kSearchedWeight : 1.0;
  const int id = target.id;
  const auto it = memory.unserved.find(id);
  if (overdue && it != memory.unserved.end() && it->second >= config.max_unserved - 1e-9) {
    return 100.0 * seen;
  }
  return (memory.observer_of_target.count(id) > 0 ? 1.0 + kServedBonus : 1.0) * seen;
}

// The weighted sum of the members' evaluations from the group's optimum; -1 when no position
// sees them all.
double GroupValue(const TargetGroup& group, const std::vector<TargetEstimate>& targets,
                  const Region& region, const SchedulerConfig& config,
                  const SchedulerMemory& memory, bool overdue = false) {
  if (group.placement.value <= 0.0) return -1.0;
  double sum = 0.0;
  for (int m : group.members) {
    sum += Weight(targets[m], config, memory, overdue) *
           EvaluateInRegion(group.placement.p_WC, {targets[m].pose}, config.evaluation, region);
  }
  return sum;
}

Vector2 MeanVelocity(const TargetGroup& group, const std::vector<TargetEstimate>& targets) {
  Vector2 velocity = Vector2::Zero();
  for (int m : group.members) velocity += targets[m].velocity;
  return velocity / static_cast<double>(std::max<size_t>(group.members.size(), 1));
}

}  // namespace

std::vector<int> IdsOf(const std::vector<int>& members,
                       const std::vector<TargetEstimate>& targets) {
  std::vector<int> ids;
  for (int m : members) ids.push_back(targets[m].id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::vector<Pose2> PredictedPoses(const std::vector<int>& members,
                                  const std::vector<TargetEstimate>& targets, double t,
                                  const Region& region) {
  std::vector<Pose2> poses;
  for (int m : members) {
    Pose2 p = targets[m].pose;
    const Vector2 ahead = p.position() + t * targets[m].velocity;
    if (IsFree(region, ahead)) {  // a prediction into a wall or out of the region is not used
      p.x = ahead.x();
      p.y = ahead.y();
    }
    poses.push_back(p);
  }
  return poses;
}

namespace {

// Where the group's optimum will be `t` seconds ahead: the present optimum moved with the
// group's mean velocity (a new search per step would cost a placement search each).
Vector2 OptimumAt(const TargetGroup& group, const Vector2& velocity, double t) {
  return group.placement.p_WC + t * velocity;
}

// See MeetLead: from p_R to an optimum now at `optimum`.
double LeadFrom(const Vector2& p_R, double speed, const Vector2& optimum, const Vector2& velocity,
                const SchedulerConfig& config) {
  double lead = InterceptTime(p_R, speed, optimum, velocity);
  if (!std::isfinite(lead)) lead = (p_R - optimum).norm() / speed;
  return std::min(lead, config.max_prediction);
}

// The goal of a robot at p_R at plan time t: the optimum then (pursue), where it will be when the
// robot gets there (meet at the intercept), or a point fixed at the plan's start (`fixed`: where
// the optimum will be `later` s after the intercept, or where the robot stands when it waits)
// until the optimum gets there, then the optimum.
Vector2 GoalOf(Law law, double later, const Vector2& fixed, const Vector2& p_R, double speed,
               const TargetGroup& group, const Vector2& velocity, double t,
               const SchedulerConfig& config) {
  const Vector2 now = OptimumAt(group, velocity, t);
  if (law == Law::kPursue) return now;
  if (law == Law::kWait || later > 0.0) return (fixed - now).dot(velocity) > 0.0 ? fixed : now;
  return OptimumAt(group, velocity, t + LeadFrom(p_R, speed, now, velocity, config));
}

ViewPlan Simulate(Law law, double later, const RobotState& robot, const TargetGroup& group,
                  const GroupForecast& forecast, const Region& region,
                  const SchedulerConfig& config) {
  const double speed = robot.max_speed;
  const double dt = forecast.dt;
  const size_t steps = forecast.poses.size() - 1;
  ViewPlan plan;
  plan.law = law;
  plan.later = later;
  Vector2 p_R = robot.pose.position();
  const double lead =
      std::min(LeadFrom(p_R, speed, group.placement.p_WC, forecast.velocity, config) + later,
               config.max_prediction);
  const Vector2 fixed = law == Law::kWait ? p_R : OptimumAt(group, forecast.velocity, lead);
  for (size_t k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const double e = EvaluateInRegion(p_R, forecast.poses[k], config.evaluation, region);
    const double weight = (k == 0 || k == steps ? 0.5 : 1.0) * dt;  // trapezoid rule
    plan.view += weight * e;
    plan.lost += weight * std::max(forecast.ideal[k] - e, 0.0);
    if (e >= forecast.good && !std::isfinite(plan.first_good)) plan.first_good = t;
    if (k == steps) break;
    const Vector2 to =
        GoalOf(law, later, fixed, p_R, speed, group, forecast.velocity, t, config) - p_R;
    const double move = std::min(speed * dt, to.norm());
    if (move > 0.0) {
      const Vector2 next = p_R + move * to.normalized();
      if (!IsFree(region, next)) continue;  // the planner does not route; a wall ends the drive
      p_R = next;
      plan.travel += move;
    }
  }
  return plan;
}

}  // namespace

GroupForecast Forecast(const TargetGroup& group, const std::vector<TargetEstimate>& targets,
                       const Region& region, const SchedulerConfig& config) {
  constexpr double kPlanStep = 0.25;  // s; the evaluation's scale (sigma) is crossed in ~1 step
  GroupForecast forecast;
  forecast.good = std::min(config.threshold, 0.9 * group.placement.value);
  forecast.velocity = MeanVelocity(group, targets);
  const int steps = std::max(1, static_cast<int>(std::ceil(config.plan_horizon / kPlanStep)));
  forecast.dt = config.plan_horizon / steps;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * forecast.dt;
    std::vector<Pose2> poses =
        PredictedPoses(group.members, targets, std::min(t, config.max_prediction), region);
    // What a camera at the moving optimum would see: a group coming apart loses view whoever
    // serves it, and that is not the robot's loss.
    forecast.ideal.push_back(
        EvaluateInRegion(OptimumAt(group, forecast.velocity, t), poses, config.evaluation, region));
    forecast.poses.push_back(std::move(poses));
  }
  forecast.drift.assign(group.members.size(), 0.0);
  for (int m : group.members)
    forecast.front.push_back(UnitVector(targets[m].pose.theta + config.evaluation.view_angle));
  for (size_t k = 0; k <= static_cast<size_t>(steps); ++k) {
    const double weight = (k == 0 || k == static_cast<size_t>(steps) ? 0.5 : 1.0) * forecast.dt;
    forecast.ideal_view += weight * forecast.ideal[k];
    for (size_t m = 0; m < group.members.size(); ++m) {
      const Vector2 moved = forecast.poses[k][m].position() - forecast.poses[0][m].position();
      forecast.drift[m] = std::max(forecast.drift[m], moved.norm());
    }
  }
  return forecast;
}

ViewPlan PlanView(const RobotState& robot, const TargetGroup& group, const GroupForecast& forecast,
                  const Region& region, const SchedulerConfig& config) {
  ViewPlan best = Simulate(Law::kPursue, 0.0, robot, group, forecast, region, config);
  if (config.max_prediction <= 0.0) return best;
  const auto consider = [&best](const ViewPlan& plan) {
    if (plan.lost < best.lost - 1e-9) best = plan;
  };
  // Meeting the group ahead must earn its longer drive. A group faster than the robot is also
  // met later or waited for (it cannot be kept up with, so the view from ahead of it is the one
  // there is); a slower one is not: the plan would lean on the prediction seconds further out
  // for little, and a walker that stops at a wall leaves a robot waiting ahead with no view.
  consider(Simulate(Law::kMeet, 0.0, robot, group, forecast, region, config));
  if (forecast.velocity.norm() > robot.max_speed) {
    for (double later : {2.0, 4.0})
      consider(Simulate(Law::kMeet, later, robot, group, forecast, region, config));
    consider(Simulate(Law::kWait, 0.0, robot, group, forecast, region, config));
  }
  return best;
}

TargetGroup AtMaximum(const TargetGroup& group, size_t k) {
  TargetGroup at = group;
  if (k == 0 || k >= group.placement.maxima.size()) return at;
  const LocalMaximum& m = group.placement.maxima[k];
  at.placement.p_WC = m.p_WC;
  at.placement.aim = m.aim;
  at.placement.value = m.value;
  return at;
}

size_t NearestMaximum(const RobotState& robot, const TargetGroup& group) {
  // The nearest: near-equal by value, they differ in the drive, and a robot on its way to one
  // stays nearest to it, where the plans' order can swap from one decision to the next as the
  // group moves.
  const Vector2 p_R = robot.pose.position();
  const std::vector<LocalMaximum>& maxima = group.placement.maxima;
  size_t nearest = 0;
  for (size_t k = 1; k < maxima.size(); ++k) {
    if ((maxima[k].p_WC - p_R).norm() < (maxima[nearest].p_WC - p_R).norm() - 1e-9) nearest = k;
  }
  return nearest;
}

double ArrivalTime(const TargetGroup& group, const std::vector<RobotState>& robots,
                   const SchedulerConfig& config, size_t rank) {
  std::vector<double> times;
  for (const RobotState& r : robots) {
    times.push_back((r.pose.position() - group.placement.p_WC).norm() / r.max_speed);
  }
  if (rank >= times.size()) return config.max_prediction;
  std::nth_element(times.begin(), times.begin() + static_cast<std::ptrdiff_t>(rank), times.end());
  return std::min(times[rank], config.max_prediction);
}

bool LastsUntil(const TargetGroup& group, const std::vector<TargetEstimate>& targets, double t,
                double floor, const Region& region, const SchedulerConfig& config) {
  PlacementOptions options = config.placement;
  options.value_floor = floor;
  const Placement later = OptimalPlacement(PredictedPoses(group.members, targets, t, region),
                                           config.evaluation, region, options);
  return later.unique && later.value >= floor;
}

std::vector<TargetGroup> HoldGroups(const std::vector<TargetGroup>& groups,
                                    const std::vector<TargetEstimate>& targets,
                                    const std::vector<RobotState>& available, const Region& region,
                                    const SchedulerConfig& config, const SchedulerMemory& memory) {
  const int robots = static_cast<int>(available.size());
  if (memory.groups.empty() || config.hold_time <= 0.0) return groups;
  std::vector<std::vector<int>> now;
  for (const TargetGroup& g : groups) now.push_back(IdsOf(g.members, targets));
  std::sort(now.begin(), now.end());
  // A target that is dropped or found does not undo the other groups: the last groups are held
  // over the targets still here, and the new targets are grouped among themselves as `groups`
  // groups them.
  std::set<int> ids_now, ids_before;
  for (const TargetEstimate& t : targets) ids_now.insert(t.id);
  for (const auto& g : memory.groups) ids_before.insert(g.begin(), g.end());
  std::vector<std::vector<int>> before;
  for (const std::vector<int>& g : memory.groups) {
    std::vector<int> here;
    for (int id : g) {
      if (ids_now.count(id) > 0) here.push_back(id);
    }
    if (!here.empty()) before.push_back(std::move(here));
  }
  for (const std::vector<int>& g : now) {
    std::vector<int> fresh;
    for (int id : g) {
      if (ids_before.count(id) == 0) fresh.push_back(id);
    }
    if (!fresh.empty()) before.push_back(std::move(fresh));
  }
  std::sort(before.begin(), before.end());
  if (now == before) return groups;
  // Not held when the new groups fit the team and the old did not.
  const bool fits_now = static_cast<int>(groups.size()) <= robots;
  if (fits_now && static_cast<int>(before.size()) > robots) return groups;
  const int change = static_cast<int>(groups.size()) - static_cast<int>(before.size());
  const bool reversal = change != 0 && memory.last_count_change != 0 &&
                        (change > 0 ? 1 : -1) != memory.last_count_change;
  const bool held = memory.since_change < config.hold_time - 1e-9 ||
                    (reversal && memory.since_count_change < 2.0 * config.hold_time - 1e-9);
  if (!held) return groups;
  std::vector<TargetGroup> kept;
  for (const std::vector<int>& ids : before) {
    TargetGroup g;
    for (size_t k = 0; k < targets.size(); ++k) {
      if (std::binary_search(ids.begin(), ids.end(), targets[k].id)) {
        g.members.push_back(static_cast<int>(k));
      }
    }
    g.placement =
        OptimalPlacement(PosesOf(g.members, targets), config.evaluation, region, config.placement);
    const double floor = config.threshold - config.hold_margin;
    if (g.placement.value < floor) return groups;
    // A group that will have come apart by the time a second camera could get there is not
    // held: the split must start now for that camera to arrive in time.
    if (g.members.size() > 1 && config.max_prediction > 0.0 &&
        !LastsUntil(g, targets, ArrivalTime(g, available, config, 1), floor, region, config)) {
      return groups;
    }
    kept.push_back(std::move(g));
  }
  return kept;
}

std::vector<TargetGroup> FitToTeam(std::vector<TargetGroup> groups,
                                   const std::vector<TargetEstimate>& targets, int robots,
                                   const Region& region, const SchedulerConfig& config,
                                   const SchedulerMemory& memory) {
  std::vector<double> value;
  for (const TargetGroup& g : groups) {
    value.push_back(GroupValue(g, targets, region, config, memory));
  }
  while (static_cast<int>(groups.size()) > std::max(robots, 0)) {
    // The merge whose camera sees its members better than either group's camera sees its own:
    // with fewer robots than groups one of them would go without.
    double best_gain = 0.0;
    size_t best_g = 0;
    size_t best_h = 0;
    TargetGroup best_union;
    double best_union_value = 0.0;
    for (size_t g = 0; g < groups.size(); ++g) {
      for (size_t h = g + 1; h < groups.size(); ++h) {
        TargetGroup u;
        std::merge(groups[g].members.begin(), groups[g].members.end(), groups[h].members.begin(),
                   groups[h].members.end(), std::back_inserter(u.members));
        u.placement = OptimalPlacement(PosesOf(u.members, targets), config.evaluation, region,
                                       config.placement);
        // Only a camera that sees the merged group nearly as well as the threshold asks is one
        // camera for both, not a camera for one of them.
        if (u.placement.value < config.threshold - config.hold_margin) continue;
        const double merged = GroupValue(u, targets, region, config, memory);
        const double gain = merged - std::max(value[g], value[h]);
        if (gain > best_gain) {
          best_gain = gain;
          best_g = g;
          best_h = h;
          best_union = std::move(u);
          best_union_value = merged;
        }
      }
    }
    if (best_gain <= 0.0) break;
    groups[best_g] = std::move(best_union);
    value[best_g] = best_union_value;
    groups.erase(groups.begin() + static_cast<long>(best_h));
    value.erase(value.begin() + static_cast<long>(best_h));
  }
  return groups;
}

double ServeBenefit(const TargetGroup& group, const ViewPlan& plan,
                    const std::vector<TargetEstimate>& targets, const Region& region,
                    const SchedulerConfig& config, const SchedulerMemory& memory) {
  const bool in_reach = plan.first_good <= config.max_unserved;
  const double ideal = plan.view + plan.lost;  // the view of a camera at the moving optimum (s)
  const double share = ideal > 0.0 ? std::min(plan.view / ideal, 1.0) : 0.0;
  return std::max(GroupValue(group, targets, region, config, memory, in_reach), 0.0) * share *
         config.max_unserved / config.period;
}

double MeetLead(const RobotState& robot, const TargetGroup& group,
                const std::vector<TargetEstimate>& targets, const SchedulerConfig& config) {
  // A robot within sigma of an optimum that moves away from it already has most of the
  // optimum's view and pursues it (the servo then carries the goal along with the group). Met
  // ahead instead, it would wait at rest for the group at a point just ahead, or, at nearly equal
  // speeds, at an intercept far off, and fall behind once the group gets there.
  const Vector2 velocity = MeanVelocity(group, targets);
  const Vector2 d = group.placement.p_WC - robot.pose.position();
  if (d.dot(velocity) > 0.0 && d.norm() <= config.evaluation.sigma) return 0.0;
  return LeadFrom(robot.pose.position(), robot.max_speed, group.placement.p_WC, velocity, config);
}

bool RecentlyHandedOver(const std::vector<int>& ids, const SchedulerMemory& memory,
                        const SchedulerConfig& config) {
  for (int id : ids) {
    const auto it = memory.since_handoff.find(id);
    if (it != memory.since_handoff.end() && it->second < config.hold_time - 1e-9) return true;
  }
  return false;
}

namespace {
constexpr double kUnreachableCost = 1e12;
constexpr double kMaxBatteryTerm = 1e6;
constexpr double kNoView = 1e-3;  // s of full view over a plan: next to nothing
}  // namespace

double InterceptCost(const RobotState& robot, const TargetGroup& group, const ViewPlan& plan,
                     const std::vector<TargetEstimate>& targets, const Region& region,
                     bool incumbent, const SchedulerConfig& config) {
  const double distance = (robot.pose.position() - group.placement.p_WC).norm();
  const double trip_energy = EnergyDrawn(robot.energy, plan.travel, 0.0,
                                         plan.travel / robot.max_speed, /*camera_on=*/true);
  if (trip_energy >= robot.charge) return kUnreachableCost + distance;
  const double battery = std::min(
      robot.energy.capacity / robot.charge - 1.0 + trip_energy / robot.charge, kMaxBatteryTerm);
  // An observer that has a good view of its group from where it stands keeps it, unless its
  // battery says otherwise: hold_time seconds of view are worth more than any gain elsewhere,
  // which stops swaps and ping-pong handoffs while views are good.
  if (incumbent && EvaluateInRegion(robot.pose.position(), PosesOf(group.members, targets),
                                    config.evaluation, region) >= config.threshold) {
    return config.battery_weight * battery - config.hold_time / config.period;
  }
  // The view lost over the plan against a camera at the optimum; robots that see next to
  // nothing in it also pay their straight drive, so they rank by distance.
  double lost = plan.lost;
  if (plan.view < kNoView) lost += group.placement.value * distance / robot.max_speed;
  return lost / config.period + config.battery_weight * battery +
         (incumbent ? 0.0 : config.handoff_margin / config.period);
}

double InterceptCostBound(const RobotState& robot, const TargetGroup& group,
                          const GroupForecast& forecast, const SchedulerConfig& config) {
  if (robot.charge <= 0.0) return kUnreachableCost;
  const Vector2 p_R = robot.pose.position();
  const double d_opt = config.evaluation.d_opt;
  const double sigma = config.evaluation.sigma;
  const size_t steps = forecast.poses.size() - 1;
  const double horizon = robot.max_speed * static_cast<double>(steps) * forecast.dt;
  bool far = false;  // from a member at every step: then E stays below exp(-32)
  for (size_t m = 0; m < forecast.drift.size() && !far; ++m) {
    const double r = (forecast.poses[0][m].position() - p_R).norm();
    far = r - forecast.drift[m] - horizon - d_opt > 8.0 * sigma;
  }
  double lost = far ? forecast.ideal_view : 0.0;
  double view = 0.0;  // at most the plan's
  for (size_t k = 0; k <= steps && !far; ++k) {
    const double reach = robot.max_speed * static_cast<double>(k) * forecast.dt;
    double most = 1.0;  // of E at step k
    for (size_t m = 0; m < forecast.poses[k].size(); ++m) {
      const Vector2 to_robot = p_R - forecast.poses[k][m].position();
      const double r = to_robot.norm();
      const double z = std::max({0.0, r - reach - d_opt, d_opt - r - reach}) / sigma;
      // exp(-32) is below the bound's margin.
      if (z > 8.0) {
        most = 0.0;
        break;
      }
      most *= std::exp(-0.5 * z * z);
      if (r <= reach) continue;
      // E_facing = (1 + cos delta) / 2, delta the angle between the target's front and the
      // direction to the camera; seen from the target, the disc spans alpha either side of the
      // direction to the robot (sin alpha = reach / r), so delta >= theta - alpha, theta the
      // angle between the front and that direction.
      const double cos_theta = to_robot.dot(forecast.front[m]) / r;
      const double cos_alpha = std::sqrt(std::max(0.0, 1.0 - (reach / r) * (reach / r)));
      if (cos_theta >= cos_alpha) continue;
      const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
      const double cos_delta = cos_theta * cos_alpha + sin_theta * (reach / r);
      most *= 0.5 * (1.0 + cos_delta);
    }
    const double weight = (k == 0 || k == steps ? 0.5 : 1.0) * forecast.dt;
    lost += weight * std::max(forecast.ideal[k] - most, 0.0);
    view += weight * most;
  }
  if (view + 1e-9 < kNoView) {  // the margin covers the steps cut off at exp(-32)
    // InterceptCost's straight drive, to the nearest of the maxima the robot might serve.
    double drive = group.placement.value * (p_R - group.placement.p_WC).norm();
    for (const LocalMaximum& m : group.placement.maxima)
      drive = std::min(drive, m.value * (p_R - m.p_WC).norm());
    lost += drive / robot.max_speed;
  }
  const double battery = std::min(robot.energy.capacity / robot.charge - 1.0, kMaxBatteryTerm);
  // Less a margin for rounding: the bound must never exceed the cost it bounds.
  return lost / config.period + config.battery_weight * battery +
         config.handoff_margin / config.period - 1e-9;
}

void MakeBeforeBreak(const std::vector<RobotState>& robots,
                     const std::vector<TargetEstimate>& targets, const Region& region,
                     const SchedulerConfig& config, const SchedulerMemory& memory,
                     Decision& decision, SchedulerMemory& next) {
  next.handovers.clear();
  if (config.handover_time <= 0.0) return;
  auto robot_of = [&](int id) -> const RobotState* {
    for (const RobotState& r : robots) {
      if (r.id == id && r.charge > 0.0) return &r;
    }
    return nullptr;
  };
  auto value_from = [&](const RobotState& r, const Pose2& target) {
    return EvaluateInRegion(r.pose.position(), {target}, config.evaluation, region);
  };
  // What the new camera sees of the target now: nothing while it looks elsewhere (a pan that
  // must still turn round is no view yet), else its E from where it stands.
  auto value_now = [&](const RobotState& r, const Pose2& target) {
    const Vector2 to_target = target.position() - r.pose.position();
    const double off = std::abs(WrapAngle(std::atan2(to_target.y(), to_target.x()) - r.pose.theta));
    if (config.evaluation.fov > 0.0 && off > 0.5 * config.evaluation.fov) return 0.0;
    return value_from(r, target);
  };
  const std::vector<Assignment> assigned = decision.assignments;
  for (const Assignment& a : assigned) {
    for (int id : a.target_ids) {
      // A handover in progress goes on, also when the new camera changes again before it has a
      // view (the old camera is the one that has one); a new one starts when the observer changes.
      int from_id = 0;
      double elapsed = 0.0;
      const auto ongoing = memory.handovers.find(id);
      const auto old = memory.observer_of_target.find(id);
      if (ongoing != memory.handovers.end() && ongoing->second.from_robot != a.robot_id) {
        from_id = ongoing->second.from_robot;
        elapsed = ongoing->second.elapsed;
      } else if (old != memory.observer_of_target.end() && old->second != a.robot_id) {
        from_id = old->second;
      } else {
        continue;
      }
      const RobotState* from = robot_of(from_id);
      const RobotState* to = robot_of(a.robot_id);
      if (from == nullptr || to == nullptr || elapsed >= config.handover_time) continue;
      const Pose2* pose = nullptr;
      for (const TargetEstimate& t : targets) {
        if (t.id == id) pose = &t.pose;
      }
      const double e_from = value_from(*from, *pose);
      if (e_from < config.handover_floor || value_now(*to, *pose) >= e_from) continue;
      // The old camera keeps the target: alone where it stands when it has nothing else, or
      // together with its new group when one position still sees both.
      auto job = std::find_if(decision.assignments.begin(), decision.assignments.end(),
                              [&](const Assignment& b) { return b.robot_id == from->id; });
      if (job == decision.assignments.end()) {
        Assignment watch;
        watch.robot_id = from->id;
        watch.watching = {id};
        watch.goal = {from->pose.x, from->pose.y,
                      AimAngle(from->pose.position(), pose->position())};
        watch.predicted_value = e_from;
        decision.assignments.push_back(watch);
        decision.released.erase(
            std::remove(decision.released.begin(), decision.released.end(), from->id),
            decision.released.end());
      } else {
        std::vector<Pose2> both;
        for (const TargetEstimate& t : targets) {
          const bool mine = std::count(job->target_ids.begin(), job->target_ids.end(), t.id) > 0 ||
                            std::count(job->watching.begin(), job->watching.end(), t.id) > 0;
          if (mine || t.id == id) both.push_back(t.pose);
        }
        const Placement p = OptimalPlacement(both, config.evaluation, region, config.placement);
        if (p.value >= config.handover_floor) {
          job->goal = {p.p_WC.x(), p.p_WC.y(), p.aim};
          job->distance = (from->pose.position() - p.p_WC).norm();
        } else if (job->target_ids.empty() ||
                   !OutOfViewOfGroup(from->pose.position(), job->target_ids, targets, region,
                                     config)) {
          continue;  // its new group comes first: break
        }
        job->watching.push_back(id);
        std::sort(job->watching.begin(), job->watching.end());
      }
      next.handovers[id] = Handover{from->id, elapsed + config.period};
    }
  }
}

void RememberGroups(const std::vector<RobotState>& robots, const Decision& decision,
                    const std::vector<TargetEstimate>& targets, const Region& region,
                    const SchedulerConfig& config, const SchedulerMemory& memory,
                    SchedulerMemory& next) {
  // Every group, served or left out, so that holding compares partitions of the same targets.
  std::vector<std::vector<int>> groups = decision.unobserved;
  std::set<int> served;
  for (const Assignment& a : decision.assignments) {
    if (a.target_ids.empty()) continue;
    groups.push_back(a.target_ids);
    served.insert(a.target_ids.begin(), a.target_ids.end());
  }
  std::sort(groups.begin(), groups.end());
  const int change = static_cast<int>(groups.size()) - static_cast<int>(memory.groups.size());
  next.groups = groups;
  next.since_change = groups == memory.groups ? memory.since_change + config.period : 0.0;
  if (change != 0 && !memory.groups.empty()) {
    next.since_count_change = 0.0;
    next.last_count_change = change > 0 ? 1 : -1;
  } else {
    next.since_count_change = memory.since_count_change + config.period;
    next.last_count_change = memory.last_count_change;
  }
  // A target left out counts its time until its camera has a good view of it, so a turn that
  // has begun is not given up while the camera is on its way.
  next.unserved.clear();
  for (const TargetEstimate& t : targets) {
    const auto it = memory.unserved.find(t.id);
    const double before = it == memory.unserved.end() ? 0.0 : it->second;
    if (served.count(t.id) == 0) {
      next.unserved[t.id] = before + config.period;
      continue;
    }
    if (before <= 0.0) continue;
    for (const Assignment& a : decision.assignments) {
      if (std::count(a.target_ids.begin(), a.target_ids.end(), t.id) == 0) continue;
      for (const RobotState& r : robots) {
        if (r.id == a.robot_id && EvaluateInRegion(r.pose.position(), {t.pose}, config.evaluation,
                                                   region) < config.threshold) {
          next.unserved[t.id] = before;
        }
      }
    }
  }
}

std::vector<Standby> Preposition(const std::vector<RobotState>& robots, const Decision& decision,
                                 const TransitDensity& density, const Region& region,
                                 const SchedulerConfig& config) {
  std::vector<const RobotState*> released;
  for (int id : decision.released) {
    for (const RobotState& r : robots) {
      if (r.id == id) released.push_back(&r);
    }
  }
  std::vector<Vector2> watched;
  for (const Assignment& a : decision.assignments) watched.push_back(a.goal.position());
  const std::vector<Vector2> points =
      StandbyPoints(density, region, config.evaluation, static_cast<int>(released.size()), watched);
  std::vector<Standby> out;
  for (const RobotState* r : released) out.push_back({r->id, r->pose.position(), false, true});
  if (config.preposition && !points.empty() && !released.empty()) {
    // Rows are the smaller side of the distance matrix.
    const bool points_are_rows = points.size() <= released.size();
    const int rows = static_cast<int>(std::min(points.size(), released.size()));
    const int cols = static_cast<int>(std::max(points.size(), released.size()));
    std::vector<double> cost(static_cast<size_t>(rows) * cols);
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) {
        const Vector2& p = points[points_are_rows ? i : j];
        const RobotState* r = released[points_are_rows ? j : i];
        cost[static_cast<size_t>(i) * cols + j] = (p - r->pose.position()).norm();
      }
    }
    const std::vector<int> match = MinCostAssignment(cost, rows, cols);
    for (int i = 0; i < rows; ++i) {
      const size_t point = points_are_rows ? i : match[i];
      const size_t robot = points_are_rows ? match[i] : i;
      const Vector2 here = released[robot]->pose.position();
      const double there = CoveredDensity(density, region, config.evaluation, points[point]);
      if (there > config.standby_gain * CoveredDensity(density, region, config.evaluation, here)) {
        out[robot].p_W = points[point];
        out[robot].move = true;
      }
    }
  }
  if (config.sentinel_spacing > 0.0) {
    // The robots that cover the most density watch; the rest sleep within reach of one.
    std::vector<std::pair<double, size_t>> order;
    for (size_t k = 0; k < out.size(); ++k) {
      order.emplace_back(-CoveredDensity(density, region, config.evaluation, out[k].p_W), k);
    }
    std::sort(order.begin(), order.end());
    // A robot sleeps only near a sentinel that also sees every place it would watch.
    std::vector<Vector2> sentinels;
    std::set<int> watched;
    for (const auto& entry : order) {
      const size_t k = entry.second;  // a structured binding cannot be captured in C++17
      const std::vector<int> mine =
          CellsInSight(density, region, out[k].p_W, config.sentinel_spacing);
      const Vector2 here = out[k].p_W;
      const bool near = std::any_of(sentinels.begin(), sentinels.end(), [&](const Vector2& p) {
        return (p - here).norm() < config.sentinel_spacing;
      });
      const bool seen =
          std::all_of(mine.begin(), mine.end(), [&](int cell) { return watched.count(cell) > 0; });
      out[k].watching = !(near && seen);
      if (out[k].watching) {
        sentinels.push_back(out[k].p_W);
        watched.insert(mine.begin(), mine.end());
      }
    }
  }
  return out;
}

}  // namespace balanced
}  // namespace vantage
