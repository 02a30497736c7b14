// Tests of the JSON state and decision of `vantage schedule` (src/io/schedule_io.cc,
// docs/schedule.md): what a state parses into, the default region, the warnings, the messages
// "<source>: <JSON path>: <problem>" and the decision's key order. The CLI's behaviour on the
// example files and on bad input is tested end to end in tests/apps/schedule_cli_test.cc.

#include "vantage/io/schedule_io.h"

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vantage/core/error.h"
#include "vantage/core/geometry.h"
#include "vantage/schedule/scheduler.h"

namespace vantage {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// The message of the InputError that parsing `text` throws ("" when it parses).
std::string ParseError(const std::string& text) {
  try {
    ParseScheduleState(text, "state.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ScheduleIoTest, ParsesEveryField) {
  const ScheduleState state = ParseScheduleState(R"({
    "parameters": {"policy": "balanced", "d_opt": 1.5, "threshold": 0.4,
                   "exact_partition_limit": 5},
    "region": {"boundary": [[-5, -5], [5, -5], [5, 5], [-5, 5]],
               "obstacles": [{"polygon": [[2, 2], [3, 2], [3, 3]], "height": 0.5}]},
    "robots": [{"id": 3, "pose": {"x": 1, "y": -2, "theta": 0.25}, "max_speed": 0.7,
                "battery": {"capacity": 100, "charge": 40, "per_metre": 2}}],
    "targets": [{"id": 9, "pose": {"x": 0, "y": 1, "phi": 1.5}, "velocity": {"x": 0.1, "y": 0}}],
    "memory": {"observer_of_target": {"9": 3}}})",
                                                 "state.json");
  EXPECT_EQ(state.config.policy, Policy::kBalanced);
  EXPECT_EQ(state.config.evaluation.d_opt, 1.5);
  EXPECT_EQ(state.config.threshold, 0.4);
  EXPECT_EQ(state.config.exact_partition_limit, 5);
  EXPECT_EQ(state.region.boundary.vertices.size(), 4u);
  ASSERT_EQ(state.region.obstacles.size(), 1u);
  ASSERT_EQ(state.robots.size(), 1u);
  const RobotState& robot = state.robots[0];
  EXPECT_EQ(robot.id, 3);
  EXPECT_EQ(robot.pose.x, 1.0);
  EXPECT_EQ(robot.pose.y, -2.0);
  EXPECT_EQ(robot.pose.theta, 0.25);
  EXPECT_EQ(robot.max_speed, 0.7);
  EXPECT_EQ(robot.energy.capacity, 100.0);
  EXPECT_EQ(robot.energy.per_metre, 2.0);
  EXPECT_EQ(robot.charge, 40.0);
  ASSERT_EQ(state.targets.size(), 1u);
  EXPECT_EQ(state.targets[0].id, 9);
  EXPECT_EQ(state.targets[0].pose.theta, 1.5);
  EXPECT_EQ(state.targets[0].velocity.x(), 0.1);
  EXPECT_EQ(state.memory.observer_of_target.at(9), 3);
  EXPECT_TRUE(state.warnings.empty());
}

TEST(ScheduleIoTest, DefaultsAndTheDefaultRegion) {
  // No region: the box around the robot and the target grown by d_opt + 4 sigma (2 + 1.6).
  const ScheduleState state = ParseScheduleState(
      R"({"robots": [{"id": 1, "pose": {"x": 0, "y": 0}}],
          "targets": [{"id": 1, "pose": {"x": 4, "y": 2, "phi": 0}}]})",
      "state.json");
  EXPECT_EQ(state.config.policy, Policy::kPaper);
  EXPECT_EQ(state.robots[0].charge, state.robots[0].energy.capacity);
  EXPECT_TRUE(state.memory.observer_of_target.empty());
  EXPECT_TRUE(state.region.obstacles.empty());
  EXPECT_TRUE(IsFree(state.region, {-3.5, -3.5}));
  EXPECT_TRUE(IsFree(state.region, {7.5, 5.5}));
  EXPECT_FALSE(IsFree(state.region, {7.7, 2.0}));
  EXPECT_FALSE(IsFree(state.region, {0.0, -3.7}));
}

