// The loop's stages one at a time, without the binary: which cameras capture, what perception
// makes of a frame with the camera pose it is given, the decision diff, the servo measurement,
// and the step as a pure function of its state.

#include "vantage/loop/stages.h"

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vantage/core/error.h"
#include "vantage/core/frames.h"
#include "vantage/io/scenario_io.h"
#include "vantage/loop/loop.h"
#include "vantage/model/body_frames.h"
#include "vantage/placement/evaluation.h"
#include "vantage/sim/render_scene.h"
#include "vantage/sim/renderer.h"

namespace vantage::loop {
namespace {

LoopSetup Hallway(bool oracle) {
  LoopConfig config;
  config.oracle = oracle;
  return MakeLoopSetup(LoadScenario(VANTAGE_SOURCE_DIR "/data/scenarios/paper_fig6_hallway.yaml"),
                       config);
}

std::vector<Eigen::Isometry3d> TrueCameras(const LoopSetup& setup, const LoopState& state) {
  std::vector<Eigen::Isometry3d> X_WC;
  for (const sim::RobotTruth& r : sim::MakeGroundTruth(setup.scenario, state.world).robots) {
    X_WC.push_back(r.X_WC);
  }
  return X_WC;
}

TEST(StagesTest, CamerasAreDueAtTheirRateStaggeredByRobot) {
  const LoopSetup setup = Hallway(true);  // 30 Hz steps
  LoopState state = StartLoop(setup);
  for (servo::ServoCommand& c : state.command) c.frame_rate = 5.0;  // every 6th step
  state.command[0].frame_rate = 30.0;
  state.command[2].camera_on = false;
  state.world.robots[3].charge = 0.0;
  std::vector<int> captures(state.command.size(), 0);
  for (int step = 0; step < 12; ++step) {
    state.step = step;
    const std::vector<bool> due = CamerasDue(setup, state, TrueCameras(setup, state));
    for (size_t i = 0; i < due.size(); ++i) captures[i] += due[i] ? 1 : 0;
    // Robot 2 (index 1) captures when (step + 1) % 6 == 0: released cameras do not all capture
    // in the same step.
    EXPECT_EQ(due[1], (step + 1) % 6 == 0) << "step " << step;
  }
  EXPECT_EQ(captures[0], 12);  // 30 Hz
  EXPECT_EQ(captures[1], 2);   // 5 Hz over 0.4 s
  EXPECT_EQ(captures[2], 0);   // camera off
  EXPECT_EQ(captures[3], 0);   // battery empty
}

// On the fast path a released camera captures at its rate only when it could see something (a
// target not tracked, or one predicted near its view), and otherwise once per quiet period; the
// reference (full_frames) captures every frame.
TEST(StagesTest, AReleasedCameraSkipsTheFramesThatCouldShowNothing) {
  LoopSetup setup = Hallway(false);
  LoopState state = StartLoop(setup);
  state.decided = true;  // an empty decision: every robot released
  for (servo::ServoCommand& c : state.command) {
    c.camera_on = true;
    c.frame_rate = 5.0;  // every 6th step
  }
  const std::vector<Eigen::Isometry3d> X_WC = TrueCameras(setup, state);
  // Robot 1 stands at (-6, 3) and robot 6 at (4, 3), both looking along -y (a 56 degree view).
  EXPECT_TRUE(CouldSeeSomething(setup, state, X_WC[5]));  // nothing tracked: anything, anywhere
  state.predicted = {{1, Pose2{-6.0, 0.0, 0.0}}, {2, Pose2{8.0, 0.0, 0.0}}};
  EXPECT_TRUE(CouldSeeSomething(setup, state, X_WC[0]));   // target 1 right in front
  EXPECT_FALSE(CouldSeeSomething(setup, state, X_WC[5]));  // target 2 is 53 degrees off axis
  state.predicted[2] = Pose2{6.2, 0.0, 0.0};               // 36 degrees: within 1 m of the view
  EXPECT_TRUE(CouldSeeSomething(setup, state, X_WC[5]));
  state.predicted[2] = Pose2{8.0, 0.0, 0.0};

  const auto captures = [&](const LoopSetup& s) {
    std::vector<int> count(state.command.size(), 0);
    LoopState at = state;
    for (int step = 0; step < 60; ++step) {  // 2 s
      at.step = step;
      const std::vector<bool> due = CamerasDue(s, at, X_WC);
      for (size_t i = 0; i < due.size(); ++i) count[i] += due[i] ? 1 : 0;
    }
    return count;
  };
  const std::vector<int> fast = captures(setup);
  EXPECT_EQ(fast[0], 10);  // 5 Hz: it could see target 1
  EXPECT_EQ(fast[5], 2);   // once a second
  LoopSetup reference = setup;
  reference.config.full_frames = true;
  EXPECT_EQ(captures(reference)[5], 10);
  LoopSetup every = setup;
  every.config.quiet_survey_period = 0.0;
  EXPECT_EQ(captures(every)[5], 10);
}

Assignment Job(int robot, std::vector<int> targets) {
  Assignment a;
  a.robot_id = robot;
  a.target_ids = std::move(targets);
  a.goal = Pose2{1.0, 2.0, -1.0};
  a.predicted_value = 0.75;
  return a;
}

TEST(StagesTest, DecisionEventsAreTheDiffOfTwoDecisions) {
  Decision first;
  first.camera_count = 1;
  first.assignments = {Job(2, {1, 2})};
  first.released = {1, 3};
  const std::vector<LoopEvent> start = DecisionEvents(0.0, nullptr, first, {});
  ASSERT_EQ(start.size(), 4u);
  EXPECT_EQ(start[0].kind, "camera_count");
  EXPECT_EQ(start[0].detail, "0 -> 1");
  EXPECT_EQ(start[1].kind, "assign");
  EXPECT_EQ(start[1].robot_id, 2);
  EXPECT_EQ(start[1].targets, (std::vector<int>{1, 2}));
  EXPECT_EQ(start[1].detail, "goal 1 2 predicted E 0.75");
  EXPECT_EQ(start[2].kind, "release");
  EXPECT_EQ(start[2].robot_id, 1);
  EXPECT_EQ(start[3].robot_id, 3);

  // Robot 4 is called in for target 1: a handoff from robot 2; robots 1 and 3 stay released.
  Decision second;
  second.camera_count = 2;
  second.assignments = {Job(2, {2}), Job(4, {1})};
  second.released = {1, 3};
  const std::vector<LoopEvent> split = DecisionEvents(5.0, &first, second, {{1, 2}, {2, 2}});
  ASSERT_EQ(split.size(), 4u);
  EXPECT_EQ(split[0].detail, "1 -> 2");
  EXPECT_EQ(split[1].kind, "assign");
  EXPECT_EQ(split[1].targets, std::vector<int>{2});
  EXPECT_EQ(split[2].robot_id, 4);
  EXPECT_EQ(split[3].kind, "handoff");
  EXPECT_EQ(split[3].robot_id, 4);
  EXPECT_EQ(split[3].targets, std::vector<int>{1});
  EXPECT_EQ(split[3].detail, "from robot 2");
  EXPECT_EQ(split[3].time, 5.0);

  EXPECT_TRUE(DecisionEvents(6.0, &second, second, {{1, 4}, {2, 2}}).empty());
}

TEST(StagesTest, TheSchedulerRunsOncePerPeriod) {
  const LoopSetup setup = Hallway(true);
  LoopState state = StartLoop(setup);
  const std::vector<TargetEstimate> estimates = Estimate(setup, state, {}).estimates;
  ASSERT_EQ(estimates.size(), 2u);
  const DecideOutput first = Decide(setup, state, estimates);
  EXPECT_TRUE(first.decided_now);
  EXPECT_EQ(first.next_schedule, setup.scenario.parameters.period);
  EXPECT_GE(first.decision.camera_count, 1);
  EXPECT_FALSE(first.events.empty());

  state.decision = first.decision;
  state.decided = true;
  state.next_schedule = first.next_schedule;
  state.world.time = 0.5 * setup.scenario.parameters.period;
  const DecideOutput between = Decide(setup, state, estimates);
  EXPECT_FALSE(between.decided_now);
  EXPECT_TRUE(between.events.empty());
  EXPECT_EQ(between.decision.camera_count, first.decision.camera_count);
}

// X_CG of a target standing `depth` m in front of the camera, facing it, with its floor point
// `below` m under the optical centre and `right` m to the right.
Eigen::Isometry3d Facing(double right, double below, double depth) {
  Eigen::Isometry3d X_CG = Eigen::Isometry3d::Identity();
  X_CG.linear().col(0) = Eigen::Vector3d(0, 0, -1);  // G's facing points at the camera
  X_CG.linear().col(1) = Eigen::Vector3d(1, 0, 0);
  X_CG.linear().col(2) = Eigen::Vector3d(0, -1, 0);  // G's up is the image's up
  X_CG.translation() = Eigen::Vector3d(right, below, depth);
  return X_CG;
}

TEST(StagesTest, GroupMeasurementAveragesTheSeenTargetsAimPoints) {
  const LoopSetup setup = Hallway(false);
  const double h1 = setup.aim_height.at(1), h2 = setup.aim_height.at(2);
  CameraFrame frame;
  frame.captured = true;
  frame.seen = {{2, Facing(-0.5, 0.5, 2.0)}, {1, Facing(0.5, 0.5, 3.0)}};
  const Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  const auto m = GroupMeasurement(setup, {1, 2}, {}, frame, {}, X_WC);
  ASSERT_TRUE(m.has_value());
  const Vector2 c1(0.5 / 3.0, (0.5 - h1) / 3.0), c2(-0.5 / 2.0, (0.5 - h2) / 2.0);
  EXPECT_NEAR((m->center - 0.5 * (c1 + c2)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(m->depth, 2.5, 1e-12);
  EXPECT_EQ(m->target_id, 1);  // the group's first target seen
  ASSERT_TRUE(m->X_CG.has_value());
  EXPECT_TRUE(m->X_CG->isApprox(Facing(0.5, 0.5, 3.0)));

  // Only the second target seen: no pose for the servo's base (it is not the group's first).
  frame.seen = {{2, Facing(-0.5, 0.5, 2.0)}};
  const auto second = GroupMeasurement(setup, {1, 2}, {}, frame, {}, X_WC);
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(second->target_id, 2);
  EXPECT_FALSE(second->X_CG.has_value());
  EXPECT_NEAR((second->center - c2).norm(), 0.0, 1e-12);
  // Target 1 not seen but estimated: its estimate is projected with X_WC and counts in the aim.
  // The camera at the origin of W looking along z: a target estimated at (x, y) = (0.5, 3) on
  // the floor plane of W is at p_C = (0.5, 3, h1) with X_WC the identity, so the points are
  // compared in C directly.
  TargetEstimate estimate;
  estimate.id = 1;
  estimate.pose = {0.5, 3.0, 0.0};
  const auto both = GroupMeasurement(setup, {1, 2}, {}, frame, {estimate}, X_WC);
  ASSERT_TRUE(both.has_value());
  const Vector2 e1(0.5 / h1, 3.0 / h1);
  EXPECT_NEAR((both->center - 0.5 * (e1 + c2)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(both->depth, 0.5 * (h1 + 2.0), 1e-12);
  EXPECT_EQ(both->target_id, 2);
  // An estimate behind the camera: no measurement (the servo turns toward the estimates).
  estimate.pose = {0.5, 3.0, 0.0};
  const Eigen::Isometry3d X_WC_back(Eigen::Translation3d(0.0, 0.0, 2.0 * h1));
  EXPECT_FALSE(GroupMeasurement(setup, {1, 2}, {}, frame, {estimate}, X_WC_back).has_value());
  // Behind the camera, or a frame not captured: no measurement.
  frame.seen = {{1, Facing(0.0, 0.5, -1.0)}};
  EXPECT_FALSE(GroupMeasurement(setup, {1, 2}, {}, frame, {}, X_WC).has_value());
  frame.seen = {{1, Facing(0.5, 0.5, 3.0)}};
  frame.captured = false;
  EXPECT_FALSE(GroupMeasurement(setup, {1}, {}, frame, {}, X_WC).has_value());
}

// The old camera of a handover keeps the target handed over in its aim only while that keeps
// its own group in view: here the watched target is 45 degrees off the group's, beyond the
// hallway camera's field of view of about 56 degrees once both are centred at their mean.
TEST(StagesTest, GroupMeasurementKeepsAWatchedTargetOnlyWhereTheGroupStaysInView) {
  const LoopSetup setup = Hallway(false);
  ASSERT_NEAR(setup.fov, 2.0 * std::atan(320.0 / 600.0), 0.01);
  const double h2 = setup.aim_height.at(2);
  CameraFrame frame;
  frame.captured = true;
  frame.seen = {{2, Facing(0.0, 0.5, 2.0)}};  // the group, on the optical axis
  const Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  const Vector2 c2(0.0, (0.5 - h2) / 2.0);
  // Target 1 watched, estimated 45 degrees off the axis: left out. With X_WC the identity an
  // estimate at (x, y) on the floor plane of W is at p_C = (x, y, h1).
  const double h1 = setup.aim_height.at(1);
  TargetEstimate far;
  far.id = 1;
  far.pose = {h1, 0.0, 0.0};  // x / z = 1
  const auto alone = GroupMeasurement(setup, {2}, {1}, frame, {far}, X_WC);
  ASSERT_TRUE(alone.has_value());
  EXPECT_NEAR((alone->center - c2).norm(), 0.0, 1e-12);
  EXPECT_NEAR(alone->depth, 2.0, 1e-12);
  // Seen 0.3 m to the side of the group at 3 m: it fits and joins the aim.
  frame.seen = {{2, Facing(0.0, 0.5, 2.0)}, {1, Facing(0.3, 0.5, 3.0)}};
  const auto both = GroupMeasurement(setup, {2}, {1}, frame, {}, X_WC);
  ASSERT_TRUE(both.has_value());
  const Vector2 c1(0.3 / 3.0, (0.5 - h1) / 3.0);
  EXPECT_NEAR((both->center - 0.5 * (c1 + c2)).norm(), 0.0, 1e-12);
  EXPECT_EQ(both->target_id, 2);
  ASSERT_TRUE(both->X_CG.has_value());  // the group's first target is seen
  // Only the watched target seen, the group not estimated: the aim is the watched target's, with
  // no pose for the base (it is not the group's).
  frame.seen = {{1, Facing(0.3, 0.5, 3.0)}};
  const auto watched = GroupMeasurement(setup, {2}, {1}, frame, {}, X_WC);
  ASSERT_TRUE(watched.has_value());
  EXPECT_EQ(watched->target_id, 1);
  EXPECT_FALSE(watched->X_CG.has_value());
  EXPECT_NEAR((watched->center - c1).norm(), 0.0, 1e-12);
}

// A camera that handed a target over and now heads for a group it cannot see yet keeps the old
// target in its aim on the way: robot 1 (at (-6, 3), looking along -y) watches target 2 to its
// right, 1.8 m away, and its new group, target 1, is 10 m off to its left. Its pan turns right
// toward the watched target; with the group within view it turns left, toward the group.
TEST(StagesTest, AHandingOverCameraWatchesItsOldTargetUntilItsNewGroupIsInView) {
  const LoopSetup setup = Hallway(true);
  LoopState state = StartLoop(setup);
  state.decided = true;
  Assignment job;
  job.robot_id = 1;
  job.target_ids = {1};
  job.watching = {2};
  job.goal = {2.0, 2.0, -M_PI / 2};
  state.decision.assignments = {job};
  const size_t n = setup.scenario.robots.size();
  const sim::GroundTruth truth = sim::MakeGroundTruth(setup.scenario, state.world);
  const std::vector<Eigen::Isometry3d> X_WC = BelievedCameras(setup, state, truth);
  ASSERT_NEAR(X_WC[0].translation().x(), -6.0, 1e-9);
  TargetEstimate group, watched;
  group.id = 1;
  group.pose = {4.0, 0.0, M_PI};
  watched.id = 2;
  watched.pose = {-7.0, 1.5, M_PI / 2};
  SenseOutput sensed;
  sensed.frames.resize(n);
  sensed.proximity.resize(n);
  sensed.frames[0].captured = true;
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.translation() = Eigen::Vector3d(-7.0, 1.5, 0.0);
  sensed.frames[0].seen = {{2, X_WC[0].inverse() * X_WG}};
  const double e_group = EvaluateInRegion(Vector2(-6.0, 3.0), {group.pose},
                                          setup.scheduler.evaluation, setup.scenario.region);
  ASSERT_LT(e_group, setup.scheduler.handover_floor);
  const ActOutput on_the_way = Act(setup, state, {group, watched}, sensed, X_WC);
  EXPECT_LT(on_the_way.command[0].pan_rate, 0.0) << "toward the watched target, to the right";
  // The group 2.3 m away to the front left, in view from where the robot stands: it comes first.
  group.pose = {-4.5, 1.2, M_PI / 2};
  ASSERT_GE(EvaluateInRegion(Vector2(-6.0, 3.0), {group.pose}, setup.scheduler.evaluation,
                             setup.scenario.region),
            setup.scheduler.handover_floor);
  X_WG.translation() = Eigen::Vector3d(-4.5, 1.2, 0.0);
  sensed.frames[0].seen = {{1, X_WC[0].inverse() * X_WG}};
  const ActOutput in_view = Act(setup, state, {group, watched}, sensed, X_WC);
  EXPECT_GT(in_view.command[0].pan_rate, 0.0) << "toward the group, to the left";
}

// Perception puts what it sees into the world with the camera pose it is given, while the
// simulator renders from the true one: a believed pose 0.5 m off moves every measurement 0.5 m.
TEST(StagesTest, SensePlacesMeasurementsWithTheGivenCameraPose) {
  const LoopSetup setup = Hallway(false);
  Perception perception(setup, /*render=*/true);
  const LoopState state = StartLoop(setup);
  const sim::GroundTruth truth = sim::MakeGroundTruth(setup.scenario, state.world);
  SenseInput input;
  input.truth = &truth;
  input.due.assign(setup.scenario.robots.size(), false);
  input.due[0] = true;  // robot 1, above the objects' start, sees both
  for (const sim::RobotTruth& r : truth.robots) input.X_WC.push_back(r.X_WC);
  const SenseOutput seen = Sense(setup, perception, state, input);
  ASSERT_EQ(seen.measurements.size(), 2u);
  EXPECT_EQ(seen.frames_rendered, 1);
  EXPECT_EQ(seen.frames_processed, 1);
  EXPECT_TRUE(seen.frames[0].captured);
  EXPECT_FALSE(seen.frames[1].captured);
  EXPECT_EQ(seen.frames[0].seen.size(), 2u);
  for (const vision::TargetMeasurement& m : seen.measurements) {
    const vision::PlanarEstimate& e = m.hypotheses.at(0).estimate;
    for (const sim::TargetTruth& t : truth.targets) {
      if (t.id != m.target_id) continue;
      EXPECT_NEAR((e.X_WG.position() - t.pose.position()).norm(), 0.0, 0.05);
    }
  }

  SenseInput shifted = input;
  shifted.X_WC[0].pretranslate(Eigen::Vector3d(0.5, 0.0, 0.0));
  const SenseOutput moved = Sense(setup, perception, state, shifted);
  ASSERT_EQ(moved.measurements.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    const Pose2& a = seen.measurements[k].hypotheses.at(0).estimate.X_WG;
    const Pose2& b = moved.measurements[k].hypotheses.at(0).estimate.X_WG;
    EXPECT_NEAR(b.x - a.x, 0.5, 1e-9);
    EXPECT_NEAR(b.y - a.y, 0.0, 1e-9);
  }
}

// A tracking camera's frame rendered only inside its regions, grown as RenderedRegions says,
// holds in the regions exactly the pixels of the whole frame after defocus, gain and noise; the
// regions ungrown do not (the blur reads across their borders).
TEST(StagesTest, RenderedRegionsHoldTheDegradedWholeFramesPixels) {
  Scenario scenario =
      LoadScenario(VANTAGE_SOURCE_DIR "/data/scenarios/suite/degraded_low_light.yaml");
  Degradations d = scenario.degradations;
  ASSERT_GT(d.defocus_sigma_px, 0.0);
  ASSERT_GT(d.noise_sigma, 0.0);
  d.exposure_time = 0.0;
  sim::RenderScene scene;
  scene.region = MakeBoxRegion(-6.0, -6.0, 6.0, 6.0);
  TargetBody body;
  body.tags.push_back(TagSpec{3, Face::kFront, 0.2, 1.1});
  scene.targets.push_back(sim::RenderTarget{1, TargetPose(Pose2{0.0, 0.0, M_PI}), body});
  const Eigen::Isometry3d X_WC = CameraPose(Pose2{-2.0, 0.2, -0.1}, 0.0, 1.0);
  sim::Renderer renderer{CameraIntrinsics{}};
  const std::vector<cv::Rect> regions = {cv::Rect(250, 160, 140, 150), cv::Rect(0, 0, 60, 40)};
  const cv::Mat whole = sim::Degrade(renderer.Render(scene, X_WC), d, Eigen::Vector2d::Zero(), 77);
  const cv::Mat grown =
      sim::Degrade(renderer.RenderRegions(scene, X_WC, RenderedRegions(scenario, regions)), d,
                   Eigen::Vector2d::Zero(), 77);
  const cv::Mat bare =
      sim::Degrade(renderer.RenderRegions(scene, X_WC, regions), d, Eigen::Vector2d::Zero(), 77);
  double bare_difference = 0.0;
  for (const cv::Rect& r : regions) {
    EXPECT_EQ(cv::norm(whole(r), grown(r), cv::NORM_INF), 0.0) << r;
    bare_difference = std::max(bare_difference, cv::norm(whole(r), bare(r), cv::NORM_INF));
  }
  EXPECT_GT(bare_difference, 10.0);  // grey levels
  // Without defocus the regions are rendered as they are.
  scenario.degradations.defocus_sigma_px = 0.0;
  EXPECT_EQ(RenderedRegions(scenario, regions), regions);
}

TEST(StagesTest, AnOracleSeesWhatIsInViewWithoutRendering) {
  const LoopSetup setup = Hallway(true);
  Perception perception(setup, /*render=*/false);
  const LoopState state = StartLoop(setup);
  const sim::GroundTruth truth = sim::MakeGroundTruth(setup.scenario, state.world);
  SenseInput input;
  input.truth = &truth;
  input.due.assign(setup.scenario.robots.size(), true);
  for (const sim::RobotTruth& r : truth.robots) input.X_WC.push_back(r.X_WC);
  const SenseOutput out = Sense(setup, perception, state, input);
  EXPECT_EQ(out.frames_rendered, 0);
  EXPECT_TRUE(out.measurements.empty());
  for (size_t i = 0; i < out.frames.size(); ++i) {
    for (const auto& [id, X_CG] : out.frames[i].seen) {
      const Eigen::Isometry3d X_WG = truth.robots[i].X_WC * X_CG;
      EXPECT_TRUE(InView(setup.scenario.region, truth.robots[i].X_WC, setup.fov,
                         X_WG.translation().head<2>()));
    }
  }
  EXPECT_EQ(out.frames[0].seen.size(), 2u);  // robot 1 sees both objects
  EXPECT_TRUE(out.frames[1].seen.empty());   // robot 2: both beyond its 28 deg half-angle
  // Asking for images without a renderer names the problem.
  input.keep_images = true;
  EXPECT_THROW(Sense(setup, perception, state, input), InputError);
}

TEST(StagesTest, StepIsAFunctionOfItsState) {
  const LoopSetup setup = Hallway(true);
  Perception perception(setup, false);
  LoopState state = StartLoop(setup);
  for (int k = 0; k < 40; ++k) state = Step(setup, perception, state).next;
  EXPECT_EQ(state.step, 40);
  EXPECT_NEAR(state.world.time, 40 * setup.dt, 1e-9);
  const StepResult a = Step(setup, perception, state);
  const StepResult b = Step(setup, perception, state);
  EXPECT_EQ(a.next.step, 41);
  ASSERT_EQ(a.record.events.size(), b.record.events.size());
  for (size_t i = 0; i < a.next.world.robots.size(); ++i) {
    EXPECT_EQ(a.next.world.robots[i].base.x, b.next.world.robots[i].base.x);
    EXPECT_EQ(a.next.world.robots[i].pan, b.next.world.robots[i].pan);
    EXPECT_EQ(a.record.robots[i].e_true, b.record.robots[i].e_true);
  }
  EXPECT_EQ(a.record.sample.target_value, b.record.sample.target_value);
  EXPECT_TRUE(state.decided);  // the first decision was at t = 0
  EXPECT_EQ(a.record.time_before, state.world.time);
  EXPECT_NEAR(a.record.time - a.record.time_before, setup.dt, 1e-12);
}

// An 8 m x 6 m room with a door in its left wall (y in [2, 4]): target 1 stands still, target 2
// enters through the door at 2 s, target 3 walks out through it at 2.04 s. Robot 1, closest to
// target 1's optimum (4, 4), has a 3 J battery.
LoopSetup DoorRoom() {
  const Scenario scenario = ParseScenario(
      "region:\n"
      "  boundary: [[0, 0], [8, 0], [8, 6], [0, 6]]\n"
      "  entrances:\n"
      "    - [[0, 2], [0, 4]]\n"
      "camera: {width: 640, height: 480, fx: 600, fy: 600}\n"
      "parameters: {period: 0.5, rate: 10, duration: 6, seed: 1}\n"
      "targets:\n"
      "  - {id: 1, tags: {front: 0}, facing: 1.5707963267948966,\n"
      "     trajectory: {type: constant_velocity, start: [4, 2], velocity: [0, 0]}}\n"
      "  - {id: 2, tags: {front: 1},\n"
      "     trajectory: {type: constant_velocity, start: [0, 3], velocity: [0.3, 0],\n"
      "                  enter_time: 2}}\n"
      "  - {id: 3, tags: {front: 2},\n"
      "     trajectory: {type: constant_velocity, start: [1.02, 3.2], velocity: [-0.5, 0]}}\n"
      "robots:\n"
      "  - {id: 1, start: [4, 5, -1.5707963267948966], battery: {charge: 3}}\n"
      "  - {id: 2, start: [7, 5, -1.5707963267948966]}\n",
      "door_room.yaml");
  LoopConfig config;
  config.oracle = true;
  return MakeLoopSetup(scenario, config);
}

int CountEvents(const std::vector<LoopEvent>& events, const std::string& kind) {
  int n = 0;
  for (const LoopEvent& e : events) n += e.kind == kind ? 1 : 0;
  return n;
}

TEST(StagesTest, TargetsEnterAndLeaveAndABatteryRunsOut) {
  const LoopSetup setup = DoorRoom();
  Perception perception(setup, /*render=*/false);
  LoopState state = StartLoop(setup);
  std::vector<LoopEvent> events;
  std::vector<StepRecord> records;
  while (!Finished(setup, state)) {
    StepResult result = Step(setup, perception, state);
    for (const sim::RobotWorldState& r : result.record.world.robots) {
      ASSERT_GE(r.charge, 0.0) << "robot " << r.id << " at t = " << result.record.time;
    }
    events.insert(events.end(), result.record.events.begin(), result.record.events.end());
    records.push_back(std::move(result.record));
    state = std::move(result.next);
  }
  ASSERT_EQ(records.size(), 60u);

  // Target 2 enters once, at 2 s (within a step).
  ASSERT_EQ(CountEvents(events, "target_entered"), 1);
  ASSERT_EQ(CountEvents(events, "target_left"), 1);
  for (const LoopEvent& e : events) {
    if (e.kind == "target_entered") {
      EXPECT_THAT(e.targets, ::testing::ElementsAre(2));
      EXPECT_NEAR(e.time, 2.0, setup.dt + 1e-9);
      EXPECT_GE(e.time, 2.0 - 1e-9);
    }
    if (e.kind == "target_left") {
      EXPECT_THAT(e.targets, ::testing::ElementsAre(3));
      EXPECT_NEAR(e.time, 2.04, setup.dt + 1e-9);
      EXPECT_GE(e.time, 2.04);
    }
  }
  for (const StepRecord& r : records) {
    ASSERT_EQ(r.sample.target_present.size(), 3u);
    EXPECT_TRUE(r.sample.target_present[0]);
    EXPECT_EQ(r.sample.target_present[1], r.time >= 2.0 - 1e-9) << "t = " << r.time;
    EXPECT_EQ(r.sample.target_present[2], r.time < 2.04) << "t = " << r.time;
    // A decision never names a target that was absent when it was made.
    if (!r.decided_now) continue;
    for (const Assignment& a : r.decision.assignments) {
      for (int id : a.target_ids) {
        if (id == 2) {
          EXPECT_GE(r.time_before, 2.0 - 1e-9) << "t = " << r.time;
        }
        if (id == 3) {
          EXPECT_LT(r.time_before, 2.04) << "t = " << r.time;
        }
      }
    }
  }

  // Robot 1 runs out once, at exactly 0 J, and is replaced in the next step, not the next period.
  ASSERT_EQ(CountEvents(events, "depleted"), 1);
  size_t empty_step = records.size();
  for (size_t k = 0; k < records.size(); ++k) {
    for (const LoopEvent& e : records[k].events) {
      if (e.kind == "depleted") {
        EXPECT_EQ(e.robot_id, 1);
        empty_step = k;
      }
    }
  }
  ASSERT_LT(empty_step + 1, records.size());
  EXPECT_EQ(records[empty_step].world.robots[0].charge, 0.0);
  EXPECT_NEAR(records[empty_step].world.robots[0].energy, 3.0, 1e-9);
  ASSERT_NE(AssignmentOf(records[empty_step].decision, 1), nullptr);  // it was working
  const StepRecord& after = records[empty_step + 1];
  EXPECT_TRUE(after.decided_now);
  EXPECT_EQ(AssignmentOf(after.decision, 1), nullptr);
  EXPECT_THAT(after.decision.depleted, ::testing::ElementsAre(1));
  const Vector2 stopped = records[empty_step].world.robots[0].base.position();
  for (size_t k = empty_step; k < records.size(); ++k) {
    EXPECT_EQ(records[k].world.robots[0].charge, 0.0);
    EXPECT_EQ(records[k].world.robots[0].base.position(), stopped);
  }
}

TEST(StagesTest, MeasureReportsContactWithAPresentTargetsBody) {
  const LoopSetup setup = DoorRoom();  // robot_radius 0.3 m
  const LoopState state = StartLoop(setup);
  // Target 1 is a 0.3 m x 0.5 m box at (4, 2) facing +y: in W, x in [3.75, 4.25], y in
  // [1.85, 2.15].
  auto contacts = [&](const Vector2& robot1, const Vector2& robot2) {
    sim::WorldState after = state.world;
    after.time = setup.dt;
    after.robots[0].base.x = robot1.x();
    after.robots[0].base.y = robot1.y();
    after.robots[1].base.x = robot2.x();
    after.robots[1].base.y = robot2.y();
    std::vector<sim::RobotCommand> commands(2);
    commands[0].robot_id = 1;
    commands[1].robot_id = 2;
    const MeasureOutput out =
        Measure(setup, state, after, sim::MakeGroundTruth(setup.scenario, state.world),
                sim::MakeGroundTruth(setup.scenario, after), Decision{}, {}, commands, {});
    std::vector<LoopEvent> found;
    for (const LoopEvent& e : out.events) {
      if (e.kind == "contact") found.push_back(e);
    }
    return found;
  };
  // 0.25 m in front of the box (its centre 0.4 m away): a contact with target 1.
  const std::vector<LoopEvent> front = contacts({4.0, 2.4}, {7.0, 5.0});
  ASSERT_EQ(front.size(), 1u);
  EXPECT_EQ(front[0].robot_id, 1);
  EXPECT_THAT(front[0].targets, ::testing::ElementsAre(1));
  EXPECT_NEAR(front[0].time, setup.dt, 1e-12);
  // 0.35 m beside it (but 0.6 m from its centre) is clear; so is standing on the door where the
  // absent target 2 waits to enter.
  EXPECT_TRUE(contacts({4.6, 2.0}, {7.0, 5.0}).empty());
  EXPECT_TRUE(contacts({4.0, 2.5}, {0.1, 3.0}).empty());
}

TEST(StagesTest, AHandoffGapCountsOnlyWhileTheOldCameraCouldStillSeeTheTarget) {
  const LoopSetup setup = DoorRoom();  // d_opt 2 m, sigma 0.4 m
  // Target 1 stands at (4, 2) facing +y; robot 1 looks at it from (4, 4): E = 1. Robot 2, at
  // (7, 5), 4.2 m from it, takes it over.
  LoopState state = StartLoop(setup);
  state.world.robots[0].base = {4.0, 4.0, -M_PI / 2};
  Decision decision;
  Assignment job;
  job.robot_id = 2;
  job.target_ids = {1};
  decision.assignments.push_back(job);
  std::vector<sim::RobotCommand> commands(2);
  commands[0].robot_id = 1;
  commands[1].robot_id = 2;
  // One step: robot 1 stands where it was, then where it has moved to.
  auto measure = [&](const LoopState& from, const Vector2& robot1,
                     const std::map<int, int>& handed) {
    sim::WorldState after = from.world;
    after.time = from.world.time + setup.dt;
    after.robots[0].base.x = robot1.x();
    after.robots[0].base.y = robot1.y();
    return Measure(setup, from, after, sim::MakeGroundTruth(setup.scenario, from.world),
                   sim::MakeGroundTruth(setup.scenario, after), decision, {}, commands, handed);
  };
  const MeasureOutput opened = measure(state, {4.0, 4.0}, {{1, 1}});
  ASSERT_EQ(opened.open_handoffs.count(1), 1u);
  EXPECT_EQ(opened.open_handoffs.at(1).to_robot, 2);
  EXPECT_EQ(opened.open_handoffs.at(1).from_robot, 1);
  EXPECT_TRUE(opened.sample.target_in_handoff[0]);      // robot 1 could still see it: E = 1
  EXPECT_LT(opened.sample.target_value[0], kGapLevel);  // nobody looks at it: a handoff gap

  // Robot 1 drives off to 3.5 m from the target: E 0.0009 from there, whichever way it looked.
  // The handoff stays open (robot 2 does not see the target yet), but a gap is not its.
  LoopState next = state;
  next.open_handoffs = opened.open_handoffs;
  const MeasureOutput away = measure(next, {4.0, 5.5}, {});
  EXPECT_EQ(away.open_handoffs.count(1), 1u);
  EXPECT_FALSE(away.sample.target_in_handoff[0]);
  // 2.5 m away (E 0.46 turned toward it) it still could.
  EXPECT_TRUE(measure(next, {4.0, 4.5}, {}).sample.target_in_handoff[0]);
}

TEST(StagesTest, SetupRejectsWhatTheLoopCannotRun) {
  Scenario scenario = LoadScenario(VANTAGE_SOURCE_DIR "/data/scenarios/paper_fig6_hallway.yaml");
  EXPECT_THROW(MakeLoopSetup(scenario, {}, 0.0), InputError);
  LoopConfig bad;
  bad.full_frame_every = 0;
  EXPECT_THROW(MakeLoopSetup(scenario, bad), InputError);
  scenario.camera.reset();
  try {
    MakeLoopSetup(scenario, {});
    FAIL() << "a scenario without a camera was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("has no camera section"));
  }
}

}  // namespace
}  // namespace vantage::loop
