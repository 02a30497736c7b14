#pragma once

/// @file
/// The camera scheduler: every dT it decides how many cameras observe which targets,
/// which robot goes where, and which robots are released. Plain 2-D states in, a Decision out;
/// no rendering, so the simulator, footage tools and a distributed team all reuse it.
///
/// Two policies:
/// - `paper`: section IV.B of Navarro-Serment, Dolan and Khosla, faithfully. Start with one camera
///   for all targets; while no single global maximum exists or its value is below the threshold,
///   add a camera, splitting the targets into groups, until every group has a unique optimum at or
///   above the threshold (or every target has its own camera: an imperfect view beats none).
///   Each optimal position gets its closest robot (Euclidean); on a conflict the next closest.
///   Robots not assigned are released and stop.
/// - `balanced` (ours): the same groups, then
///   - held: a change of the groups is not made within `hold_time` of the last one (a reversal
///     of the camera count not within twice that) unless a held group's E falls below the
///     threshold by `hold_margin`;
///   - fitted to the team: never more groups than robots with charge; groups are merged or left
///     out where that loses the least summed E, the targets served keeping their cameras until
///     a target left out for `max_unserved` takes its turn;
///   - assigned by minimum total cost (Hungarian method) where the cost counts the evaluation
///     lost, against a camera at the group's moving optimum, over `plan_horizon` seconds of the
///     robot serving the group (simulated: the group at its estimated velocities, the robot at
///     full speed pursuing the optimum or meeting the group ahead, at the intercept or, for a
///     group faster than the robot, 2 or 4 s after it or where the robot waits, whichever sees
///     more, to the near-equal maximum of a non-unique optimum nearest the robot), a
///     battery term that grows as the robot's charge falls (so robots low on battery are spared
///     and the work spreads over the team), and a handoff margin (a swap of two robots' targets
///     pays it twice);
///   - aimed, when meeting sees more, where the targets will be at the intercept (or later);
///   - made before broken: a target handed to a new camera stays in its old camera's watch list
///     until the new camera's E for it reaches the old one's (nothing while the new camera looks
///     elsewhere), the old camera loses it, or `handover_time` passes; an old camera with a new
///     group keeps it where one position sees both, or, while it sees next to nothing of its new
///     group from where it stands, on its way there (the loop aims it at the watched target);
///   - with a TransitDensity from the caller: only some of the robots left without targets keep
///     their cameras on, `sentinel_spacing` apart, those covering the most density first; with
///     `preposition` they also wait where targets are likely to come (StandbyPoints).

#include <map>
#include <string>
#include <vector>

#include "vantage/core/geometry.h"
#include "vantage/model/energy.h"
#include "vantage/placement/evaluation.h"
#include "vantage/placement/placement.h"
#include "vantage/schedule/transit_density.h"

