#include "vantage/schedule/scheduler.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <numeric>
#include <set>
#include <sstream>

#include "balanced.h"
#include "vantage/core/error.h"

namespace vantage {

const char* PolicyName(Policy policy) { return policy == Policy::kPaper ? "paper" : "balanced"; }

Policy ParsePolicy(const std::string& text) {
  if (text == "paper") return Policy::kPaper;
  if (text == "balanced") return Policy::kBalanced;
  VANTAGE_THROW("policy is '" << text << "', expected 'paper' or 'balanced'");
  return Policy::kPaper;
}

void Validate(const SchedulerConfig& c) {
  Validate(c.evaluation);
  Validate(c.placement);
  VANTAGE_THROW_UNLESS(c.threshold >= 0.0 && c.threshold <= 1.0, "threshold is " << c.threshold);
  VANTAGE_THROW_UNLESS(c.exact_partition_limit >= 1 && c.exact_partition_limit <= 10,
                       "exact_partition_limit is " << c.exact_partition_limit);
  VANTAGE_THROW_UNLESS(std::isfinite(c.period) && c.period > 0.0, "period is " << c.period << " s");
  VANTAGE_THROW_UNLESS(std::isfinite(c.handoff_margin) && c.handoff_margin >= 0.0,
                       "handoff_margin is " << c.handoff_margin);
  VANTAGE_THROW_UNLESS(std::isfinite(c.battery_weight) && c.battery_weight >= 0.0,
                       "battery_weight is " << c.battery_weight);
  VANTAGE_THROW_UNLESS(std::isfinite(c.max_prediction) && c.max_prediction >= 0.0,
                       "max_prediction is " << c.max_prediction << " s");
  VANTAGE_THROW_UNLESS(
      std::isfinite(c.plan_horizon) && c.plan_horizon > 0.0 && c.plan_horizon <= 600.0,
      "plan_horizon is " << c.plan_horizon << " s (in (0, 600])");
  VANTAGE_THROW_UNLESS(std::isfinite(c.hold_time) && c.hold_time >= 0.0,
                       "hold_time is " << c.hold_time << " s");
  VANTAGE_THROW_UNLESS(c.hold_margin >= 0.0 && c.hold_margin <= c.threshold,
                       "hold_margin is " << c.hold_margin << ", expected in [0, threshold]");
  VANTAGE_THROW_UNLESS(std::isfinite(c.handover_time) && c.handover_time >= 0.0,
                       "handover_time is " << c.handover_time << " s");
  VANTAGE_THROW_UNLESS(std::isfinite(c.max_unserved) && c.max_unserved > 0.0,
                       "max_unserved is " << c.max_unserved << " s");
  VANTAGE_THROW_UNLESS(c.handover_floor >= 0.0 && c.handover_floor <= 1.0,
                       "handover_floor is " << c.handover_floor);
  VANTAGE_THROW_UNLESS(std::isfinite(c.standby_gain) && c.standby_gain >= 1.0,
                       "standby_gain is " << c.standby_gain);
  VANTAGE_THROW_UNLESS(std::isfinite(c.sentinel_spacing) && c.sentinel_spacing >= 0.0,
                       "sentinel_spacing is " << c.sentinel_spacing << " m");
}

namespace {

// Placements of groups, computed once per group (a group is its sorted member indices).
class PlacementCache {
 public:
  PlacementCache(const std::vector<Pose2>& targets, const EvaluationParams& params,
                 const Region& region, double threshold, const PlacementOptions& options)
      : targets_(targets),
        params_(params),
        region_(region),
        threshold_(threshold),
        options_(options) {
    // Only "is it at or above the threshold?" matters for groups of two or more.
    floor_options_ = options;
    floor_options_.value_floor = threshold;
  }

  const Placement& Get(const std::vector<int>& members) {
    auto it = cache_.find(members);
    if (it != cache_.end()) return it->second;
    std::vector<Pose2> group;
    for (int m : members) group.push_back(targets_[m]);
    const PlacementOptions& options = members.size() > 1 ? floor_options_ : options_;
    return cache_.emplace(members, OptimalPlacement(group, params_, region_, options))
        .first->second;
  }

