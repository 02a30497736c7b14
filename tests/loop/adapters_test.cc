// The loop's conversions from the world and the tracker into the scheduler's inputs.

#include "vantage/loop/adapters.h"
#include "vantage/core/error.h"

#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vantage/core/geometry.h"
#include "vantage/io/scenario_io.h"
#include "vantage/sim/world.h"
#include "vantage/vision/tracker.h"

namespace vantage::loop {
namespace {

using ::testing::HasSubstr;

Scenario FourTargets() {
  return LoadScenario(VANTAGE_SOURCE_DIR "/data/scenarios/obstacles_four_targets.yaml");
}

// Robots driving and panning, so base heading and pan both matter.
std::vector<sim::RobotCommand> Commands(const Scenario& s, int step) {
  std::vector<sim::RobotCommand> commands;
  for (const RobotSpec& r : s.robots) {
    sim::RobotCommand c;
    c.robot_id = r.id;
    c.velocity_W = Vector2(0.2 * std::cos(0.1 * step), 0.1);
    c.forward_speed = 0.2;
    c.turn_rate = 0.3;
    c.pan_rate = 0.4;
    commands.push_back(c);
  }
  return commands;
}

TEST(AdaptersTest, WorldIntoSchedulerInputs) {
  const Scenario s = FourTargets();
  sim::WorldState w = sim::StartWorld(s);
  for (int i = 0; i < 45; ++i) w = sim::StepWorld(w, s, Commands(s, i), 1.0 / 30.0).first;

  const std::vector<TargetEstimate> estimates = TrueTargetEstimates(w);
  ASSERT_EQ(estimates.size(), 4u);
  EXPECT_EQ(estimates[1].id, 2);
  EXPECT_EQ(estimates[1].pose.y, w.targets[1].X_WG.y);
  EXPECT_EQ(estimates[1].velocity, w.targets[1].velocity);

  const std::vector<RobotState> robots = SchedulerRobots(s, w);
  ASSERT_EQ(robots.size(), 4u);
  for (size_t i = 0; i < robots.size(); ++i) {
    EXPECT_EQ(robots[i].id, s.robots[i].id);
    EXPECT_EQ(robots[i].pose.x, w.robots[i].base.x);
    EXPECT_NEAR(robots[i].pose.theta, WrapAngle(w.robots[i].base.theta + w.robots[i].pan), 1e-15);
    EXPECT_EQ(robots[i].max_speed, s.robots[i].max_speed);
    EXPECT_EQ(robots[i].charge, w.robots[i].charge);
    EXPECT_EQ(robots[i].energy.capacity, s.robots[i].energy.capacity);
  }
  EXPECT_EQ(robots[1].energy.capacity, 1500.0);
  sim::WorldState other = w;
  other.robots.pop_back();
  try {
    SchedulerRobots(s, other);
    FAIL() << "a world of another scenario was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("3 robots, the scenario 4"));
  }
}

TEST(AdaptersTest, LostTracksAreNotScheduled) {
  vision::TrackedTarget seen;
  seen.target_id = 2;
  seen.pose = Pose2{1.0, 2.0, 0.5};
  seen.velocity = Vector2(0.3, -0.1);
  vision::TrackedTarget lost = seen;
  lost.target_id = 1;
  lost.lost = true;
  const std::vector<TargetEstimate> estimates = SchedulerEstimates({lost, seen});
  ASSERT_EQ(estimates.size(), 1u);
  EXPECT_EQ(estimates[0].id, 2);
  EXPECT_EQ(estimates[0].pose.x, 1.0);
  EXPECT_EQ(estimates[0].pose.y, 2.0);
  EXPECT_EQ(estimates[0].pose.theta, 0.5);
  EXPECT_EQ(estimates[0].velocity, Vector2(0.3, -0.1));
}

TEST(AdaptersTest, LostTracksAreSearchedWhereTheyWereLost) {
  vision::TrackedTarget lost;
  lost.target_id = 1;
  lost.pose = Pose2{4.0, 1.0, 0.5};  // predicted 3 s after the last measurement
  lost.velocity = Vector2(0.5, -0.25);
  lost.facing_rate = -0.2;
  lost.since_update = 3.0;
  lost.lost = true;
  // Lost after 1 s, searched for 5 s: it stands where it was predicted at 1 s, 2 s back, facing
  // as it was predicted to face then.
  std::vector<TargetEstimate> estimates = SchedulerEstimates({lost}, 1.0, 5.0, 1);
  ASSERT_EQ(estimates.size(), 1u);
  EXPECT_NEAR(estimates[0].pose.x, 3.0, 1e-12);
  EXPECT_NEAR(estimates[0].pose.y, 1.5, 1e-12);
  EXPECT_NEAR(estimates[0].pose.theta, 0.9, 1e-12);
  EXPECT_EQ(estimates[0].velocity, Vector2(0.0, 0.0));
  EXPECT_TRUE(estimates[0].searched);
  EXPECT_TRUE(SchedulerEstimates({lost}, 1.0, 5.0, 0).empty());  // no robot to spare
  // With one robot to spare, the most recently lost target is searched for.
  vision::TrackedTarget earlier = lost;
  earlier.target_id = 2;
  earlier.since_update = 4.0;
  estimates = SchedulerEstimates({earlier, lost}, 1.0, 5.0, 1);
  ASSERT_EQ(estimates.size(), 1u);
  EXPECT_EQ(estimates[0].id, 1);
  EXPECT_EQ(SchedulerEstimates({lost, earlier}, 1.0, 5.0, 2).size(), 2u);
  // The search ends search_time after the loss.
  lost.since_update = 6.0;
  EXPECT_TRUE(SchedulerEstimates({lost}, 1.0, 5.0, 1).empty());
}

}  // namespace
}  // namespace vantage::loop