namespace vantage {

/// The scheduling policy.
enum class Policy { kPaper, kBalanced };

/// "paper" or "balanced".
const char* PolicyName(Policy policy);

/// Parses "paper" or "balanced".
/// @throws InputError naming the text otherwise.
Policy ParsePolicy(const std::string& text);

/// A camera robot as the scheduler sees it. Its camera is at its 2-D position (the pan head turns
/// the view independently of the base, as the paper assumes).
struct RobotState {
  int id = 0;              ///< unique robot id
  Pose2 pose;              ///< base position (m) and camera view direction (rad) in W
  double max_speed = 0.5;  ///< speed limit of the base (m/s). > 0.
  double charge = 2000.0;  ///< energy left in the battery (J); <= 0 means empty
  EnergyModel energy;      ///< how it draws energy
};

/// A target as estimated (step 1 of the algorithm).
struct TargetEstimate {
  int id = 0;                  ///< unique target id
  Pose2 pose;                  ///< X_WG: position (m) and facing phi (rad)
  Vector2 velocity{0.0, 0.0};  ///< estimated velocity in W (m/s)
  /// Lost by the tracker and searched for where it was lost: it may not be there, so with more
  /// groups than robots (balanced) it counts half as much as a target seen.
  bool searched = false;
};

/// Scheduler configuration. Plain value; check with Validate().
struct SchedulerConfig {
  Policy policy = Policy::kPaper;  ///< which policy decides
  EvaluationParams evaluation;     ///< d_opt, sigma, view angle, field of view
  /// Evaluation below which a group is split over more cameras, in [0, 1]. The paper uses 0.5.
  /// Higher: better views, more cameras.
  double threshold = 0.5;
  PlacementOptions placement;  ///< search options of eq. (4)
  /// Up to this many targets the split into groups is an exact search over all set partitions
  /// (Bell(6) = 203 partitions); beyond, a greedy merging heuristic (GroupTargets). 1..10.
  int exact_partition_limit = 6;
  /// The scheduling period dT (s) > 0; the balanced policy's cost counts travel time against it.
  double period = 1.0;
  /// balanced: what a robot that does not already observe a group pays to take it over, in
  /// seconds of full view lost (a swap of two robots' groups pays it twice, so it is made only
  /// when it gains more than twice this). Larger: fewer handoffs, slower to react. >= 0.
  double handoff_margin = 1.0;
  /// balanced: weight of the battery term, capacity / charge - 1 + trip energy / charge, in
  /// periods of lost view: at 8 a robot at half charge yields to a full one that arrives up to
  /// eight periods later. Larger spreads the work more evenly at the price of longer trips; 0
  /// ignores batteries. The default was chosen with bench/policy_comparison (docs/benchmarks.md).
  /// >= 0.
  double battery_weight = 8.0;
  /// balanced: the longest look-ahead (s) when predicting where targets will be on arrival, and
  /// so how far ahead a meeting point may lie. Longer lets robots ahead of a walker wait for it,
  /// but trusts constant velocity further (targets that stop or turn are met in the wrong
  /// place). 8 s was the best of 2, 4, 6 and 8 s on the scenario suite (docs/benchmarks.md).
  /// >= 0; 0 turns prediction off.
  double max_prediction = 8.0;
  /// balanced: how long (s) a robot serving a group is simulated when choosing which robot takes
  /// it and whether it meets the group ahead or pursues its optimum; the view summed over it is
  /// what the assignment weighs. Longer favours a robot that will keep a view over one that gets
  /// a view sooner but falls behind, trusts the predicted motion further, and costs time in
  /// proportion. In (0, 600].
  double plan_horizon = 8.0;
  /// balanced: whether the assignment simulates only the plans that can change it (exactly: the
  /// others' costs are bounded below, and a bounded entry the assignment picks is simulated and
  /// the assignment solved again) or every robot's plan for every group, the reference. Pruning
  /// gives the same assignment (ties aside) in a fraction of the time with many robots.
  bool prune_plans = true;
  /// balanced: the groups are kept for at least this long (s) after a change, and a change of the
  /// camera count against the last one's direction for twice this long, unless a kept group's E
  /// falls below threshold - hold_margin; a group whose targets changed cameras less than this
  /// long ago keeps its new camera while that camera's plan reaches a good view. Larger: calmer
  /// teams, slower to regroup. >= 0.
  double hold_time = 5.0;
  /// balanced: how far below the threshold a kept group may fall before it is regrouped anyway,
  /// in [0, threshold].
  double hold_margin = 0.1;
  /// balanced: the longest time (s) an old camera keeps watching a target handed to a new one
  /// (make before break). 0 breaks at once, as the paper does. >= 0.
  double handover_time = 4.0;
  /// balanced, more groups than robots: a target left out this long (s) is served before any
  /// target that is not (until then the targets served keep their cameras); shorter rotates
  /// more often, at more travel without a view. > 0.
  double max_unserved = 10.0;
  /// balanced: the evaluation a robot must have of a target (from where it stands) to count as
  /// still seeing it during a handover, in [0, 1].
  double handover_floor = 0.1;
  /// balanced, with a density: released robots drive to standby points where targets are likely
  /// to come. Off by default: on the scenario suite it cost 9% more energy for no gain in E or in
  /// the time to find entering targets (docs/benchmarks.md).
  bool preposition = false;
  /// balanced, with a density: a released robot moves to its standby point only when that covers
  /// this many times the density its present place covers (>= 1). Larger: fewer trips, more
  /// energy saved, slower to gravitate to where targets come.
  double standby_gain = 1.5;
  /// balanced, with a density: a released robot turns its camera off (camera_power saved) when a
  /// released robot that keeps watching stands closer than this (m) and sees, within this range
  /// and in line of sight, every place of the density it would see; the ones covering the most
  /// density watch first. 0 keeps every released camera on. >= 0.
  double sentinel_spacing = 6.0;
};

/// @throws InputError naming the field and its value when a field is out of range.
void Validate(const SchedulerConfig& config);

/// A target being handed from one camera to another (make before break).
struct Handover {
  int from_robot = 0;    ///< the robot that observed it before
  double elapsed = 0.0;  ///< time since the handover began (s)
};

/// What the scheduler remembers between decisions. Plain value.
struct SchedulerMemory {
  std::map<int, int> observer_of_target;  ///< target id -> robot id of the last decision
  std::vector<std::vector<int>> groups;   ///< balanced: the last decision's groups (target ids)
  double since_change = 0.0;              ///< balanced: time since the groups last changed (s)
  double since_count_change = 0.0;    ///< balanced: time since the camera count last changed (s)
  int last_count_change = 0;          ///< balanced: +1 or -1, the direction of that change; 0 none
  std::map<int, Handover> handovers;  ///< balanced: target id -> its handover in progress
  std::map<int, double> unserved;     ///< balanced: target id -> time left out so far (s)
  /// balanced: target id -> time since its observer last changed (s); absent before any change
  std::map<int, double> since_handoff;
};

/// Where a released robot waits, and whether its camera watches (balanced prepositioning).
struct Standby {
  int robot_id = 0;       ///< a released robot
  Vector2 p_W{0.0, 0.0};  ///< where it waits (m, in W): its standby point or where it stands
  bool move = false;      ///< it drives to p_W; false: it stops where it is
  bool watching = true;   ///< false: its camera sleeps (another released camera covers it)
};

/// One camera's job.
struct Assignment {
  int robot_id = 0;              ///< the robot that observes
  std::vector<int> target_ids;   ///< the group it observes (ascending ids)
  Pose2 goal;                    ///< where to go (m) and the view direction there (rad)
  double predicted_value = 0.0;  ///< E_combined at the goal for the group as predicted, [0, 1]
  bool unique = true;            ///< whether the group's optimum is a single global maximum
  double distance = 0.0;         ///< straight-line distance from the robot to the goal (m)
  bool handoff = false;          ///< true when some target of the group changes observer
  /// The goal is where the robot meets the group's moving optimum (balanced): it waits there
  /// rather than following the group until the next decision.
  bool meet = false;
  /// Targets handed to another camera that this one keeps in view until the new camera has
  /// them (balanced). Not part of its group; an assignment may hold only these.
  std::vector<int> watching;
};

/// The decision of one step.
struct Decision {
  std::vector<Assignment> assignments;       ///< one per observed group
  std::vector<int> released;                 ///< robots not assigned: they stop (ascending ids)
  std::vector<int> depleted;                 ///< robots left out for an empty battery
  std::vector<std::vector<int>> unobserved;  ///< groups no robot was left for (target ids)
  std::vector<std::string> warnings;         ///< human-readable notes (more groups than robots)
  /// Cameras observing a group (assignments with targets; handovers' old cameras not counted).
  int camera_count = 0;
  /// balanced with a density: one entry per released robot (ascending ids); empty otherwise.
  std::vector<Standby> standby;
};

/// The result of one step: the decision and the memory for the next step.
struct ScheduleResult {
  Decision decision;
  SchedulerMemory memory;
};

/// A group of targets that one camera observes, with its optimal placement.
struct TargetGroup {
  std::vector<int> members;  ///< indices into the target list (ascending)
  Placement placement;       ///< eq. (4)/(5) for those targets
};

/// How GroupTargets splits targets.
enum class GroupingMethod {
  kAuto,    ///< exact up to exact_partition_limit targets, greedy beyond
  kExact,   ///< exact search over all set partitions (at most 10 targets)
  kGreedy,  ///< greedy merging
};

/// Step 2 of the algorithm: the fewest groups such that every group's optimum is unique and at
/// least `threshold`, or every target alone. Among the partitions with that many groups, the one
/// with the highest summed evaluation of its targets.
/// - Exact: set partitions by increasing number of blocks (restricted growth strings); each
///   block's placement is computed once. Exponential: Bell(K) partitions.
/// - Greedy: if all targets fit one camera, one group; otherwise start from singletons and merge,
///   best merged value first, the pair of groups whose union still qualifies; pairs are screened
///   by distance (two targets farther apart than 2 (d_opt + sigma sqrt(-2 ln threshold)) cannot
///   share a camera at the threshold). O(K^2) placements.
/// @throws InputError as OptimalPlacement, or for kExact with more than 10 targets.
std::vector<TargetGroup> GroupTargets(const std::vector<Pose2>& targets,
                                      const EvaluationParams& params, const Region& region,
                                      double threshold, const PlacementOptions& options,
                                      GroupingMethod method, int exact_partition_limit = 6);

/// One scheduling step (steps 2-4 of section IV.B, and the balanced policy). `density`, when
/// given, places the balanced policy's released robots (Decision::standby).
/// @throws InputError for duplicate ids, non-finite states, a speed <= 0, an invalid config, or a
/// target outside the region or inside an obstacle (naming the robot or target id).
ScheduleResult Schedule(const std::vector<RobotState>& robots,
                        const std::vector<TargetEstimate>& targets, const Region& region,
                        const SchedulerConfig& config, const SchedulerMemory& memory = {},
                        const TransitDensity* density = nullptr);

/// The earliest time (s) at which a robot at p_R moving at up to `speed` (m/s) can meet a point
/// that starts at p_0 and moves at `velocity` (m/s), all in W; +infinity when it cannot.
double InterceptTime(const Vector2& p_R, double speed, const Vector2& p_0, const Vector2& velocity);

/// balanced: whether a camera at `p_W` (m, in W) sees next to nothing of the targets `group`
/// (ids) from there: E (EvaluateInRegion, the camera aimed at best) below
/// config.handover_floor, or none of them among `targets`. A camera handing a target over keeps
/// it in view on its way to such a group (make before break: the scheduler keeps the watch, the
/// loop aims the camera at it).
bool OutOfViewOfGroup(const Vector2& p_W, const std::vector<int>& group,
                      const std::vector<TargetEstimate>& targets, const Region& region,
                      const SchedulerConfig& config);

/// Minimum-cost assignment of rows to columns (Kuhn-Munkres, in the shortest augmenting path
/// form of Jonker and Volgenant, 1987), for a rows x cols cost matrix (row-major) with
/// rows <= cols. Returns the column of each row. O(rows^2 cols).
std::vector<int> MinCostAssignment(const std::vector<double>& cost, int rows, int cols);

}  // namespace vantage