  // A group qualifies for a camera of its own when its optimum is unique and good enough.
  bool Qualifies(const std::vector<int>& members) {
    const Placement& p = Get(members);
    return p.unique && p.value >= threshold_;
  }

  // The summed evaluation of the members, each seen alone from the group's optimum (within the
  // region and the group's field of view).
  double Score(const std::vector<int>& members) {
    const Placement& p = Get(members);
    if (members.size() == 1) return p.value;
    double sum = 0.0;
    for (int m : members) sum += EvaluateInRegion(p.p_WC, {targets_[m]}, params_, region_);
    return p.value > 0.0 ? sum : 0.0;
  }

 private:
  const std::vector<Pose2>& targets_;
  const EvaluationParams& params_;
  const Region& region_;
  double threshold_;
  PlacementOptions options_;
  PlacementOptions floor_options_;
  std::map<std::vector<int>, Placement> cache_;
};

std::vector<TargetGroup> MakeGroups(const std::vector<std::vector<int>>& blocks,
                                    PlacementCache& cache) {
  std::vector<TargetGroup> groups;
  for (const auto& block : blocks) groups.push_back({block, cache.Get(block)});
  return groups;
}

std::vector<std::vector<int>> Singletons(int count) {
  std::vector<std::vector<int>> blocks;
  for (int k = 0; k < count; ++k) blocks.push_back({k});
  return blocks;
}

// Exact: partitions as restricted growth strings a[0] = 0, a[i] <= 1 + max(a[0..i-1]), visited by
// increasing number of blocks.
std::vector<TargetGroup> GroupExact(int count, PlacementCache& cache) {
  for (int blocks = 1; blocks < count; ++blocks) {
    double best_score = -1.0;
    std::vector<std::vector<int>> best;
    std::vector<int> a(count, 0);
    std::function<void(int, int)> visit = [&](int i, int used) {
      if (count - i < blocks - used) return;  // too few elements left to open enough blocks
      if (i == count) {
        if (used != blocks) return;
        std::vector<std::vector<int>> partition(blocks);
        for (int k = 0; k < count; ++k) partition[a[k]].push_back(k);
        double score = 0.0;
        for (const auto& block : partition) {
          if (!cache.Qualifies(block)) return;
          score += cache.Score(block);
        }
        if (score > best_score) {
          best_score = score;
          best = partition;
        }
        return;
      }
      for (int b = 0; b <= std::min(used, blocks - 1); ++b) {
        a[i] = b;
        visit(i + 1, std::max(used, b + 1));
      }
    };
    a[0] = 0;
    visit(1, 1);
    if (!best.empty()) return MakeGroups(best, cache);
  }
  return MakeGroups(Singletons(count), cache);
}

std::vector<int> Union(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> u;
  std::merge(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(u));
  return u;
}

std::vector<TargetGroup> GroupGreedy(const std::vector<Pose2>& targets,
                                     const EvaluationParams& params, double threshold,
                                     PlacementCache& cache) {
  const int count = static_cast<int>(targets.size());
  std::vector<int> all(count);
  std::iota(all.begin(), all.end(), 0);
  if (count == 1 || cache.Qualifies(all)) return MakeGroups({all}, cache);

  // Two targets can share a camera at the threshold only if some point has E_dist >= threshold
  // for both, i.e. both within d_opt + sigma sqrt(-2 ln threshold).
  const double reach = threshold > 0.0
                           ? params.d_opt + params.sigma * std::sqrt(-2.0 * std::log(threshold))
                           : std::numeric_limits<double>::infinity();
  auto close = [&](const std::vector<int>& a, const std::vector<int>& b) {
    for (int i : a) {
      for (int j : b) {
        if ((targets[i].position() - targets[j].position()).norm() > 2.0 * reach) return false;
      }
    }
    return true;
  };

  std::vector<std::vector<int>> groups = Singletons(count);
  for (;;) {
    double best_value = -1.0;
    size_t best_a = 0;
    size_t best_b = 0;
    for (size_t a = 0; a < groups.size(); ++a) {
      for (size_t b = a + 1; b < groups.size(); ++b) {
        if (!close(groups[a], groups[b])) continue;
        const std::vector<int> merged = Union(groups[a], groups[b]);
        if (!cache.Qualifies(merged)) continue;
        const double value = cache.Get(merged).value;
        if (value > best_value) {
          best_value = value;
          best_a = a;
          best_b = b;
        }
      }
    }
    if (best_value < 0.0) break;
    groups[best_a] = Union(groups[best_a], groups[best_b]);
    groups.erase(groups.begin() + static_cast<std::ptrdiff_t>(best_b));
  }
  // A singleton whose own optimum is ambiguous or weak still keeps its camera.
  return MakeGroups(groups, cache);
}

void CheckFinite(const Pose2& pose, const char* what, int id) {
  VANTAGE_THROW_UNLESS(
      std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.theta),
      what << " " << id << " pose is (" << pose.x << ", " << pose.y << ", " << pose.theta << ")");
}

void ValidateStates(const std::vector<RobotState>& robots,
                    const std::vector<TargetEstimate>& targets, const Region& region) {
  std::set<int> ids;
  for (const RobotState& r : robots) {
    VANTAGE_THROW_UNLESS(ids.insert(r.id).second, "robot id " << r.id << " appears twice");
    CheckFinite(r.pose, "robot", r.id);
    VANTAGE_THROW_UNLESS(std::isfinite(r.max_speed) && r.max_speed > 0.0,
                         "robot " << r.id << " max_speed is " << r.max_speed << " m/s");
    VANTAGE_THROW_UNLESS(std::isfinite(r.charge), "robot " << r.id << " charge is " << r.charge);
    Validate(r.energy, "robot " + std::to_string(r.id));
  }
  ids.clear();
  for (const TargetEstimate& t : targets) {
    VANTAGE_THROW_UNLESS(ids.insert(t.id).second, "target id " << t.id << " appears twice");
    CheckFinite(t.pose, "target", t.id);
    VANTAGE_THROW_UNLESS(t.velocity.allFinite(), "target " << t.id << " velocity is ("
                                                           << t.velocity.x() << ", "
                                                           << t.velocity.y() << ")");
    VANTAGE_THROW_UNLESS(IsFree(region, t.pose.position()),
                         "target " << t.id << " at (" << t.pose.x << ", " << t.pose.y
                                   << ") is outside the region or inside an obstacle");
  }
}

// Paper, step 3: the closest robot to each optimal position; on a conflict the robot keeps the
// position it is closest to and the other position takes its next closest robot. Taking
// (robot, position) pairs by increasing distance does exactly that.
std::vector<int> AssignClosest(const std::vector<RobotState>& robots,
                               const std::vector<Vector2>& goals) {
  struct Pair {
    double distance;
    int robot;
    int goal;
  };
  std::vector<Pair> pairs;
  for (size_t g = 0; g < goals.size(); ++g) {
    for (size_t r = 0; r < robots.size(); ++r) {
      pairs.push_back({(robots[r].pose.position() - goals[g]).norm(), static_cast<int>(r),
                       static_cast<int>(g)});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.distance != b.distance ? a.distance < b.distance
                                    : std::tie(a.goal, a.robot) < std::tie(b.goal, b.robot);
  });
  std::vector<int> robot_of_goal(goals.size(), -1);
  std::vector<bool> robot_used(robots.size(), false);
  for (const Pair& p : pairs) {
    if (robot_of_goal[p.goal] >= 0 || robot_used[p.robot]) continue;
    robot_of_goal[p.goal] = p.robot;
    robot_used[p.robot] = true;
  }
  return robot_of_goal;
}

// The robot that observed most of the group's targets last step, or -1.
int Incumbent(const std::vector<int>& target_ids, const SchedulerMemory& memory) {
  std::map<int, int> votes;
  for (int id : target_ids) {
    auto it = memory.observer_of_target.find(id);
    if (it != memory.observer_of_target.end()) ++votes[it->second];
  }
  int best = -1;
  int best_votes = 0;
  for (const auto& [robot, n] : votes) {
    if (n > best_votes) {
      best = robot;
      best_votes = n;
    }
  }
  return best;
}

// Energy (J) a robot needs to drive straight to `goal` with its camera on.
double TripEnergy(const RobotState& robot, const Vector2& goal) {
  const double distance = (robot.pose.position() - goal).norm();
  return EnergyDrawn(robot.energy, distance, 0.0, distance / robot.max_speed, /*camera_on=*/true);
}

// Balanced: a group whose shared view will have fallen below the threshold (or lost its single
// maximum) by the time the nearest robot gets there is split now, on the predicted poses. A group
// that the last decision did not have (a merge) must also last hold_time: a merge that would
// have to be undone within it is not made.
std::vector<TargetGroup> SplitForArrival(const std::vector<TargetGroup>& groups,
                                         const std::vector<TargetEstimate>& targets,
                                         const std::vector<RobotState>& robots,
                                         const Region& region, const SchedulerConfig& config,
                                         const SchedulerMemory& memory) {
  std::vector<TargetGroup> out;
  for (const TargetGroup& g : groups) {
    double arrival = balanced::ArrivalTime(g, robots, config, 0);
    const std::vector<int> ids = balanced::IdsOf(g.members, targets);
    if (!memory.groups.empty() &&
        std::find(memory.groups.begin(), memory.groups.end(), ids) == memory.groups.end()) {
      arrival = std::max(arrival, std::min(config.hold_time, config.max_prediction));
    }
    if (g.members.size() < 2 ||
        balanced::LastsUntil(g, targets, arrival, config.threshold, region, config)) {
      out.push_back(g);
      continue;
    }
    const std::vector<Pose2> predicted =
        balanced::PredictedPoses(g.members, targets, arrival, region);
    for (const TargetGroup& sub :
         GroupTargets(predicted, config.evaluation, region, config.threshold, config.placement,
                      GroupingMethod::kAuto, config.exact_partition_limit)) {
      TargetGroup now;
      std::vector<Pose2> current;
      for (int m : sub.members) {
        now.members.push_back(g.members[m]);
        current.push_back(targets[g.members[m]].pose);
      }
      now.placement = OptimalPlacement(current, config.evaluation, region, config.placement);
      out.push_back(now);
    }
  }
  return out;
}

// How a robot would serve a group: the maximum of the group's placement it drives to
// (NearestMaximum) and its plan there (the law it drives by).
struct Service {
  size_t maximum = 0;
  balanced::ViewPlan plan;
};

// The cost matrix of the balanced assignment, robots by groups, filled lazily: an entry is
// InterceptCost from the robot's plan (with its Service) or, until that is needed, a lower
// bound (balanced::InterceptCostBound).
class CostTable {
 public:
  CostTable(const std::vector<RobotState>& available, const std::vector<TargetGroup>& groups,
            const std::vector<std::vector<int>>& group_ids,
            const std::vector<TargetEstimate>& targets, const Region& region,
            const SchedulerConfig& config, const SchedulerMemory& memory)
      : available_(available),
        groups_(groups),
        targets_(targets),
        region_(region),
        config_(config),
        memory_(memory),
        n_robots_(static_cast<int>(available.size())),
        entries_(groups.size() * available.size()) {
    for (size_t g = 0; g < groups.size(); ++g) {
      incumbents_.push_back(Incumbent(group_ids[g], memory));
      forecasts_.push_back(balanced::Forecast(groups[g], targets, region, config));
      held_.push_back(0.0);
      // A handoff made less than hold_time ago is not undone while the new camera's plan
      // reaches a good view: the others pay that much more.
      const bool recent = balanced::RecentlyHandedOver(group_ids[g], memory, config);
      for (int r = 0; r < n_robots_; ++r) {
        if (available[r].id != incumbents_[g]) continue;
        Compute(static_cast<int>(g), r);
        if (recent && std::isfinite(At(static_cast<int>(g), r).service.plan.first_good))
          held_[g] = config.hold_time / config.period;
      }
    }
  }

