#pragma once

// The balanced policy's stages beyond the paper's (vantage/schedule/scheduler.h): holding the
// groups, fitting them to the team, the intercept cost and make before break. Internal to the
// schedule module.

#include <limits>
#include <vector>

#include "vantage/schedule/scheduler.h"

namespace vantage::balanced {

// The ids of the members (indices into `targets`), ascending.
std::vector<int> IdsOf(const std::vector<int>& members, const std::vector<TargetEstimate>& targets);

// The members' poses now (indices into `targets`).
std::vector<Pose2> PosesOf(const std::vector<int>& members,
                           const std::vector<TargetEstimate>& targets);

// The members' poses (indices into `targets`) `t` seconds ahead at their estimated velocities;
// a member whose prediction leaves the free region keeps its present position.
std::vector<Pose2> PredictedPoses(const std::vector<int>& members,
                                  const std::vector<TargetEstimate>& targets, double t,
                                  const Region& region);

// How long (s) the `rank`-th nearest of `robots` (0: the nearest) needs to drive straight to the
// group's optimum, at most max_prediction (also when there are not that many robots).
double ArrivalTime(const TargetGroup& group, const std::vector<RobotState>& robots,
                   const SchedulerConfig& config, size_t rank);

// Whether one camera still sees the group's members (predicted `t` seconds ahead) with a single
// best position worth at least `floor`.
bool LastsUntil(const TargetGroup& group, const std::vector<TargetEstimate>& targets, double t,
                double floor, const Region& region, const SchedulerConfig& config);

// The groups to use: the last decision's groups on the current estimates while they are held
// (SchedulerConfig::hold_time) and still good enough (threshold - hold_margin), now and
// predicted to when a second of `robots` could get to a group's optimum, else `groups`. Targets
// dropped since leave their groups; targets found since are grouped among themselves as in
// `groups`.
std::vector<TargetGroup> HoldGroups(const std::vector<TargetGroup>& groups,
                                    const std::vector<TargetEstimate>& targets,
                                    const std::vector<RobotState>& robots, const Region& region,
                                    const SchedulerConfig& config, const SchedulerMemory& memory);

// With more groups than `robots`: merges groups while one camera sees a merged group better (in
// summed, weighted E) than either group's camera sees its own. The assignment leaves out what
// is still too many (ServeBenefit).
std::vector<TargetGroup> FitToTeam(std::vector<TargetGroup> groups,
                                   const std::vector<TargetEstimate>& targets, int robots,
                                   const Region& region, const SchedulerConfig& config,
                                   const SchedulerMemory& memory);

// How a robot drives to a moving group: pursue its optimum; meet the optimum where it will be
// (MeetLead ahead, plus ViewPlan::later), waiting there until it comes; or wait for it where the
// robot stands.
enum class Law { kPursue, kMeet, kWait };

// What `robot` serving `group` would see over SchedulerConfig::plan_horizon, simulated in
// steps of 0.25 s with the group moving at its estimated velocities (for at most max_prediction)
// and the robot driving at full speed toward its goal, under the best of the laws.
struct ViewPlan {
  double view = 0.0;  // the integral of the group's E over the plan (s)
  double lost = 0.0;  // the integral of what a camera at the moving optimum sees more (s)
  double first_good = std::numeric_limits<double>::infinity();  // first time (s) E reaches
  // the threshold, or nine tenths of what the optimum offers when that is less; +inf if never
  double travel = 0.0;  // distance driven (m)
  Law law = Law::kPursue;
  // Meet: how much later (s) than the intercept the robot meets the optimum. A group faster
  // than the robot, walking toward it, is seen longest from well ahead of it: met at the
  // intercept, it passes the robot soon after.
  double later = 0.0;
};
// What a plan needs of a group, the same for every robot: per plan step (dt apart, over
// plan_horizon) the members' predicted poses and what a camera at the moving optimum sees.
struct GroupForecast {
  double dt = 0.0;                        // s
  Vector2 velocity{0.0, 0.0};             // the members' mean velocity (m/s)
  double good = 0.0;                      // the E that counts as a good view
  std::vector<std::vector<Pose2>> poses;  // steps + 1 entries
  std::vector<double> ideal;              // E at the moving optimum, steps + 1 entries
  double ideal_view = 0.0;     // the integral of `ideal` over the plan (s), as plans integrate
  std::vector<double> drift;   // per member, the farthest its predicted pose gets from now (m)
  std::vector<Vector2> front;  // per member, the unit vector of its facing (plus view_angle)
};

// What a robot serving `group` under `plan` is worth over max_unserved, in periods of full view:
// the members' E from the group's optimum, each weighted (the targets served keep their cameras;
// a target left out for max_unserved outweighs the rest when the robot gets it a good view within
// max_unserved), times the share of the optimum's view the robot gets over its plan (a group
// the robot cannot keep up with is worth little to it). With more groups than robots the
// assignment subtracts it from the cost, so the robots serve what is worth most for their travel.
double ServeBenefit(const TargetGroup& group, const ViewPlan& plan,
                    const std::vector<TargetEstimate>& targets, const Region& region,
                    const SchedulerConfig& config, const SchedulerMemory& memory);

GroupForecast Forecast(const TargetGroup& group, const std::vector<TargetEstimate>& targets,
                       const Region& region, const SchedulerConfig& config);

ViewPlan PlanView(const RobotState& robot, const TargetGroup& group, const GroupForecast& forecast,
                  const Region& region, const SchedulerConfig& config);

// `group` with its optimum replaced by its k-th maximum (Placement::maxima; 0 is the optimum).
TargetGroup AtMaximum(const TargetGroup& group, size_t k);

// Of a group's near-equal maxima (a target facing a wall is seen as well from either side along
// it), the index of the one nearest to `robot` (the first on ties): the optimum alone would send
// a robot round the target to the far side.
size_t NearestMaximum(const RobotState& robot, const TargetGroup& group);

// How far ahead (s) a robot meeting `group` aims: the intercept of the group's optimum moving
// with the group's mean velocity, or the straight drive to it when it cannot catch up, at most
// max_prediction; 0 (pursue) when the robot is within sigma of an optimum moving away from it.
double MeetLead(const RobotState& robot, const TargetGroup& group,
                const std::vector<TargetEstimate>& targets, const SchedulerConfig& config);

// Whether any of the targets (ids) changed cameras less than hold_time ago.
bool RecentlyHandedOver(const std::vector<int>& ids, const SchedulerMemory& memory,
                        const SchedulerConfig& config);

// The cost of `robot` taking `group`, in periods of lost full view (see Schedule).
double InterceptCost(const RobotState& robot, const TargetGroup& group, const ViewPlan& plan,
                     const std::vector<TargetEstimate>& targets, const Region& region,
                     bool incumbent, const SchedulerConfig& config);

// A lower bound on InterceptCost for a robot that is not the incumbent, whichever of the
// group's maxima it serves, needing no plan: at plan step k (t_k s) the robot is within
// max_speed * t_k of where it stands, so each member's E_dist (eq. 1) and E_facing (eq. 2) there
// are at most their largest on that disc, E (eq. 5) at most their product, the view lost at
// least what the moving optimum (`forecast.ideal`) sees beyond that (plus the straight drive to
// the nearest maximum when even the most it could see is next to nothing), and the trip's energy
// at least 0.
double InterceptCostBound(const RobotState& robot, const TargetGroup& group,
                          const GroupForecast& forecast, const SchedulerConfig& config);

// Make before break: targets handed to a new camera stay on their old camera's watch list while
// it still sees them better. Updates `decision` and the handovers of `next`.
// target it hands over, as the loop aims it (loop/act.cc).
bool WatchesOnTheWay(const RobotState& robot, const Assignment& job,
                     const std::vector<TargetEstimate>& targets, const Region& region,
                     const SchedulerConfig& config);

void MakeBeforeBreak(const std::vector<RobotState>& robots,
                     const std::vector<TargetEstimate>& targets, const Region& region,
                     const SchedulerConfig& config, const SchedulerMemory& memory,
                     Decision& decision, SchedulerMemory& next);

// The memory of the groups, the camera count and the targets left out after `decision`.
void RememberGroups(const std::vector<RobotState>& robots, const Decision& decision,
                    const std::vector<TargetEstimate>& targets, const Region& region,
                    const SchedulerConfig& config, const SchedulerMemory& memory,
                    SchedulerMemory& next);

// Where the released robots of `decision` wait and which keep watching: StandbyPoints for as
// many as there are, matched by least total distance; a robot moves only when its point covers
// standby_gain times what its place covers. Then the robots covering the most density keep their
// cameras on, each sentinel_spacing from the others.
std::vector<Standby> Preposition(const std::vector<RobotState>& robots, const Decision& decision,
                                 const TransitDensity& density, const Region& region,
                                 const SchedulerConfig& config);

}  // namespace vantage::balanced
