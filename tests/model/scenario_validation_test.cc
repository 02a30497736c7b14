// The model's own checks of a scenario built in code: every problem named by its key path, all
// of them at once, and every bundled scenario passing.

#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vantage/core/error.h"
#include "vantage/io/scenario_io.h"
#include "vantage/model/scenario.h"

namespace vantage {
namespace {

using ::testing::HasSubstr;

Scenario Valid() {
  Scenario s;
  s.source = "in code";
  s.region = MakeBoxRegion(-5.0, -5.0, 5.0, 5.0);
  s.camera = CameraIntrinsics{};
  TargetSpec target;
  target.id = 1;
  target.body.tags.push_back(TagSpec{0, Face::kFront, 0.2, 1.2});
  target.trajectory.velocity = Vector2(0.5, 0.0);
  s.targets.push_back(target);
  RobotSpec robot;
  robot.id = 1;
  robot.start = Pose2{0.0, 2.0, -1.5};
  s.robots.push_back(robot);
  return s;
}

std::string ProblemsOf(const Scenario& s) {
  try {
    ValidateScenario(s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioValidationTest, AValidScenarioPasses) { EXPECT_EQ(ProblemsOf(Valid()), ""); }

TEST(ScenarioValidationTest, EachProblemIsNamedByItsKey) {
  Scenario s = Valid();
  s.robots[0].max_speed = -1.0;
  EXPECT_THAT(ProblemsOf(s), HasSubstr("robots[0].max_speed: is -1 m/s, expected > 0"));
  s = Valid();
  s.parameters.threshold = 1.5;
  EXPECT_THAT(ProblemsOf(s), HasSubstr("parameters.threshold: is 1.5, expected in [0, 1]"));
  s = Valid();
  s.targets[0].trajectory.start = Vector2(9.0, 0.0);
  EXPECT_THAT(ProblemsOf(s),
              HasSubstr("targets[0].trajectory.start: (9, 0) is outside the region"));
  s = Valid();
  s.robots.push_back(s.robots[0]);
  EXPECT_THAT(ProblemsOf(s), HasSubstr("robots[1].id: 1 is used twice"));
  s = Valid();
  s.targets.push_back(s.targets[0]);
  s.targets[1].id = 2;
  EXPECT_THAT(ProblemsOf(s), HasSubstr("tag36h11 tag 0 is also on target 1"));
  s = Valid();
  s.robots[0].pan_start = 4.0;
  EXPECT_THAT(ProblemsOf(s), HasSubstr("robots[0].pan.start: is 4 rad, outside the limits"));
  s = Valid();
  s.robots[0].charge = 1e9;
  EXPECT_THAT(ProblemsOf(s), HasSubstr("robots[0].battery.charge"));
  s = Valid();
  s.camera->fx = 0.0;
  EXPECT_THAT(ProblemsOf(s), HasSubstr("camera: camera fx is 0 px"));
  s = Valid();
  s.released_frame_rate = 60.0;
  EXPECT_THAT(ProblemsOf(s), HasSubstr("camera.released_frame_rate: is 60 Hz"));
  s = Valid();
  s.targets[0].body.tags.clear();
  EXPECT_THAT(ProblemsOf(s), HasSubstr("targets[0].body.tags: is empty"));
  s = Valid();
  s.targets[0].trajectory.enter_time = -0.5;
  EXPECT_THAT(ProblemsOf(s),
              HasSubstr("targets[0].trajectory.enter_time: is -0.5 s, expected >= 0"));
  s = Valid();
  s.targets[0].trajectory.enter_time = 3.0;  // entering later is fine
  EXPECT_EQ(ProblemsOf(s), "");
}

TEST(ScenarioValidationTest, EveryProblemAtOnceAfterTheSource) {
  Scenario s = Valid();
  s.robots[0].max_speed = 0.0;
  s.parameters.period = -1.0;
  s.degradations.gain = 0.0;
  const std::string message = ProblemsOf(s);
  EXPECT_THAT(message, HasSubstr("in code: 3 problems\n"));
  EXPECT_THAT(message, HasSubstr("\n  parameters.period: is -1 s, expected > 0"));
  EXPECT_THAT(message, HasSubstr("\n  degradations.gain: is 0, expected > 0"));
  EXPECT_THAT(message, HasSubstr("\n  robots[0].max_speed: is 0 m/s, expected > 0"));
}

TEST(ScenarioValidationTest, EveryBundledScenarioPasses) {
  int checked = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(VANTAGE_SOURCE_DIR "/data/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    const Scenario s = LoadScenario(entry.path().string());  // the reader validates too
    EXPECT_EQ(ProblemsOf(s), "") << entry.path();
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

}  // namespace
}  // namespace vantage