  struct Entry {
    bool exact = false;
    double cost = 0.0;
    Service service;
  };
  const Entry& At(int g, int r) const { return entries_[static_cast<size_t>(g) * n_robots_ + r]; }

  // The exact cost of robot r serving group g (its plan simulated once).
  void Compute(int g, int r) {
    Entry& e = entries_[static_cast<size_t>(g) * n_robots_ + r];
    if (e.exact) return;
    const bool incumbent = available_[r].id == incumbents_[g];
    e.service.maximum = balanced::NearestMaximum(available_[r], groups_[g]);
    const TargetGroup served = balanced::AtMaximum(groups_[g], e.service.maximum);
    e.service.plan = balanced::PlanView(available_[r], served, forecasts_[g], region_, config_);
    // With more groups than robots, which groups are served matters as much as by whom.
    const double benefit =
        static_cast<int>(groups_.size()) > n_robots_
            ? balanced::ServeBenefit(served, e.service.plan, targets_, region_, config_, memory_)
            : 0.0;
    e.cost = balanced::InterceptCost(available_[r], served, e.service.plan, targets_, region_,
                                     incumbent, config_) -
             benefit + (incumbent ? 0.0 : held_[g]);
    e.exact = true;
  }

  // A lower bound on the cost, or the cost once computed.
  void Bound(int g, int r) {
    Entry& e = entries_[static_cast<size_t>(g) * n_robots_ + r];
    if (!e.exact)
      e.cost = balanced::InterceptCostBound(available_[r], groups_[g], forecasts_[g], config_) +
               held_[g];
  }

