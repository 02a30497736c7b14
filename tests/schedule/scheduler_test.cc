#include "vantage/schedule/scheduler.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vantage/core/error.h"
#include "vantage/schedule/kinematic.h"

namespace vantage {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TargetEstimate Walker(int id, double x, double y, double heading, double speed) {
  TargetEstimate t;
  t.id = id;
  t.pose = {x, y, heading};
  t.velocity = speed * UnitVector(heading);
  return t;
}

RobotState Robot(int id, double x, double y, double max_speed = 0.6) {
  RobotState r;
  r.id = id;
  r.pose = {x, y, 0.0};
  r.max_speed = max_speed;
  return r;
}

const Assignment* JobOf(const Decision& d, int robot_id) {
  for (const Assignment& a : d.assignments) {
    if (a.robot_id == robot_id) return &a;
  }
  return nullptr;
}

std::string ErrorOf(const std::vector<RobotState>& robots,
                    const std::vector<TargetEstimate>& targets) {
  try {
    Schedule(robots, targets, MakeBoxRegion(-10, -10, 10, 10), {});
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// The paper's Figs. 4 and 5: two objects at constant, different speeds converge; two cameras.
KinematicScene Fig5Scene() {
  KinematicScene s;
  s.region = MakeBoxRegion(-8, -4, 8, 12);
  s.targets = {Walker(1, -4.0, 0.0, 1.0, 0.5), Walker(2, 2.0, 0.0, 1.9, 0.25)};
  s.robots = {Robot(1, 1.5, 2.5), Robot(2, -3.5, 2.0)};
  s.dt = 0.05;
  s.duration = 10.0;
  s.scheduler.period = 0.25;
  return s;
}

// The paper's Figs. 6 and 7: two objects walk a hallway left to right at different speeds past
// eight cameras.
KinematicScene HallwayScene() {
  KinematicScene s;
  s.region = MakeBoxRegion(-8, -2, 10, 4);
  s.targets = {Walker(1, -6.0, 0.0, 0.0, 0.6), Walker(2, -5.5, 0.3, 0.0, 0.3)};
  for (int i = 0; i < 8; ++i) {
    RobotState r = Robot(i + 1, -6.0 + 2.0 * i, 3.0);
    r.pose.theta = -M_PI / 2;
    s.robots.push_back(r);
  }
  s.dt = 0.05;
  s.duration = 10.0;
  s.scheduler.period = 0.25;
  return s;
}

// The first scheduling time at which the camera count differs from the initial one.
double FirstCountChange(const KinematicRun& run, int* before, int* after) {
  *before = -1;
  for (const KinematicRecord& r : run.records) {
    if (!r.scheduled) continue;
    if (*before < 0) *before = r.decision.camera_count;
    if (r.decision.camera_count != *before) {
      *after = r.decision.camera_count;
      return r.time - 0.05;
    }
  }
  return -1.0;
}

TEST(ScheduleTest, ConflictGivesTheSecondPositionToTheNextClosestRobot) {
  // Two far-apart targets, one camera each. Robot 1 is closest to both optimal positions but
  // nearer the first; robot 2 is next closest to the second; robot 3 is far away.
  const std::vector<TargetEstimate> targets = {Walker(1, -3.0, 0.0, M_PI / 2, 0.0),
                                               Walker(2, 4.0, 0.0, M_PI / 2, 0.0)};
  const std::vector<RobotState> robots = {Robot(1, -1.0, 2.0), Robot(2, -5.0, 2.5),
                                          Robot(3, 9.0, -9.0)};
  const Decision d = Schedule(robots, targets, MakeBoxRegion(-10, -10, 10, 10), {}).decision;
  ASSERT_EQ(d.camera_count, 2);
  ASSERT_NE(JobOf(d, 1), nullptr);
  ASSERT_NE(JobOf(d, 2), nullptr);
  EXPECT_THAT(JobOf(d, 1)->target_ids, ElementsAre(1));  // nearer: (-3, 2) at 2 m
  EXPECT_THAT(JobOf(d, 2)->target_ids, ElementsAre(2));  // robot 2 is 9.0 m from (4, 2)...
  EXPECT_THAT(d.released, ElementsAre(3));               // ...robot 3 is 12.1 m away
  EXPECT_NEAR(JobOf(d, 1)->goal.x, -3.0, 1e-9);
  EXPECT_NEAR(JobOf(d, 1)->goal.y, 2.0, 1e-9);
  EXPECT_NEAR(JobOf(d, 1)->goal.theta, -M_PI / 2, 1e-9);
}

TEST(ScheduleTest, Fig5CameraCountFallsWhenOneCameraCanSeeBoth) {
  const KinematicRun run = RunKinematic(Fig5Scene());
  // At first camera 1 observes object 2 and camera 2 observes object 1.
  const Decision& first = run.records.front().decision;
  ASSERT_EQ(first.camera_count, 2);
  EXPECT_THAT(JobOf(first, 1)->target_ids, ElementsAre(2));
  EXPECT_THAT(JobOf(first, 2)->target_ids, ElementsAre(1));
  int before = 0;
  int after = 0;
  const double t = FirstCountChange(run, &before, &after);
  EXPECT_EQ(before, 2);
  EXPECT_EQ(after, 1);
  // The paper reports about 5 s; the joint optimum reaches 0.5 between 5 and 6 s here.
  EXPECT_GT(t, 4.5);
  EXPECT_LT(t, 6.0);
  // Then camera 1, the closest to the joint optimum, observes both; camera 2 is released.
  const Decision& last = run.records.back().decision.assignments.empty()
                             ? run.records[run.records.size() - 5].decision
                             : run.records.back().decision;
  ASSERT_EQ(last.assignments.size(), 1u);
  EXPECT_EQ(last.assignments[0].robot_id, 1);
  EXPECT_THAT(last.assignments[0].target_ids, ElementsAre(1, 2));
  EXPECT_THAT(last.released, ElementsAre(2));
  EXPECT_GE(last.assignments[0].predicted_value, 0.5);
}

TEST(ScheduleTest, ReleasedRobotsStop) {
  const KinematicScene scene = Fig5Scene();
  const KinematicRun run = RunKinematic(scene);
  int before = 0;
  int after = 0;
  const double t_release = FirstCountChange(run, &before, &after);
  ASSERT_GT(t_release, 0.0);
  double moved_after = 0.0;
  double moved_before = 0.0;
  for (const KinematicRecord& r : run.records) {
    (r.time > t_release + 0.01 ? moved_after : moved_before) += r.sample.robot_distance[1];
  }
  EXPECT_GT(moved_before, 0.5);
  EXPECT_EQ(moved_after, 0.0);
}

TEST(ScheduleTest, HallwayCameraCountRisesWhenTheObjectsDrawApart) {
  const KinematicRun run = RunKinematic(HallwayScene());
  const Decision& first = run.records.front().decision;
  ASSERT_EQ(first.camera_count, 1);
  EXPECT_THAT(first.assignments[0].target_ids, ElementsAre(1, 2));
  int before = 0;
  int after = 0;
  const double t = FirstCountChange(run, &before, &after);
  EXPECT_EQ(after, 2);
  EXPECT_GT(t, 4.0);
  EXPECT_LT(t, 6.0);
  // The camera that observed both keeps the slower object; another is called in for the faster.
  const int first_robot = first.assignments[0].robot_id;
  const Decision& later = run.records.back().decision.assignments.empty()
                              ? run.records[run.records.size() - 5].decision
                              : run.records.back().decision;
  ASSERT_EQ(later.assignments.size(), 2u);
  ASSERT_NE(JobOf(later, first_robot), nullptr);
  EXPECT_THAT(JobOf(later, first_robot)->target_ids, ElementsAre(2));
}

TEST(ScheduleTest, ExhaustedBatteryDropsOutAndItsTargetIsReassigned) {
  KinematicScene s;
  s.region = MakeBoxRegion(-8, -8, 8, 8);
  s.targets = {Walker(1, 0.0, 0.0, M_PI / 2, 0.2)};
  RobotState weak = Robot(1, 0.5, 2.0);
  weak.charge = 10.0;  // J: a few seconds of driving
  s.robots = {weak, Robot(2, 4.0, 2.0)};
  s.duration = 8.0;
  s.scheduler.period = 0.5;
  const KinematicRun run = RunKinematic(s);  // paper: the closest robot goes until it is empty
  EXPECT_EQ(run.records.front().decision.assignments.at(0).robot_id, 1);
  const Decision& last = run.records[run.records.size() - 10].decision;
  EXPECT_THAT(last.depleted, ElementsAre(1));
  ASSERT_EQ(last.assignments.size(), 1u);
  EXPECT_EQ(last.assignments[0].robot_id, 2);
  EXPECT_TRUE(std::any_of(run.records.begin(), run.records.end(), [](const KinematicRecord& r) {
    return r.scheduled && !r.decision.assignments.empty() && r.decision.assignments[0].handoff;
  }));
  EXPECT_LE(run.summary.energy[0], 10.0 + 1.5);  // its charge, and at most one step beyond

  // Balanced: the same hand-over, decided in one step from the empty battery.
  SchedulerConfig config;
  config.policy = Policy::kBalanced;
  RobotState empty = Robot(1, 0.0, 2.0);
  empty.charge = 0.0;
  SchedulerMemory memory;
  memory.observer_of_target[1] = 1;
  const Decision d =
      Schedule({empty, Robot(2, 4.0, 2.0)}, s.targets, s.region, config, memory).decision;
  EXPECT_THAT(d.depleted, ElementsAre(1));
  ASSERT_EQ(d.assignments.size(), 1u);
  EXPECT_EQ(d.assignments[0].robot_id, 2);
  EXPECT_TRUE(d.assignments[0].handoff);
}

TEST(ScheduleTest, HysteresisKeepsTheObserverWhenAnotherIsBarelyCloser) {
  const std::vector<TargetEstimate> targets = {Walker(1, 0.0, 0.0, M_PI / 2, 0.0)};
  // The goal is (0, 2); robot 2 is 1 cm closer than robot 1, which observed the target last.
  const std::vector<RobotState> robots = {Robot(1, 1.0, 2.0), Robot(2, -0.99, 2.0)};
  SchedulerMemory memory;
  memory.observer_of_target[1] = 1;
  SchedulerConfig config;
  const Region region = MakeBoxRegion(-5, -5, 5, 5);
  config.policy = Policy::kPaper;
  const Decision paper = Schedule(robots, targets, region, config, memory).decision;
  EXPECT_EQ(paper.assignments.at(0).robot_id, 2);
  EXPECT_TRUE(paper.assignments.at(0).handoff);
  config.policy = Policy::kBalanced;
  const ScheduleResult balanced = Schedule(robots, targets, region, config, memory);
  EXPECT_EQ(balanced.decision.assignments.at(0).robot_id, 1);
  EXPECT_FALSE(balanced.decision.assignments.at(0).handoff);
  // Swap roles: the margin protects whoever holds the target, so there is no ping-pong.
  memory.observer_of_target[1] = 2;
  const std::vector<RobotState> swapped = {Robot(1, 0.99, 2.0), Robot(2, -1.0, 2.0)};
  EXPECT_EQ(Schedule(swapped, targets, region, config, memory).decision.assignments.at(0).robot_id,
            2);
  // A large gain still hands off.
  const std::vector<RobotState> far = {Robot(1, 4.0, -4.0), Robot(2, 0.2, 2.0)};
  memory.observer_of_target[1] = 1;
  const ScheduleResult handed = Schedule(far, targets, region, config, memory);
  EXPECT_EQ(handed.decision.assignments.at(0).robot_id, 2);
  EXPECT_EQ(handed.memory.since_handoff.at(1), 0.0);
  // But a handoff is not undone within hold_time while the new camera gets a good view in its
  // plan: robot 2, handed the target a second ago and 3 m (5 s) from the goal, keeps it although
  // robot 1 stands next to the goal.
  const std::vector<RobotState> back = {Robot(1, 0.2, 2.0), Robot(2, 3.0, 2.0)};
  memory.observer_of_target[1] = 2;
  memory.since_handoff[1] = 1.0;
  const ScheduleResult kept = Schedule(back, targets, region, config, memory);
  EXPECT_EQ(kept.decision.assignments.at(0).robot_id, 2);
  EXPECT_NEAR(kept.memory.since_handoff.at(1), 1.0 + config.period, 1e-12);
  memory.since_handoff[1] = config.hold_time;
  EXPECT_EQ(Schedule(back, targets, region, config, memory).decision.assignments.at(0).robot_id, 1);
}

TEST(ScheduleTest, BalancedSparesARobotLowOnCharge) {
  const std::vector<TargetEstimate> targets = {Walker(1, 0.0, 0.0, M_PI / 2, 0.0)};
  RobotState low = Robot(1, 1.0, 2.0);
  low.charge = 60.0;  // J: the 1 m trip would take a third of it
  const std::vector<RobotState> robots = {low, Robot(2, -1.5, 2.0)};
  const Region region = MakeBoxRegion(-5, -5, 5, 5);
  SchedulerConfig config;
  EXPECT_EQ(Schedule(robots, targets, region, config).decision.assignments.at(0).robot_id, 1);
  config.policy = Policy::kBalanced;
  EXPECT_EQ(Schedule(robots, targets, region, config).decision.assignments.at(0).robot_id, 2);
}

TEST(ScheduleTest, BalancedAimsWhereTheTargetWillBe) {
  const std::vector<TargetEstimate> targets = {Walker(1, 0.0, 0.0, 0.0, 0.5)};  // walks +x
  const std::vector<RobotState> robots = {Robot(1, 2.0, 3.0, 1.0)};
  const Region region = MakeBoxRegion(-10, -10, 10, 10);
  SchedulerConfig config;
  const Assignment paper = Schedule(robots, targets, region, config).decision.assignments.at(0);
  EXPECT_NEAR(paper.goal.x, 2.0, 1e-9);
  EXPECT_FALSE(paper.meet);
  config.policy = Policy::kBalanced;
  const Assignment ahead = Schedule(robots, targets, region, config).decision.assignments.at(0);
  // The optimum (2, 0) moves +x at 0.5 m/s; the robot, 3 m off at 1 m/s, meets it when
  // 0.25 t^2 + 9 = t^2: t = sqrt(12) s, 0.5 sqrt(12) m further on.
  EXPECT_NEAR(ahead.goal.x, 2.0 + 0.5 * std::sqrt(12.0), 0.03);
  EXPECT_NEAR(ahead.goal.y, 0.0, 1e-9);
  EXPECT_TRUE(ahead.meet);
}

TEST(ScheduleTest, BalancedRanksUnreachableRobotsLastAndWarnsWhenOnlyTheyRemain) {
  const std::vector<TargetEstimate> targets = {Walker(1, 0.0, 0.0, M_PI / 2, 0.0)};
  const Region region = MakeBoxRegion(-5, -5, 5, 5);
  SchedulerConfig config;
  config.policy = Policy::kBalanced;
  RobotState nearly_empty = Robot(1, 0.0, 2.0);  // on the goal: no trip, almost no charge
  nearly_empty.charge = 0.0005;
  RobotState short_of_charge = Robot(2, 0.5, 2.0);  // 0.5 m away, needs about 11 J
  short_of_charge.charge = 1.0;
  const Decision d = Schedule({nearly_empty, short_of_charge}, targets, region, config).decision;
  EXPECT_EQ(d.assignments.at(0).robot_id, 1);
  // Alone and unable to get there: still assigned (an imperfect view beats none), with a warning.
  const Decision alone = Schedule({short_of_charge}, targets, region, config).decision;
  ASSERT_EQ(alone.assignments.size(), 1u);
  ASSERT_EQ(alone.warnings.size(), 1u);
  EXPECT_THAT(alone.warnings[0], HasSubstr("robot 2 has 1 J but needs about"));
}

TEST(ScheduleTest, BalancedSplitsAGroupThatWillDrawApartBeforeTheCameraArrives) {
  KinematicScene hallway = HallwayScene();
  SchedulerConfig config;
  const std::vector<TargetEstimate>& targets = hallway.targets;
  const Decision paper = Schedule(hallway.robots, targets, hallway.region, config).decision;
  EXPECT_EQ(paper.camera_count, 1);
  config.policy = Policy::kBalanced;
  config.max_prediction = 8.0;
  const Decision balanced = Schedule(hallway.robots, targets, hallway.region, config).decision;
  EXPECT_EQ(balanced.camera_count, 2);
  for (const Assignment& a : balanced.assignments) EXPECT_GE(a.predicted_value, 0.5);
}

TEST(ScheduleTest, MoreGroupsThanRobotsAssignsWhatItCanAndWarns) {
  const std::vector<TargetEstimate> targets = {Walker(1, -8.0, 0.0, M_PI / 2, 0.0),
                                               Walker(2, 0.0, 0.0, M_PI / 2, 0.0),
                                               Walker(3, 8.0, 0.0, M_PI / 2, 0.0)};
  const std::vector<RobotState> robots = {Robot(1, -7.0, 2.0), Robot(2, 7.0, 2.0)};
  for (Policy policy : {Policy::kPaper, Policy::kBalanced}) {
    SchedulerConfig config;
    config.policy = policy;
    const Decision d = Schedule(robots, targets, MakeBoxRegion(-10, -10, 10, 10), config).decision;
    EXPECT_EQ(d.camera_count, 2);  // cameras, not groups
    ASSERT_EQ(d.assignments.size(), 2u);
    EXPECT_THAT(JobOf(d, 1)->target_ids, ElementsAre(1));
    EXPECT_THAT(JobOf(d, 2)->target_ids, ElementsAre(3));
    EXPECT_THAT(d.unobserved, ElementsAre(ElementsAre(2)));
    ASSERT_EQ(d.warnings.size(), 1u);
    EXPECT_THAT(d.warnings[0], HasSubstr("3 camera groups but 2 robots"));
  }
}

TEST(ScheduleTest, NoTargetsReleasesEveryone) {
  const Decision d =
      Schedule({Robot(2, 0, 0), Robot(1, 1, 1)}, {}, MakeBoxRegion(-5, -5, 5, 5), {}).decision;
  EXPECT_THAT(d.released, ElementsAre(1, 2));
  EXPECT_TRUE(d.assignments.empty());
}

TEST(ScheduleTest, RejectsBadStates) {
  const TargetEstimate target = Walker(1, 0.0, 0.0, 0.0, 0.0);
  RobotState nan_robot = Robot(4, 0.0, 0.0);
  nan_robot.pose.y = std::nan("");
  EXPECT_THAT(ErrorOf({nan_robot}, {target}), HasSubstr("robot 4 pose is (0, nan, 0)"));
  TargetEstimate nan_target = target;
  nan_target.pose.theta = std::nan("");
  EXPECT_THAT(ErrorOf({Robot(1, 0, 0)}, {nan_target}), HasSubstr("target 1 pose is (0, 0, nan)"));
  TargetEstimate nan_velocity = target;
  nan_velocity.velocity.x() = INFINITY;
  EXPECT_THAT(ErrorOf({Robot(1, 0, 0)}, {nan_velocity}), HasSubstr("target 1 velocity is (inf"));
  EXPECT_THAT(ErrorOf({Robot(1, 0, 0), Robot(1, 1, 1)}, {target}),
              HasSubstr("robot id 1 appears twice"));
  EXPECT_THAT(ErrorOf({Robot(1, 0, 0, 0.0)}, {target}), HasSubstr("robot 1 max_speed is 0"));
  EXPECT_THAT(ErrorOf({Robot(1, 0, 0)}, {Walker(1, 20.0, 0.0, 0.0, 0.0)}),
              HasSubstr("target 1 at (20, 0) is outside the region"));
  EXPECT_THROW(ParsePolicy("greedy"), InputError);
}

// The balanced assignment simulates only the plans that can change it; on seeded random teams
// (2 to 40 robots, 1 to 12 walkers at up to 1.2 m/s, a pillar, four decisions in a row, so that
// incumbents, holds and handovers take part) it decides exactly as simulating every plan does.
TEST(ScheduleTest, BalancedPrunedPlansDecideAsEveryPlanDoes) {
  std::mt19937 rng(20261221);
  int compared = 0;
  for (int scene = 0; scene < 40; ++scene) {
    const int n_robots = std::uniform_int_distribution<int>(2, 40)(rng);
    const int n_targets = std::uniform_int_distribution<int>(1, 12)(rng);
    const double side = 4.0 + 2.0 * std::sqrt(static_cast<double>(n_targets + n_robots));
    std::uniform_real_distribution<double> coord(-side, side);
    std::uniform_real_distribution<double> angle(-M_PI, M_PI);
    std::uniform_real_distribution<double> speed(0.0, 1.2);
    const Region region =
        MakeRegion(Polygon{{{-side, -side}, {side, -side}, {side, side}, {-side, side}}},
                   {MakeObstacle(Polygon{{{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}}}, 1.0,
                                 "pillar")});
    std::vector<RobotState> robots;
    for (int r = 0; r < n_robots; ++r) {
      RobotState robot = Robot(r, coord(rng), coord(rng), 0.5);
      robot.charge = std::uniform_real_distribution<double>(300.0, 2000.0)(rng);
      if (!IsFree(region, robot.pose.position())) robot.pose.x = side - 0.5;
      robots.push_back(robot);
    }
    std::vector<TargetEstimate> targets;
    for (int t = 0; t < n_targets; ++t) {
      TargetEstimate target = Walker(t, coord(rng), coord(rng), angle(rng), speed(rng));
      if (!IsFree(region, target.pose.position())) target.pose.y = side - 0.5;
      targets.push_back(target);
    }
    SchedulerConfig pruned;
    pruned.policy = Policy::kBalanced;
    SchedulerConfig every = pruned;
    every.prune_plans = false;
    SchedulerMemory memory;
    for (int step = 0; step < 4; ++step) {
      const ScheduleResult a = Schedule(robots, targets, region, pruned, memory);
      const ScheduleResult b = Schedule(robots, targets, region, every, memory);
      ASSERT_EQ(a.decision.assignments.size(), b.decision.assignments.size()) << scene;
      for (size_t i = 0; i < a.decision.assignments.size(); ++i) {
        const Assignment& x = a.decision.assignments[i];
        const Assignment& y = b.decision.assignments[i];
        EXPECT_EQ(x.robot_id, y.robot_id) << "scene " << scene << " step " << step;
        EXPECT_EQ(x.target_ids, y.target_ids) << "scene " << scene << " step " << step;
        EXPECT_EQ(x.goal.x, y.goal.x) << "scene " << scene << " step " << step;
        EXPECT_EQ(x.goal.y, y.goal.y) << "scene " << scene << " step " << step;
        EXPECT_EQ(x.watching, y.watching) << "scene " << scene << " step " << step;
        ++compared;
      }
      EXPECT_EQ(a.decision.released, b.decision.released) << scene;
      EXPECT_EQ(a.decision.camera_count, b.decision.camera_count) << scene;
      // One period on: robots drive toward their goals, walkers walk.
      memory = a.memory;
      for (const Assignment& job : a.decision.assignments) {
        RobotState& robot = robots[job.robot_id];
        const Vector2 to = job.goal.position() - robot.pose.position();
        const double move = std::min(robot.max_speed * pruned.period, to.norm());
        const Vector2 next =
            robot.pose.position() + (to.norm() > 0.0 ? move / to.norm() : 0.0) * to;
        if (IsFree(region, next)) robot.pose = {next.x(), next.y(), job.goal.theta};
      }
      for (TargetEstimate& target : targets) {
        const Vector2 next = target.pose.position() + pruned.period * target.velocity;
        if (IsFree(region, next)) {
          target.pose.x = next.x();
          target.pose.y = next.y();
        } else {
          target.velocity = -target.velocity;
        }
      }
    }
  }
  EXPECT_GT(compared, 200);
}

TEST(InterceptTimeTest, StationaryFleeingAndApproachingPoints) {
  const Vector2 origin(0.0, 0.0);
  const Vector2 p_0(3.0, 0.0);  // 3 m away
  EXPECT_NEAR(InterceptTime(origin, 0.6, p_0, Vector2(0.0, 0.0)), 5.0, 1e-12);
  EXPECT_EQ(InterceptTime(origin, 0.6, origin, Vector2(1.0, 0.0)), 0.0);  // already there
  // Fleeing at the robot's speed (or faster), or across at its speed: never caught.
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(InterceptTime(origin, 0.6, p_0, Vector2(0.6, 0.0)), inf);
  EXPECT_EQ(InterceptTime(origin, 0.6, p_0, Vector2(0.9, 0.0)), inf);
  EXPECT_EQ(InterceptTime(origin, 0.6, p_0, Vector2(0.0, 0.6)), inf);
  // Head-on they close at v + s: d / (v + s), also at equal speeds.
  EXPECT_NEAR(InterceptTime(origin, 0.6, p_0, Vector2(-0.4, 0.0)), 3.0 / (0.4 + 0.6), 1e-12);
  EXPECT_NEAR(InterceptTime(origin, 0.6, p_0, Vector2(-0.6, 0.0)), 3.0 / 1.2, 1e-12);
  EXPECT_NEAR(InterceptTime(origin, 0.6, p_0, Vector2(-1.5, 0.0)), 3.0 / 2.1, 1e-12);
  // Fleeing slower: d / (s - v).
  EXPECT_NEAR(InterceptTime(origin, 0.6, p_0, Vector2(0.2, 0.0)), 3.0 / 0.4, 1e-12);
  // Crossing at 0.4 m/s: 9 + (0.4 t)^2 = (0.6 t)^2, t = sqrt(45) s.
  EXPECT_NEAR(InterceptTime(origin, 0.6, p_0, Vector2(0.0, 0.4)), std::sqrt(45.0), 1e-12);
  // Translation invariant.
  EXPECT_NEAR(InterceptTime(Vector2(-2.0, 5.0), 0.6, Vector2(1.0, 5.0), Vector2(0.0, 0.0)), 5.0,
              1e-12);
}

// Five targets 8 m or more apart (no camera can share two) for three robots.
std::vector<TargetEstimate> FiveApart() {
  return {Walker(1, -8.0, -6.0, M_PI / 2, 0.0), Walker(2, 0.0, -6.0, M_PI / 2, 0.0),
          Walker(3, 8.0, -6.0, M_PI / 2, 0.0), Walker(4, -4.0, 4.0, M_PI / 2, 0.0),
          Walker(5, 4.0, 4.0, M_PI / 2, 0.0)};
}

// Every target of `targets` is in exactly one assigned group or one unobserved group.
void ExpectEveryTargetAccountedFor(const Decision& d, const std::vector<TargetEstimate>& targets) {
  std::vector<int> ids;
  for (const Assignment& a : d.assignments)
    ids.insert(ids.end(), a.target_ids.begin(), a.target_ids.end());
  for (const std::vector<int>& g : d.unobserved) ids.insert(ids.end(), g.begin(), g.end());
  std::sort(ids.begin(), ids.end());
  std::vector<int> expected;
  for (const TargetEstimate& t : targets) expected.push_back(t.id);
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(ids, expected);
}

TEST(ScheduleTest, BalancedNeverMakesMoreGroupsThanRobotsWithCharge) {
  const std::vector<TargetEstimate> targets = FiveApart();
  const Region region = MakeBoxRegion(-10, -10, 10, 10);
  SchedulerConfig config;
  config.policy = Policy::kBalanced;
  std::vector<RobotState> robots = {Robot(1, -8.0, -3.0), Robot(2, 8.0, -3.0), Robot(3, 0.0, 7.0)};
  const Decision d = Schedule(robots, targets, region, config).decision;
  int with_targets = 0;
  for (const Assignment& a : d.assignments) with_targets += a.target_ids.empty() ? 0 : 1;
  EXPECT_EQ(with_targets, 3);  // every robot works
  EXPECT_EQ(d.camera_count, with_targets);
  EXPECT_EQ(d.unobserved.size(), 2u);
  EXPECT_TRUE(d.released.empty());
  ExpectEveryTargetAccountedFor(d, targets);
  ASSERT_FALSE(d.warnings.empty());
  EXPECT_THAT(d.warnings.back(), HasSubstr("3 robots with charge"));

  // An empty battery leaves two robots: at most two cameras.
  robots[2].charge = 0.0;
  const Decision two = Schedule(robots, targets, region, config).decision;
  with_targets = 0;
  for (const Assignment& a : two.assignments) {
    with_targets += a.target_ids.empty() ? 0 : 1;
    EXPECT_NE(a.robot_id, 3);
  }
  EXPECT_LE(with_targets, 2);
  EXPECT_EQ(two.camera_count, with_targets);
  EXPECT_THAT(two.depleted, ElementsAre(3));
  EXPECT_EQ(two.unobserved.size(), 3u);
  ExpectEveryTargetAccountedFor(two, targets);
}

TEST(ScheduleTest, BalancedMakesBeforeBreaking) {
  // Target 7 stands at the origin facing +y; its optimum is (0, 2). Robot 1 observed it and is
  // 0.3 m from the optimum but nearly empty (60 J of 2000), so it is spared: robot 2, 2 m away,
  // gets the target. From where it stands robot 1 still sees it far better.
  const std::vector<TargetEstimate> targets = {Walker(7, 0.0, 0.0, M_PI / 2, 0.0)};
  const Region region = MakeBoxRegion(-5, -5, 5, 5);
  RobotState low = Robot(1, 0.3, 2.0);
  low.charge = 60.0;
  const std::vector<RobotState> robots = {low, Robot(2, -2.0, 2.0)};
  SchedulerConfig config;
  config.policy = Policy::kBalanced;
  SchedulerMemory memory;
  memory.observer_of_target[7] = 1;
  const ScheduleResult result = Schedule(robots, targets, region, config, memory);
  const Decision& d = result.decision;
  ASSERT_NE(JobOf(d, 2), nullptr);
  EXPECT_THAT(JobOf(d, 2)->target_ids, ElementsAre(7));
  EXPECT_TRUE(JobOf(d, 2)->handoff);
  const double e_old =
      EvaluateInRegion(low.pose.position(), {targets[0].pose}, config.evaluation, region);
  const double e_new =
      EvaluateInRegion(robots[1].pose.position(), {targets[0].pose}, config.evaluation, region);
  ASSERT_GT(e_old, e_new);
  ASSERT_GE(e_old, config.handover_floor);
  // Robot 1 keeps the target in view where it stands, with nothing else to do.
  const Assignment* watch = JobOf(d, 1);
  ASSERT_NE(watch, nullptr);
  EXPECT_TRUE(watch->target_ids.empty());
  EXPECT_THAT(watch->watching, ElementsAre(7));
  EXPECT_NEAR(watch->goal.x, 0.3, 1e-12);
  EXPECT_NEAR(watch->goal.y, 2.0, 1e-12);
  EXPECT_NEAR(watch->goal.theta, AimAngle(low.pose.position(), Vector2(0.0, 0.0)), 1e-12);
  EXPECT_NEAR(watch->predicted_value, e_old, 1e-12);
  EXPECT_TRUE(d.released.empty());
  EXPECT_EQ(d.camera_count, 1);  // the watching camera does not count
  ASSERT_EQ(result.memory.handovers.count(7), 1u);
  EXPECT_EQ(result.memory.handovers.at(7).from_robot, 1);
  EXPECT_NEAR(result.memory.handovers.at(7).elapsed, config.period, 1e-12);
  EXPECT_EQ(result.memory.observer_of_target.at(7), 2);

  // The handover goes on at the next decision, and ends after handover_time.
  const ScheduleResult next = Schedule(robots, targets, region, config, result.memory);
  ASSERT_NE(JobOf(next.decision, 1), nullptr);
  EXPECT_THAT(JobOf(next.decision, 1)->watching, ElementsAre(7));
  EXPECT_NEAR(next.memory.handovers.at(7).elapsed, 2.0 * config.period, 1e-12);
  SchedulerMemory expired = result.memory;
  expired.handovers[7].elapsed = config.handover_time;
  const Decision done = Schedule(robots, targets, region, config, expired).decision;
  EXPECT_EQ(JobOf(done, 1), nullptr);
  EXPECT_THAT(done.released, ElementsAre(1));

  // An old camera that sees the target worse than the new one breaks at once.
  const std::vector<RobotState> behind = {Robot(1, 4.0, -4.0), Robot(2, 0.2, 2.0)};
  const ScheduleResult at_once = Schedule(behind, targets, region, config, memory);
  EXPECT_THAT(JobOf(at_once.decision, 2)->target_ids, ElementsAre(7));
  EXPECT_EQ(JobOf(at_once.decision, 1), nullptr);
  EXPECT_THAT(at_once.decision.released, ElementsAre(1));
  EXPECT_TRUE(at_once.memory.handovers.empty());
}

TEST(ScheduleTest, BalancedHandoverGoesOnWhenTheNewCameraChangesAgain) {
  // Robot 1 had the view of target 7 and was handing it to robot 3 (the observer in memory) when
  // robot 2 became the better choice: robot 1, which still sees it, keeps watching until robot 2
  // does, and the handover's clock runs on.
  const std::vector<TargetEstimate> targets = {Walker(7, 0.0, 0.0, M_PI / 2, 0.0)};
  const Region region = MakeBoxRegion(-5, -5, 5, 5);
  RobotState low = Robot(1, 0.3, 2.0);
  low.charge = 60.0;
  const std::vector<RobotState> robots = {low, Robot(2, -2.0, 2.0), Robot(3, 4.5, -4.5)};
  SchedulerConfig config;
  config.policy = Policy::kBalanced;
  SchedulerMemory memory;
  memory.observer_of_target[7] = 3;
  memory.handovers[7] = Handover{1, 2.0 * config.period};
  const ScheduleResult result = Schedule(robots, targets, region, config, memory);
  ASSERT_NE(JobOf(result.decision, 2), nullptr);
  EXPECT_THAT(JobOf(result.decision, 2)->target_ids, ElementsAre(7));
  ASSERT_NE(JobOf(result.decision, 1), nullptr);
  EXPECT_THAT(JobOf(result.decision, 1)->watching, ElementsAre(7));
  EXPECT_EQ(result.memory.handovers.at(7).from_robot, 1);
  EXPECT_NEAR(result.memory.handovers.at(7).elapsed, 3.0 * config.period, 1e-12);
}

TEST(ScheduleTest, BalancedSendsTheRobotThatKeepsAFastWalkerInView) {
  // The paper's hallway at 5.3 s: object 1 walks +x along y = 0 at 0.6 m/s, the robots' top
  // speed, its optimum 2 m ahead of it. Robot 4 (0, 3) reaches an oblique view soonest but then
  // falls behind; robot 5 (2, 3) gets in front of it and stays there. A camera at the moving
  // optimum would see E = 1 throughout; robot 5 loses less of that over the plan.
  const std::vector<TargetEstimate> targets = {Walker(1, -2.7, 0.0, 0.0, 0.6)};
  const Region region = MakeBoxRegion(-8, -2, 10, 4);
  const std::vector<RobotState> robots = {Robot(4, 0.0, 3.0), Robot(5, 2.0, 3.0)};
  SchedulerConfig config;
  config.policy = Policy::kBalanced;
  config.period = 0.25;
  const Decision paper = Schedule(robots, targets, region, SchedulerConfig{}).decision;
  EXPECT_EQ(paper.assignments.at(0).robot_id, 4);  // the closest to the optimum (-0.7, 0)
  const Decision d = Schedule(robots, targets, region, config).decision;
  ASSERT_EQ(d.assignments.size(), 1u);
  EXPECT_EQ(d.assignments[0].robot_id, 5);
  // It meets the walker ahead: the optimum's intercept from (2, 3), at most max_prediction on.
  EXPECT_TRUE(d.assignments[0].meet);
  EXPECT_GT(d.assignments[0].goal.x, 1.0);
  EXPECT_NEAR(d.assignments[0].goal.y, 0.0, 0.05);
}

TEST(ScheduleTest, BalancedHoldsTheGroupsWhileTheyAreStillGood) {
  // Two targets 0.6 m apart: fresh, one camera sees both.
  const std::vector<TargetEstimate> targets = {Walker(1, 0.0, 0.0, M_PI / 2, 0.0),
                                               Walker(2, 0.6, 0.0, M_PI / 2, 0.0)};
  const std::vector<RobotState> robots = {Robot(1, -0.5, 2.0), Robot(2, 1.1, 2.0)};
  const Region region = MakeBoxRegion(-5, -5, 5, 5);
  SchedulerConfig config;
  config.policy = Policy::kBalanced;
  const Decision fresh = Schedule(robots, targets, region, config).decision;
  ASSERT_EQ(fresh.camera_count, 1);
  // The last decision split them and did so just now: the split is held.
  SchedulerMemory memory;
  memory.groups = {{1}, {2}};
  memory.since_change = 0.0;
  memory.observer_of_target = {{1, 1}, {2, 2}};
  const ScheduleResult held = Schedule(robots, targets, region, config, memory);
  EXPECT_EQ(held.decision.camera_count, 2);
  ASSERT_NE(JobOf(held.decision, 1), nullptr);
  ASSERT_NE(JobOf(held.decision, 2), nullptr);
  EXPECT_THAT(JobOf(held.decision, 1)->target_ids, ElementsAre(1));
  EXPECT_THAT(JobOf(held.decision, 2)->target_ids, ElementsAre(2));
  EXPECT_EQ(held.memory.groups, memory.groups);
  EXPECT_NEAR(held.memory.since_change, config.period, 1e-12);  // unchanged: time runs on
  // A target found meanwhile does not undo the split: it is grouped on its own.
  const std::vector<TargetEstimate> with_third = {targets[0], targets[1],
                                                  Walker(3, 4.0, -4.0, M_PI / 2, 0.0)};
  const std::vector<RobotState> three = {robots[0], robots[1], Robot(3, 4.0, -2.0)};
  const ScheduleResult found = Schedule(three, with_third, region, config, memory);
  EXPECT_EQ(found.decision.camera_count, 3);
  EXPECT_EQ(found.memory.groups, (std::vector<std::vector<int>>{{1}, {2}, {3}}));
  // Once hold_time has passed they are regrouped.
  memory.since_change = config.hold_time;
  const ScheduleResult regrouped = Schedule(robots, targets, region, config, memory);
  EXPECT_EQ(regrouped.decision.camera_count, 1);
  EXPECT_EQ(regrouped.memory.groups, (std::vector<std::vector<int>>{{1, 2}}));
  EXPECT_EQ(regrouped.memory.since_change, 0.0);
  // A held group that is no longer good (its targets 8 m apart) is not kept.
  const std::vector<TargetEstimate> apart = {Walker(1, -4.0, 0.0, M_PI / 2, 0.0),
                                             Walker(2, 4.0, 0.0, M_PI / 2, 0.0)};
  SchedulerMemory together;
  together.groups = {{1, 2}};
  together.since_change = 0.0;
  const Decision split = Schedule(robots, apart, region, config, together).decision;
  EXPECT_EQ(split.camera_count, 2);
  // Nor is a group that is good now but will have come apart before a second camera gets there:
  // walking +x at 0.6 and 0.2 m/s, the targets are 2.5 m apart along the view when a second
  // robot, 4 m off, arrives (6.4 s).
  const std::vector<TargetEstimate> parting = {Walker(1, 0.0, 0.0, 0.0, 0.6),
                                               Walker(2, 0.3, 0.3, 0.0, 0.2)};
  const std::vector<RobotState> far = {Robot(1, 2.0, 4.0), Robot(2, 4.0, 4.0)};
  ASSERT_EQ(Schedule(far, parting, region, config).decision.camera_count, 2);
  const Decision parted = Schedule(far, parting, region, config, together).decision;
  EXPECT_EQ(parted.camera_count, 2);
  // With the second camera close the split can wait.
  const std::vector<RobotState> near = {Robot(1, 2.0, 4.0), Robot(2, 2.0, 0.6)};
  EXPECT_EQ(Schedule(near, parting, region, config, together).decision.camera_count, 1);
}

// One robot for two targets: the one it serves crosses in front of it at twice its speed (it
// would see it for a moment), the other stands 1.4 m from where the robot sees it well. The robot
// takes the one standing: what a group is worth to a robot is what the robot would see of it,
// not what a camera at its optimum would.
TEST(ScheduleTest, BalancedServesWhatTheRobotCanSeeWhenGroupsOutnumberRobots) {
  const std::vector<TargetEstimate> targets = {Walker(1, -3.0, 2.0, 0.0, 1.2),
                                               Walker(2, 3.0, -1.0, M_PI, 0.0)};
  const std::vector<RobotState> robots = {Robot(1, 0.0, 0.0)};
  const Region region = MakeBoxRegion(-20, -10, 20, 10);
  SchedulerConfig config;
  config.policy = Policy::kBalanced;
  config.period = 0.5;
  SchedulerMemory memory;
  memory.groups = {{1}, {2}};
  memory.since_change = config.hold_time;
  memory.observer_of_target = {{1, 1}};
  const Decision d = Schedule(robots, targets, region, config, memory).decision;
  ASSERT_EQ(d.assignments.size(), 1u);
  EXPECT_THAT(d.assignments[0].target_ids, ElementsAre(2));
}

// Two targets side by side, one standing and one walking off at 0.6 m/s: one camera sees both
// now, not in 5 s. Two cameras that watch them are not merged into one that would have to be
// split again within hold_time; a first decision, with nothing to undo, takes one camera.
TEST(ScheduleTest, BalancedDoesNotMergeWhatWillPartWithinTheHoldTime) {
  const std::vector<TargetEstimate> targets = {Walker(1, 0.0, 0.0, M_PI / 2, 0.6),
                                               Walker(2, 0.3, 0.0, M_PI / 2, 0.0)};
  const std::vector<RobotState> robots = {Robot(1, 0.15, 2.0), Robot(2, 1.0, 2.0)};
  const Region region = MakeBoxRegion(-10, -10, 10, 10);
  SchedulerConfig config;
  config.policy = Policy::kBalanced;
  EXPECT_EQ(Schedule(robots, targets, region, config).decision.camera_count, 1);
  SchedulerMemory memory;
  memory.groups = {{1}, {2}};
  memory.since_change = config.hold_time;  // the split may be undone, by a merge that lasts
  memory.observer_of_target = {{1, 1}, {2, 2}};
  EXPECT_EQ(Schedule(robots, targets, region, config, memory).decision.camera_count, 2);
  // Both standing: the merge lasts and is made.
  const std::vector<TargetEstimate> standing = {Walker(1, 0.0, 0.0, M_PI / 2, 0.0),
                                                Walker(2, 0.3, 0.0, M_PI / 2, 0.0)};
  EXPECT_EQ(Schedule(robots, standing, region, config, memory).decision.camera_count, 1);
}

// A robot close behind a group that walks away from it at nearly its own speed pursues the
// group's optimum: the intercept of a point fleeing at 0.58 m/s from a robot at 0.6 m/s lies
// beyond the 8 s look-ahead, and a robot sent 8 s ahead would wait there at rest.
TEST(ScheduleTest, BalancedPursuesAGroupThatWalksAway) {
  const std::vector<TargetEstimate> targets = {Walker(1, 0.0, 0.0, 0.0, 0.58)};  // walks +x
  const std::vector<RobotState> robots = {Robot(1, 1.7, 0.2)};  // 0.36 m behind its optimum
  const Region region = MakeBoxRegion(-10, -10, 30, 10);
  SchedulerConfig config;
  config.policy = Policy::kBalanced;
  const Assignment chase = Schedule(robots, targets, region, config).decision.assignments.at(0);
  EXPECT_FALSE(chase.meet);
  EXPECT_NEAR(chase.goal.x, 2.0, 0.03);
  EXPECT_NEAR(chase.goal.y, 0.0, 0.03);
}

TEST(ScheduleTest, BalancedMeetsAFasterWalkerWellAheadOfIt) {
  // A walker at 0.95 m/s comes toward a 0.6 m/s robot standing 1.5 m beside its line. Met at the
  // intercept (its optimum 2 m ahead of it reaches x = 0.9 m at 3.1 s), it would pass the robot
  // a second later; met 2 s after that, ahead of the robot, it is seen for longer while the
  // robot backs away in front of it.
  const std::vector<TargetEstimate> targets = {Walker(1, -4.0, 0.0, 0.0, 0.95)};
  const std::vector<RobotState> robots = {Robot(1, 2.0, -1.5)};
  const Region region = MakeBoxRegion(-10, -10, 30, 10);
  SchedulerConfig config;
  config.policy = Policy::kBalanced;
  const Assignment job = Schedule(robots, targets, region, config).decision.assignments.at(0);
  EXPECT_TRUE(job.meet);
  EXPECT_GT(job.goal.x, 2.0);  // ahead of the robot along the walker's way, not toward it
  EXPECT_NEAR(job.goal.y, 0.0, 0.1);
}

TEST(ScheduleTest, BalancedDrivesToTheNearerOfTwoEqualViews) {
  // A target stands 0.5 m from a wall, facing it: the views from either side along the wall are
  // equally good (E ~0.55), and a robot on one side is sent to its own side, not round the
  // target to the other (which the optimum alone would do for one of the two robots below).
  const std::vector<TargetEstimate> targets = {Walker(1, 1.0, 3.5, M_PI / 2, 0.0)};
  const Region region = MakeBoxRegion(-6, -4, 6, 4);
  SchedulerConfig config;
  config.policy = Policy::kBalanced;
  config.evaluation.clearance = 0.3;
  for (double side : {-1.0, 1.0}) {
    const std::vector<RobotState> robots = {Robot(1, 1.0 + 1.5 * side, 3.0)};
    const ScheduleResult result = Schedule(robots, targets, region, config);
    const Assignment& job = result.decision.assignments.at(0);
    EXPECT_GT(side * (job.goal.x - 1.0), 1.5) << "robot on side " << side;
    EXPECT_GT(job.predicted_value, 0.5);
    EXPECT_FALSE(job.unique);
  }
}

// Random scenes of a few targets in loose clusters: the greedy heuristic finds as few cameras as
// the exact search in nearly every scene. It merges the closest targets first, so it misses
// partitions whose groups are only just above the threshold: in scene 7 of 40 the exact search's
// two groups include one of four targets spread over 3.3 m at E 0.523, and the heuristic needs
// three.
TEST(GroupTargetsTest, GreedyAgreesWithExactWhereBothRun) {
  std::mt19937 rng(1213);
  std::uniform_real_distribution<double> centre(-6.0, 6.0);
  std::uniform_real_distribution<double> jitter(-0.6, 0.6);
  std::uniform_real_distribution<double> heading(-0.4, 0.4);
  std::uniform_int_distribution<int> count(2, 6);
  const Region region = MakeBoxRegion(-10, -10, 10, 10);
  int agreed = 0;
  const int kScenes = 40;
  for (int scene = 0; scene < kScenes; ++scene) {
    const int n = count(rng);
    const int clusters = 1 + scene % 3;
    std::vector<Vector2> centres;
    std::vector<double> facing;
    for (int c = 0; c < clusters; ++c) {
      centres.push_back({centre(rng), centre(rng)});
      facing.push_back(std::uniform_real_distribution<double>(-M_PI, M_PI)(rng));
    }
    std::vector<Pose2> targets;
    for (int k = 0; k < n; ++k) {
      const int c = k % clusters;
      targets.push_back(
          {centres[c].x() + jitter(rng), centres[c].y() + jitter(rng), facing[c] + heading(rng)});
    }
    const auto exact = GroupTargets(targets, {}, region, 0.5, {}, GroupingMethod::kExact);
    const auto greedy = GroupTargets(targets, {}, region, 0.5, {}, GroupingMethod::kGreedy);
    agreed += exact.size() == greedy.size();
    // The exact search finds the fewest cameras; the heuristic never beats it and misses by
    // one camera at most.
    EXPECT_GE(greedy.size(), exact.size()) << "scene " << scene;
    EXPECT_LE(greedy.size(), exact.size() + 1) << "scene " << scene;
    // Both cover every target exactly once.
    for (const auto* grouping : {&exact, &greedy}) {
      std::vector<int> all;
      for (const TargetGroup& g : *grouping)
        all.insert(all.end(), g.members.begin(), g.members.end());
      std::sort(all.begin(), all.end());
      std::vector<int> expected(n);
      std::iota(expected.begin(), expected.end(), 0);
      EXPECT_EQ(all, expected);
    }
  }
  EXPECT_GE(agreed, kScenes - 2);
  RecordProperty("agreed", std::to_string(agreed) + " of " + std::to_string(kScenes));
}

TEST(GroupTargetsTest, EveryMultiTargetGroupIsUniqueAndAboveThreshold) {
  const std::vector<Pose2> targets = {
      {0.0, 0.0, 1.5}, {0.4, 0.2, 1.6}, {5.0, 5.0, -2.0}, {5.5, 5.3, -1.9}, {-6.0, 4.0, 0.0}};
  for (GroupingMethod method : {GroupingMethod::kExact, GroupingMethod::kGreedy}) {
    const auto groups = GroupTargets(targets, {}, MakeBoxRegion(-10, -10, 10, 10), 0.5, {}, method);
    EXPECT_EQ(groups.size(), 3u);
    for (const TargetGroup& g : groups) {
      if (g.members.size() < 2) continue;
      EXPECT_TRUE(g.placement.unique);
      EXPECT_GE(g.placement.value, 0.5);
    }
  }
}

TEST(MinCostAssignmentTest, MatchesBruteForceOnRandomMatrices) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> value(0.0, 10.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int rows = 1 + trial % 4;
    const int cols = rows + trial % 3;
    std::vector<double> cost(rows * cols);
    for (double& c : cost) c = value(rng);
    const std::vector<int> match = MinCostAssignment(cost, rows, cols);
    double total = 0.0;
    for (int i = 0; i < rows; ++i) total += cost[i * cols + match[i]];
    std::vector<int> perm(cols);
    std::iota(perm.begin(), perm.end(), 0);
    double best = INFINITY;
    do {
      double t = 0.0;
      for (int i = 0; i < rows; ++i) t += cost[i * cols + perm[i]];
      best = std::min(best, t);
    } while (std::next_permutation(perm.begin(), perm.end()));
    ASSERT_NEAR(total, best, 1e-9) << "trial " << trial;
    std::vector<int> sorted = match;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end());
  }
}

}  // namespace
}  // namespace vantage
