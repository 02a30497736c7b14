// End-to-end tests of `vantage schedule`: the example states of data/schedule, stdin, the memory
// round trip, and bad input (exit code 2, one line naming the JSON field).

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include "support/cli_runner.h"

namespace {

using vantage::test::CliResult;
using vantage::test::Slurp;

using ::testing::HasSubstr;
using ::testing::StartsWith;
using Json = nlohmann::json;

std::string Example(const std::string& name) {
  return std::string(VANTAGE_SOURCE_DIR) + "/data/schedule/" + name;
}

Json LoadJson(const std::string& path) { return Json::parse(Slurp(path)); }

// The assignment of `robot`, or null when it has none.
Json AssignmentOf(const Json& decision, int robot) {
  for (const Json& a : decision.at("assignments")) {
    if (a.at("robot").get<int>() == robot) return a;
  }
  return nullptr;
}

class ScheduleCliTest : public vantage::test::CliTest {
 protected:
  // Writes `text` to a file in the test's directory and returns its path.
  std::string Write(const std::string& text, const std::string& name = "state.json") {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

  // Runs `vantage schedule` on a state and parses the decision, which must be exactly one JSON
  // object (parse throws on trailing text).
  Json Decide(const std::string& path) {
    const CliResult r = Run("schedule '" + path + "'");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? Json::parse(r.out) : Json();
  }
};

TEST_F(ScheduleCliTest, PaperFig5StartGivesEachObjectItsOwnCamera) {
  // At t = 0 one camera for both objects evaluates far below 0.5 (paper, Fig. 5 top): two
  // groups, camera 1 on object 2 and camera 2 on object 1.
  const CliResult r = Run("schedule '" + Example("paper_fig5_start.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const Json d = Json::parse(r.out);
  EXPECT_EQ(d.at("policy"), "paper");
  EXPECT_EQ(d.at("camera_count"), 2);
  EXPECT_EQ(d.at("groups"), Json::parse("[[1], [2]]"));
  ASSERT_EQ(d.at("assignments").size(), 2u);
  EXPECT_EQ(AssignmentOf(d, 1).at("targets"), Json::parse("[2]"));
  EXPECT_EQ(AssignmentOf(d, 2).at("targets"), Json::parse("[1]"));
  for (const Json& a : d.at("assignments")) {
    EXPECT_NEAR(a.at("predicted_value").get<double>(), 1.0, 1e-9);
    EXPECT_TRUE(a.at("unique").get<bool>());
    EXPECT_FALSE(a.at("handoff").get<bool>());
  }
  // Camera 2 goes d_opt in front of object 1, at (-4, 0) facing 1 rad.
  const Json goal = AssignmentOf(d, 2).at("goal");
  EXPECT_NEAR(goal.at("x").get<double>(), -4.0 + 2.0 * std::cos(1.0), 1e-9);
  EXPECT_NEAR(goal.at("y").get<double>(), 2.0 * std::sin(1.0), 1e-9);
  EXPECT_EQ(d.at("released"), Json::array());
  EXPECT_EQ(d.at("unobserved"), Json::array());
  EXPECT_EQ(d.at("warnings"), Json::array());
  EXPECT_EQ(d.at("memory"), Json::parse(R"({"observer_of_target": {"1": 2, "2": 1}})"));
}

TEST_F(ScheduleCliTest, HallwayStartOneCameraForBoth) {
  // The two targets walk side by side: one camera sees both above the threshold, and the robot
  // closest to that spot (robot 2, at x = -4) takes it; the other seven are released.
  const Json d = Decide(Example("hallway_start.json"));
  EXPECT_EQ(d.at("camera_count"), 1);
  EXPECT_EQ(d.at("groups"), Json::parse("[[1, 2]]"));
  ASSERT_EQ(d.at("assignments").size(), 1u);
  const Json& a = d.at("assignments")[0];
  EXPECT_EQ(a.at("robot"), 2);
  EXPECT_EQ(a.at("targets"), Json::parse("[1, 2]"));
  EXPECT_GE(a.at("predicted_value").get<double>(), 0.5);
  EXPECT_TRUE(a.at("unique").get<bool>());
  // In front of both targets (they face +x), looking back at them.
  EXPECT_GT(a.at("goal").at("x").get<double>(), -5.5);
  EXPECT_LT(std::cos(a.at("goal").at("aim").get<double>()), 0.0);
  EXPECT_EQ(d.at("released"), Json::parse("[1, 3, 4, 5, 6, 7, 8]"));
  EXPECT_EQ(d.at("memory"), Json::parse(R"({"observer_of_target": {"1": 2, "2": 2}})"));
}

TEST_F(ScheduleCliTest, MoreGroupsThanRobotsWarnsAndLeavesOneGroupUnobserved) {
  const CliResult r = Run("schedule '" + Example("more_groups_than_robots.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json d = Json::parse(r.out);
  EXPECT_EQ(d.at("camera_count"), 2);  // cameras; the third group has none
  EXPECT_EQ(d.at("groups"), Json::parse("[[1], [2], [3]]"));
  EXPECT_EQ(AssignmentOf(d, 1).at("targets"), Json::parse("[1]"));
  EXPECT_EQ(AssignmentOf(d, 2).at("targets"), Json::parse("[2]"));
  EXPECT_EQ(d.at("unobserved"), Json::parse("[[3]]"));
  ASSERT_EQ(d.at("warnings").size(), 1u);
  const std::string warning = d.at("warnings")[0];
  EXPECT_THAT(warning, HasSubstr("left unobserved"));
  EXPECT_EQ(r.err, "vantage: warning: " + warning + "\n");
}

TEST_F(ScheduleCliTest, BalancedSparesTheRobotLowOnBattery) {
  // Robot 1 is 1.0 m from the goal with 30 J left; robot 2 is 1.2 m away and full. The balanced
  // policy sends robot 2; the paper's closest-robot rule would send robot 1.
  const Json d = Decide(Example("balanced_battery.json"));
  EXPECT_EQ(d.at("policy"), "balanced");
  EXPECT_EQ(d.at("groups"), Json::parse("[[1]]"));
  ASSERT_EQ(d.at("assignments").size(), 1u);
  EXPECT_EQ(d.at("assignments")[0].at("robot"), 2);
  EXPECT_EQ(d.at("released"), Json::parse("[1, 3]"));
  EXPECT_EQ(d.at("depleted"), Json::array());

  Json state = LoadJson(Example("balanced_battery.json"));
  state["parameters"]["policy"] = "paper";
  const Json paper = Decide(Write(state.dump()));
  ASSERT_EQ(paper.at("assignments").size(), 1u);
  EXPECT_EQ(paper.at("assignments")[0].at("robot"), 1);
}

TEST_F(ScheduleCliTest, EmptyBatteryIsDepleted) {
  Json state = LoadJson(Example("balanced_battery.json"));
  state["robots"][1]["battery"]["charge"] = 0.0;
  const Json d = Decide(Write(state.dump()));
  // Left out of the decision altogether: neither assigned nor released.
  EXPECT_EQ(d.at("depleted"), Json::parse("[2]"));
  ASSERT_EQ(d.at("assignments").size(), 1u);
  EXPECT_NE(d.at("assignments")[0].at("robot"), 2);
  EXPECT_EQ(d.at("released").size(), 1u);
  EXPECT_NE(d.at("released")[0], 2);
}

TEST_F(ScheduleCliTest, DashReadsStdin) {
  const std::string file = Example("paper_fig5_start.json");
  const CliResult from_file = Run("schedule '" + file + "'");
  const CliResult from_stdin = Run("schedule - < '" + file + "'");
  ASSERT_EQ(from_stdin.exit_code, 0) << from_stdin.err;
  EXPECT_EQ(from_stdin.out, from_file.out);
  const CliResult piped = Run("schedule - < /dev/null");
  EXPECT_EQ(piped.exit_code, 2);
  EXPECT_THAT(piped.err, HasSubstr("(stdin): JSON syntax error at byte 1"));
}

TEST_F(ScheduleCliTest, MemoryRoundTripKeepsTheDecisionWithoutHandoffs) {
  for (const char* name : {"paper_fig5_start.json", "balanced_battery.json"}) {
    SCOPED_TRACE(name);
    Json state = LoadJson(Example(name));
    const Json first = Decide(Example(name));
    state["memory"] = first.at("memory");
    const Json second = Decide(Write(state.dump()));
    EXPECT_EQ(second.at("groups"), first.at("groups"));
    // The balanced policy's clocks (since_change, ...) run on; who observes whom does not change.
    EXPECT_EQ(second.at("memory").at("observer_of_target"),
              first.at("memory").at("observer_of_target"));
    EXPECT_EQ(second.at("memory").value("groups", Json::array()),
              first.at("memory").value("groups", Json::array()));
    ASSERT_EQ(second.at("assignments").size(), first.at("assignments").size());
    for (const Json& a : second.at("assignments")) {
      EXPECT_EQ(a.at("robot"), AssignmentOf(first, a.at("robot")).at("robot"));
      EXPECT_EQ(a.at("targets"), AssignmentOf(first, a.at("robot")).at("targets"));
      EXPECT_FALSE(a.at("handoff").get<bool>());
    }
  }
}

TEST_F(ScheduleCliTest, MemoryGivesHysteresisAndReportsHandoffs) {
  // Robot 1 is 1.0 m from the goal, robot 2 1.05 m: without memory robot 1 is cheaper; when
  // robot 2 observed the target last step, the handoff margin keeps it there.
  Json state = Json::parse(R"({
    "parameters": {"policy": "balanced"},
    "robots": [{"id": 1, "pose": {"x": 1.0, "y": 2.0}}, {"id": 2, "pose": {"x": -1.05, "y": 2.0}}],
    "targets": [{"id": 7, "pose": {"x": 0, "y": 0, "phi": 1.5707963267948966}}]})");
  const Json fresh = Decide(Write(state.dump()));
  ASSERT_EQ(fresh.at("assignments").size(), 1u);
  EXPECT_EQ(fresh.at("assignments")[0].at("robot"), 1);

  state["memory"] = Json::parse(R"({"observer_of_target": {"7": 2}})");
  const Json kept = Decide(Write(state.dump()));
  ASSERT_EQ(kept.at("assignments").size(), 1u);
  EXPECT_EQ(kept.at("assignments")[0].at("robot"), 2);
  EXPECT_FALSE(kept.at("assignments")[0].at("handoff").get<bool>());

  // A previous observer that loses the target makes the assignment a handoff; it keeps watching
  // the target until the new camera sees it better (make before break).
  Json battery = LoadJson(Example("balanced_battery.json"));
  battery["memory"] = Json::parse(R"({"observer_of_target": {"1": 1}})");
  const Json moved = Decide(Write(battery.dump()));
  ASSERT_EQ(moved.at("assignments").size(), 2u);
  EXPECT_EQ(AssignmentOf(moved, 2).at("targets"), Json::parse("[1]"));
  EXPECT_TRUE(AssignmentOf(moved, 2).at("handoff").get<bool>());
  EXPECT_EQ(AssignmentOf(moved, 1).at("targets"), Json::array());
  EXPECT_EQ(AssignmentOf(moved, 1).at("watching"), Json::parse("[1]"));
  EXPECT_EQ(moved.at("camera_count"), 1);
  EXPECT_EQ(moved.at("memory").at("observer_of_target"), Json::parse(R"({"1": 2})"));
  EXPECT_EQ(moved.at("memory").at("handovers").at("1").at("from_robot"), 1);
  EXPECT_EQ(moved.at("memory").at("since_handoff"), Json::parse(R"({"1": 0.0})"));
  // Fed back, the handoff's age goes on.
  battery["memory"] = moved.at("memory");
  const Json next = Decide(Write(battery.dump()));
  EXPECT_EQ(AssignmentOf(next, 2).at("targets"), Json::parse("[1]"));
  EXPECT_DOUBLE_EQ(next.at("memory").at("since_handoff").at("1").get<double>(),
                   battery.at("parameters").value("period", 1.0));
}

TEST_F(ScheduleCliTest, DefaultRegionAndNoTargets) {
  const Json d = Decide(Write(R"({"robots": [{"id": 4, "pose": {"x": 1, "y": 1}}],
                                   "targets": []})"));
  EXPECT_EQ(d.at("camera_count"), 0);
  EXPECT_EQ(d.at("groups"), Json::array());
  EXPECT_EQ(d.at("released"), Json::parse("[4]"));
  EXPECT_EQ(d.at("memory"), Json::parse(R"({"observer_of_target": {}})"));
}

TEST_F(ScheduleCliTest, RobotInsideAnObstacleIsAWarning) {
  const Json d = Decide(Write(R"({
    "region": {"boundary": [[-5, -5], [5, -5], [5, 5], [-5, 5]],
               "obstacles": [{"polygon": [[2, 2], [3, 2], [3, 3], [2, 3]]}]},
    "robots": [{"id": 1, "pose": {"x": 2.5, "y": 2.5}}],
    "targets": [{"id": 1, "pose": {"x": 0, "y": 0, "phi": 0}}]})"));
  ASSERT_EQ(d.at("warnings").size(), 1u);
  EXPECT_EQ(d.at("warnings")[0], "robot 1 at (2.5, 2.5) is inside obstacle 1");
}

struct BadState {
  const char* name;
  const char* json;  // the state
  const char* message;
};

void PrintTo(const BadState& input, std::ostream* os) { *os << input.name; }

class ScheduleBadInputTest : public ScheduleCliTest,
                             public ::testing::WithParamInterface<BadState> {};

TEST_P(ScheduleBadInputTest, OneLineErrorNamingTheFieldAndExitCode2) {
  const std::string path = Write(GetParam().json);
  const CliResult r = Run("schedule '" + path + "'");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_THAT(r.err, StartsWith("vantage: error: "));
  EXPECT_THAT(r.err, HasSubstr(GetParam().message));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.out, "");
}

// A valid robot and target to build bad states around.
#define ROBOT R"({"id": 1, "pose": {"x": 0, "y": 0}})"
#define TARGET R"({"id": 1, "pose": {"x": 1, "y": 0, "phi": 0}})"

INSTANTIATE_TEST_SUITE_P(
    Schedule, ScheduleBadInputTest,
    ::testing::Values(
        BadState{"TrailingComma", R"({"robots": [], "targets": [],})",
                 "state.json: JSON syntax error at byte 30 (line 1, column 30)"},
        BadState{"Unclosed", R"({"robots": [)", "JSON syntax error at byte"},
        BadState{"TrailingText", R"({"robots": [], "targets": []} x)", "expected end of input"},
        BadState{"NotAnObject", "[]", "(document): expected an object, got an array"},
        BadState{"MissingRobots", R"({"targets": []})", "robots: missing"},
        BadState{"MissingPose", R"({"robots": [{"id": 1}], "targets": []})",
                 "state.json: robots[0].pose: missing"},
        BadState{"MissingX", R"({"robots": [)" ROBOT R"(, {"id": 2, "pose": {"y": 0}}],
                   "targets": []})",
                 "robots[1].pose.x: missing"},
        BadState{"MissingPhi",
                 R"({"robots": [], "targets": [{"id": 1, "pose": {"x": 0, "y": 0}}]})",
                 "targets[0].pose.phi: missing"},
        BadState{
            "PhiIsAString",
            R"({"robots": [], "targets": [{"id": 1, "pose": {"x": 0, "y": 0, "phi": "abc"}}]})",
            R"(targets[0].pose.phi: expected a number, got "abc")"},
        BadState{"IdIsFractional", R"({"robots": [{"id": 1.5, "pose": {"x": 0, "y": 0}}],
                   "targets": []})",
                 "robots[0].id: expected an integer, got 1.5"},
        BadState{"IdTooLarge", R"({"robots": [{"id": 10000000000, "pose": {"x": 0, "y": 0}}],
                   "targets": []})",
                 "robots[0].id: must be an integer in [-2147483648, 2147483647]"},
        BadState{"RobotsNotAList", R"({"robots": {}, "targets": []})",
                 "robots: expected a list, got an object"},
        BadState{"UnknownRobotKey", R"({"robots": [{"id": 1, "speed": 2, "pose": {"x": 0, "y": 0}}],
                   "targets": []})",
                 "robots[0].speed: unknown key (known: battery, id, max_speed, pose)"},
        BadState{"UnknownTopKey", R"({"robots": [], "targets": [], "decision": {}})",
                 "decision: unknown key"},
        BadState{"UnknownBatteryKey", R"({"robots": [{"id": 1, "pose": {"x": 0, "y": 0},
                   "battery": {"charge": 1, "volts": 7}}], "targets": []})",
                 "robots[0].battery.volts: unknown key"},
        BadState{"UnknownMemoryKey",
                 R"({"robots": [], "targets": [], "memory": {"observers": {}}})",
                 "memory.observers: unknown key"},
        BadState{"InvalidPolicy", R"({"parameters": {"policy": "greedy"}, "robots": [],
                   "targets": []})",
                 R"(parameters.policy: expected "paper" or "balanced", got "greedy")"},
        BadState{"NullSigma", R"({"parameters": {"sigma": null}, "robots": [], "targets": []})",
                 "parameters.sigma: expected a number, got null"},
        BadState{"OverflowingNumber", R"({"robots": [{"id": 1, "pose": {"x": 0, "y": 1e400}}],
                   "targets": []})",
                 "robots[0].pose.y: number out of range"},
        BadState{"HugeCoordinate", R"({"robots": [], "targets": [{"id": 1,
                   "pose": {"x": 1e300, "y": 0, "phi": 0}}]})",
                 "targets[0].pose.x: must be within +-1e6"},
        BadState{"RepeatedKey", R"({"robots": [{"id": 1, "pose": {"x": 0, "y": 0, "x": 1}}],
                   "targets": []})",
                 "robots[0].pose.x: repeated key"},
        BadState{"NegativeSigma", R"({"parameters": {"sigma": -1}, "robots": [], "targets": []})",
                 "parameters: sigma is -1"},
        BadState{"ChargeAboveCapacity", R"({"robots": [{"id": 1, "pose": {"x": 0, "y": 0},
                   "battery": {"charge": 3000}}], "targets": []})",
                 "robots[0].battery.charge: must be at most the capacity 2000 J, got 3000"},
        BadState{"BadVertex", R"({"region": {"boundary": [[0, 0], [4, 0], [4]]}, "robots": [],
                   "targets": []})",
                 "region.boundary[2]: expected [x, y], got an array"},
        BadState{"MemoryKeyNotAnId", R"({"robots": [], "targets": [],
                   "memory": {"observer_of_target": {"one": 2}}})",
                 "memory.observer_of_target.one: expected a target id"},
        BadState{"MemoryValueNotAnId", R"({"robots": [], "targets": [],
                   "memory": {"observer_of_target": {"1": "a"}}})",
                 R"(memory.observer_of_target.1: expected an integer, got "a")"},
        // Found by the library: printed as they come.
        BadState{"DuplicateRobotId", R"({"robots": [)" ROBOT "," ROBOT R"(], "targets": []})",
                 "robot id 1 appears twice"},
        BadState{"TargetOutsideRegion", R"({"region": {"boundary": [[2, 2], [4, 2], [4, 4]]},
                   "robots": [], "targets": [)" TARGET "]}",
                 "target 1 at (1, 0) is outside the region"}),
    [](const ::testing::TestParamInfo<BadState>& info) { return std::string(info.param.name); });

TEST_F(ScheduleCliTest, UnreadableFileIsNamed) {
  const CliResult missing = Run("schedule /nonexistent/state.json");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err,
              HasSubstr("vantage: error: state file '/nonexistent/state.json' does not exist"));
  const CliResult directory = Run("schedule '" + dir_.string() + "'");
  EXPECT_EQ(directory.exit_code, 2);
  EXPECT_THAT(directory.err, HasSubstr("is a folder, not a file"));
  const CliResult none = Run("schedule");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_THAT(none.err, HasSubstr("STATE is required"));
}

}  // namespace