TEST(ScheduleIoTest, RobotsOffTheFloorAreWarnings) {
  const ScheduleState state = ParseScheduleState(R"({
    "region": {"boundary": [[-5, -5], [5, -5], [5, 5], [-5, 5]],
               "obstacles": [{"polygon": [[2, 2], [3, 2], [3, 3], [2, 3]]}]},
    "robots": [{"id": 1, "pose": {"x": 2.5, "y": 2.5}}, {"id": 2, "pose": {"x": 0, "y": 0}},
               {"id": 3, "pose": {"x": 9, "y": 0}}],
    "targets": []})",
                                                 "state.json");
  EXPECT_THAT(state.warnings, ElementsAre("robot 1 at (2.5, 2.5) is inside obstacle 1",
                                          "robot 3 at (9, 0) is outside the region"));
}

TEST(ScheduleIoTest, ErrorsNameTheSourceAndTheJsonPath) {
  EXPECT_EQ(ParseError(R"({"robots": [{"id": 1, "pose": {"x": 0, "y": 0}}, {"id": 2,
                           "pose": {"y": 0}}], "targets": []})"),
            "state.json: robots[1].pose.x: missing");
  EXPECT_EQ(ParseError(R"({"robots": [], "targets": [{"id": 1, "pose": {"x": 0, "y": 0,
                           "phi": "abc"}}]})"),
            R"(state.json: targets[0].pose.phi: expected a number, got "abc")");
  EXPECT_EQ(ParseError("[]"), "state.json: (document): expected an object, got an array");
  EXPECT_EQ(ParseError(R"({"robots": [], "robots": [], "targets": []})"),
            "state.json: robots: repeated key");
  EXPECT_THAT(ParseError(R"({"robots": [], "targets": [],})"),
              HasSubstr("state.json: JSON syntax error at byte 30 (line 1, column 30): "));
  EXPECT_EQ(ParseError(R"({"robots": [], "targets": []})"), "");
}

TEST(ScheduleIoTest, LoadNamesTheFile) {
  try {
    LoadScheduleState("/nonexistent/state.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "state file '/nonexistent/state.json' does not exist");
  }
  const ScheduleState state =
      LoadScheduleState(std::string(VANTAGE_SOURCE_DIR) + "/data/schedule/paper_fig5_start.json");
  EXPECT_EQ(state.robots.size(), 2u);
  EXPECT_EQ(state.targets.size(), 2u);
}

TEST(ScheduleIoTest, DecisionKeysInTheDocumentedOrder) {
  ScheduleResult result;
  Assignment a;
  a.robot_id = 2;
  a.target_ids = {1};
  a.goal = {1.0, 2.0, 0.5};
  a.predicted_value = 0.75;
  a.distance = 3.0;
  result.decision.assignments = {a};
  result.decision.released = {1};
  result.decision.unobserved = {{3}};
  result.decision.camera_count = 2;
  result.memory.observer_of_target = {{1, 2}};
  EXPECT_EQ(
      ScheduleResultToJson(result, Policy::kBalanced, {"a note"}),
      R"({"policy":"balanced","camera_count":2,"groups":[[1],[3]],"assignments":[)"
      R"({"robot":2,"targets":[1],"goal":{"x":1.0,"y":2.0,"aim":0.5},)"
      R"("predicted_value":0.75,"unique":true,"distance":3.0,"handoff":false,"watching":[]}],)"
      R"("released":[1],"depleted":[],"unobserved":[[3]],"warnings":["a note"],)"
      R"("memory":{"observer_of_target":{"1":2}}})");
}

}  // namespace
}  // namespace vantage