 private:
  const std::vector<RobotState>& available_;
  const std::vector<TargetGroup>& groups_;
  const std::vector<TargetEstimate>& targets_;
  const Region& region_;
  const SchedulerConfig& config_;
  const SchedulerMemory& memory_;
  int n_robots_;
  std::vector<int> incumbents_;
  std::vector<balanced::GroupForecast> forecasts_;
  std::vector<double> held_;
  std::vector<Entry> entries_;  // [g * n_robots + r]
};

// Balanced, step 3: the assignment of least total InterceptCost; -1 for a group left without a
// robot. `service` gets, per group, how its robot serves it.
//
// Plans are simulated only where they can matter. With no more groups than robots, every
// entry starts as its lower bound, and the plans of the kPlanned robots of least bound per group
// are simulated; the assignment of least total cost over that matrix is then optimal for the
// exact one as soon as it uses only simulated entries (its cost is exact and no more than any
// assignment's bound), and each round simulates the bounded entries it used. The result is the
// assignment of the fully simulated matrix (ties aside).
std::vector<int> AssignByCost(const std::vector<RobotState>& available,
                              const std::vector<TargetGroup>& groups,
                              const std::vector<std::vector<int>>& group_ids,
                              const std::vector<TargetEstimate>& targets, const Region& region,
                              const SchedulerConfig& config, const SchedulerMemory& memory,
                              std::vector<Service>& service) {
  constexpr int kPlanned = 3;
  std::vector<int> robot_of_group(groups.size(), -1);
  service.assign(groups.size(), Service{});
  if (available.empty()) return robot_of_group;
  const int n_groups = static_cast<int>(groups.size());
  const int n_robots = static_cast<int>(available.size());
  CostTable table(available, groups, group_ids, targets, region, config, memory);
  for (int g = 0; g < n_groups; ++g) {
    std::vector<std::pair<double, int>> order;
    for (int r = 0; r < n_robots; ++r) {
      // ServeBenefit has no bound.
      if (n_groups > n_robots || !config.prune_plans) table.Compute(g, r);
      table.Bound(g, r);
      order.emplace_back(table.At(g, r).cost, r);
    }
    const int planned = std::min(kPlanned, n_robots);
    std::partial_sort(order.begin(), order.begin() + planned, order.end());
    for (int i = 0; i < planned; ++i) table.Compute(g, order[i].second);
  }
  // Hungarian on a square-padded matrix: the smaller side gets dummy entries of cost 0 for
  // robots left idle, or of a large cost for groups that get no robot.
  const int rows = std::min(n_groups, n_robots);
  const bool groups_are_rows = n_groups <= n_robots;
  const int cols = std::max(n_groups, n_robots);
  for (;;) {
    std::vector<double> cost(static_cast<size_t>(rows) * cols, 0.0);
    for (int g = 0; g < n_groups; ++g) {
      for (int r = 0; r < n_robots; ++r) {
        const double c = table.At(g, r).cost;
        if (groups_are_rows) {
          cost[static_cast<size_t>(g) * cols + r] = c;
        } else {
          cost[static_cast<size_t>(r) * cols + g] = c;
        }
      }
    }
    const std::vector<int> match = MinCostAssignment(cost, rows, cols);
    for (int i = 0; i < rows; ++i) {
      if (groups_are_rows) {
        robot_of_group[i] = match[i];
      } else {
        robot_of_group[match[i]] = i;
      }
    }
    bool exact = true;
    for (int g = 0; g < n_groups; ++g) {
      if (robot_of_group[g] < 0 || table.At(g, robot_of_group[g]).exact) continue;
      table.Compute(g, robot_of_group[g]);
      exact = false;
    }
    if (exact) break;
  }
  for (int g = 0; g < n_groups; ++g) {
    if (robot_of_group[g] >= 0) service[g] = table.At(g, robot_of_group[g]).service;
  }
  return robot_of_group;
}

// The job of `robot` observing `group` (target ids `ids`): the group's optimum, or for the
// balanced policy, when its plan meets the group (`plan`), the optimum where the group will be
// when the robot gets there (plus the plan's `later`), or, when it waits for the group, where
// the robot stands, looking at the group.
Assignment MakeAssignment(const RobotState& robot, const TargetGroup& group,
                          const std::vector<int>& ids, const std::vector<TargetEstimate>& targets,
                          const Region& region, const SchedulerConfig& config,
                          const balanced::ViewPlan& plan) {
  Assignment a;
  a.robot_id = robot.id;
  a.target_ids = ids;
  Placement placement = group.placement;
  if (config.policy == Policy::kBalanced && plan.law == balanced::Law::kWait) {
    a.goal = {robot.pose.x, robot.pose.y,
              AimAtGroup(robot.pose.position(), balanced::PosesOf(group.members, targets)).aim};
    a.meet = true;
    a.predicted_value = placement.value;
    a.unique = placement.unique;
    return a;
  }
  const bool meet = plan.law == balanced::Law::kMeet;
  if (config.policy == Policy::kBalanced && config.max_prediction > 0.0) {
    // Aim where the group will be when the robot intercepts it, when meeting it there sees more
    // than pursuing its optimum (PlanView). Skipped when the group would move less than the
    // search resolution.
    const double lead = meet ? balanced::MeetLead(robot, group, targets, config) : 0.0;
    const double arrival = lead > 0.0 ? lead + plan.later : 0.0;
    const double horizon = std::min(config.max_prediction, arrival);
    double drift = 0.0;
    for (int m : group.members) drift = std::max(drift, horizon * targets[m].velocity.norm());
    if (drift > config.placement.resolution_sigma * config.evaluation.sigma) {
      // The current optimum moved by the group's mean drift is a good first guess.
      Vector2 drift_mean(0.0, 0.0);
      for (int m : group.members) drift_mean += horizon * targets[m].velocity;
      PlacementOptions options = config.placement;
      options.seeds.push_back(placement.p_WC + drift_mean / group.members.size());
      const Placement ahead =
          OptimalPlacement(balanced::PredictedPoses(group.members, targets, horizon, region),
                           config.evaluation, region, options);
      // A group that will have come apart by then is served where it is now.
      if (ahead.value >= std::min(placement.value, config.threshold) - config.hold_margin) {
        placement = ahead;
        a.meet = horizon > config.period;
      }
    }
  }
  a.goal = {placement.p_WC.x(), placement.p_WC.y(), placement.aim};
  a.predicted_value = placement.value;
  a.unique = placement.unique;
  a.distance = (robot.pose.position() - placement.p_WC).norm();
  return a;
}

}  // namespace

std::vector<TargetGroup> GroupTargets(const std::vector<Pose2>& targets,
                                      const EvaluationParams& params, const Region& region,
                                      double threshold, const PlacementOptions& options,
                                      GroupingMethod method, int exact_partition_limit) {
  ValidatePlacementInput(targets, params, region, options);
  VANTAGE_THROW_UNLESS(method != GroupingMethod::kExact || targets.size() <= 10,
                       "exact grouping of " << targets.size() << " targets (at most 10)");
  PlacementCache cache(targets, params, region, threshold, options);
  const bool exact = method == GroupingMethod::kExact ||
                     (method == GroupingMethod::kAuto &&
                      static_cast<int>(targets.size()) <= exact_partition_limit);
  if (exact) return GroupExact(static_cast<int>(targets.size()), cache);
  return GroupGreedy(targets, params, threshold, cache);
}

std::vector<int> MinCostAssignment(const std::vector<double>& cost, int rows, int cols) {
  VANTAGE_DEMAND(rows <= cols && static_cast<int>(cost.size()) == rows * cols);
  // Potentials u (rows), v (cols); way[] records the augmenting path. Indices from 1, column 0 is
  // the virtual start.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(rows + 1, 0.0);
  std::vector<double> v(cols + 1, 0.0);
  std::vector<int> row_of(cols + 1, 0);
  std::vector<int> way(cols + 1, 0);
  for (int i = 1; i <= rows; ++i) {
    row_of[0] = i;
    int j0 = 0;
    std::vector<double> min_v(cols + 1, inf);
    std::vector<bool> used(cols + 1, false);
    do {
      used[j0] = true;
      const int i0 = row_of[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= cols; ++j) {
        if (used[j]) continue;
        const double reduced = cost[(i0 - 1) * cols + (j - 1)] - u[i0] - v[j];
        if (reduced < min_v[j]) {
          min_v[j] = reduced;
          way[j] = j0;
        }
        if (min_v[j] < delta) {
          delta = min_v[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= cols; ++j) {
        if (used[j]) {
          u[row_of[j]] += delta;
          v[j] -= delta;
        } else {
          min_v[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_of[j0] != 0);
    do {
      const int j1 = way[j0];
      row_of[j0] = row_of[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> col_of_row(rows, -1);
  for (int j = 1; j <= cols; ++j) {
    if (row_of[j] > 0) col_of_row[row_of[j] - 1] = j - 1;
  }
  return col_of_row;
}

ScheduleResult Schedule(const std::vector<RobotState>& robots,
                        const std::vector<TargetEstimate>& targets, const Region& region,
                        const SchedulerConfig& config, const SchedulerMemory& memory,
                        const TransitDensity* density) {
  Validate(config);
  ValidateRegion(region);
  ValidateStates(robots, targets, region);
  ScheduleResult result;
  Decision& decision = result.decision;

  std::vector<RobotState> available;
  for (const RobotState& r : robots) {
    if (r.charge > 0.0) {
      available.push_back(r);
    } else {
      decision.depleted.push_back(r.id);
    }
  }
  if (targets.empty()) {
    for (const RobotState& r : available) decision.released.push_back(r.id);
    std::sort(decision.released.begin(), decision.released.end());
    return result;
  }

  // Step 2: groups and their optimal positions.
  std::vector<Pose2> poses;
  for (const TargetEstimate& t : targets) poses.push_back(t.pose);
  std::vector<TargetGroup> groups =
      GroupTargets(poses, config.evaluation, region, config.threshold, config.placement,
                   GroupingMethod::kAuto, config.exact_partition_limit);
  if (config.policy == Policy::kBalanced) {
    if (config.max_prediction > 0.0 && !available.empty()) {
      groups = SplitForArrival(groups, targets, available, region, config, memory);
    }
    const int team = static_cast<int>(available.size());
    groups = balanced::HoldGroups(groups, targets, available, region, config, memory);
    groups = balanced::FitToTeam(groups, targets, team, region, config, memory);
  }
  std::vector<std::vector<int>> group_ids;
  std::vector<Vector2> goals;
  for (const TargetGroup& g : groups) {
    group_ids.push_back(balanced::IdsOf(g.members, targets));
    goals.push_back(g.placement.p_WC);
  }

  // Step 3: which robot observes which group.
  std::vector<int> robot_of_group(groups.size(), -1);
  std::vector<Service> service_of_group(groups.size());
  if (config.policy == Policy::kPaper) {
    robot_of_group = AssignClosest(available, goals);
  } else {
    robot_of_group = AssignByCost(available, groups, group_ids, targets, region, config, memory,
                                  service_of_group);
  }

  std::vector<bool> robot_assigned(available.size(), false);
  for (size_t g = 0; g < groups.size(); ++g) {
    const int r = robot_of_group[g];
    if (r < 0) {
      decision.unobserved.push_back(group_ids[g]);
      continue;
    }
    robot_assigned[r] = true;
    const RobotState& robot = available[r];
    const Service& service = service_of_group[g];
    Assignment a = MakeAssignment(robot, balanced::AtMaximum(groups[g], service.maximum),
                                  group_ids[g], targets, region, config, service.plan);
    for (int id : a.target_ids) {
      auto it = memory.observer_of_target.find(id);
      const bool handed = it != memory.observer_of_target.end() && it->second != robot.id;
      if (handed) a.handoff = true;
      result.memory.observer_of_target[id] = robot.id;
      if (config.policy != Policy::kBalanced) continue;
      const auto since = memory.since_handoff.find(id);
      if (handed) {
        result.memory.since_handoff[id] = 0.0;
      } else if (since != memory.since_handoff.end()) {
        result.memory.since_handoff[id] = since->second + config.period;
      }
    }
    const double trip_energy = TripEnergy(robot, a.goal.position());
    if (trip_energy >= robot.charge) {
      std::ostringstream warning;
      warning << "robot " << robot.id << " has " << robot.charge << " J but needs about "
              << trip_energy << " J to reach its goal";
      decision.warnings.push_back(warning.str());
    }
    decision.assignments.push_back(a);
  }
  for (size_t r = 0; r < available.size(); ++r) {
    if (!robot_assigned[r]) decision.released.push_back(available[r].id);
  }
  std::sort(decision.released.begin(), decision.released.end());
  std::sort(decision.depleted.begin(), decision.depleted.end());
  if (config.policy == Policy::kBalanced) {
    balanced::MakeBeforeBreak(available, targets, region, config, memory, decision, result.memory);
    balanced::RememberGroups(available, decision, targets, region, config, memory, result.memory);
    if (density != nullptr) {
      decision.standby = balanced::Preposition(available, decision, *density, region, config);
    }
  }
  for (const Assignment& a : decision.assignments) {
    if (!a.target_ids.empty()) ++decision.camera_count;
  }
  if (!decision.unobserved.empty()) {
    std::ostringstream warning;
    warning << groups.size() << " camera groups but " << available.size()
            << " robots with charge: " << decision.unobserved.size() << " group(s) left unobserved";
    decision.warnings.push_back(warning.str());
  }
  return result;
}

}  // namespace vantage
