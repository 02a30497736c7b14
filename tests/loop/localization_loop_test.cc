// The loop with robots that localize themselves (the paper's Appendix A): noise-free
// localization is the truth, the beliefs' covariances are consistent with their errors, beacons
// bound the drift that dead reckoning alone lets grow with the distance driven, and perception,
// decisions and commands use the beliefs.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vantage/core/frames.h"
#include "vantage/io/scenario_io.h"
#include "vantage/loop/loop.h"
#include "vantage/loop/stages.h"

namespace vantage::loop {
namespace {

// The paper's hallway (8 robots on the north wall, two walkers), localized with `beacons` of
// four along the walls, run from the truth (the oracle) so only localization differs.
LoopSetup LocalizedHallway(int beacons, std::uint32_t seed, bool perfect = false) {
  Scenario s = LoadScenario(VANTAGE_SOURCE_DIR "/data/scenarios/paper_fig6_hallway.yaml");
  s.localization.enabled = true;
  const std::vector<Vector2> places = {{-7.5, -1.5}, {9.5, -1.5}, {1.0, -1.5}, {1.0, 3.8}};
  for (int b = 0; b < beacons; ++b) s.localization.beacons.push_back({"b", places[b]});
  ValidateScenario(s);
  LoopConfig config;
  config.oracle = true;
  config.perfect_localization = perfect;
  return MakeLoopSetup(s, config, 12.0, seed);
}

struct LoopRun {
  std::vector<StepRecord> records;
  double mean_e = 0.0;
};

LoopRun RunLoop(const LoopSetup& setup) {
  Perception perception(setup, false);
  LoopState state = StartLoop(setup);
  LoopRun run;
  double sum = 0.0;
  int samples = 0;
  for (int k = 0; k < setup.steps; ++k) {
    StepResult step = Step(setup, perception, state);
    state = std::move(step.next);
    for (double e : step.record.sample.target_value) {
      sum += e;
      ++samples;
    }
    run.records.push_back(std::move(step.record));
  }
  run.mean_e = sum / samples;
  return run;
}

TEST(LocalizationLoopTest, NoiseFreeLocalizationIsTheTruth) {
  LoopSetup setup = LocalizedHallway(4, 1);
  LocalizationSpec& l = setup.scenario.localization;
  l.odometry.translation_sigma = l.odometry.heading_sigma_per_metre =
      l.odometry.heading_sigma_per_radian = 0.0;
  l.ranging.sigma = 0.0;
  const LoopRun localized = RunLoop(setup);
  const LoopRun perfect = RunLoop(LocalizedHallway(4, 1, true));
  ASSERT_EQ(localized.records.size(), perfect.records.size());
  for (const StepRecord& r : localized.records) {
    ASSERT_EQ(r.belief.size(), r.truth.robots.size());
    for (size_t i = 0; i < r.belief.size(); ++i) {
      EXPECT_LT((r.belief[i].X_WB.position() - r.truth.robots[i].base.position()).norm(), 1e-6)
          << r.time;
    }
  }
  EXPECT_TRUE(perfect.records.back().belief.empty());
  EXPECT_NEAR(localized.mean_e, perfect.mean_e, 1e-6);
}

// Position errors of the robots that drive, against each belief's covariance: NEES.
struct Consistency {
  double nees = 0.0;        // mean over the samples
  double error = 0.0;       // mean position error (m)
  double late_error = 0.0;  // mean position error over the last third (m)
  int samples = 0;
};

Consistency Measure(int beacons) {
  Consistency c;
  int late = 0;
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    const LoopRun run = RunLoop(LocalizedHallway(beacons, seed));
    for (size_t k = 0; k < run.records.size(); ++k) {
      const StepRecord& r = run.records[k];
      for (size_t i = 0; i < r.belief.size(); ++i) {
        if (r.world.robots[i].distance < 0.5) continue;  // it has hardly moved
        const Vector2 e = r.belief[i].X_WB.position() - r.truth.robots[i].base.position();
        const Eigen::Matrix2d P = r.belief[i].covariance.topLeftCorner<2, 2>();
        c.nees += e.dot(P.inverse() * e);
        c.error += e.norm();
        ++c.samples;
        if (3 * k >= 2 * run.records.size()) {
          c.late_error += e.norm();
          ++late;
        }
      }
    }
  }
  c.nees /= c.samples;
  c.error /= c.samples;
  c.late_error /= late;
  return c;
}

TEST(LocalizationLoopTest, BeliefsAreConsistentAndBeaconsBoundTheDrift) {
  const Consistency alone = Measure(0);
  const Consistency fixed = Measure(4);
  RecordProperty("nees_dead_reckoning", std::to_string(alone.nees));
  RecordProperty("nees_beacons", std::to_string(fixed.nees));
  ASSERT_GT(alone.samples, 1000);
  EXPECT_NEAR(alone.nees, 2.0, 0.5);
  EXPECT_NEAR(fixed.nees, 2.0, 0.5);
  // Dead reckoning drifts as the robots drive; the fixes hold the error near the ranges'.
  EXPECT_GT(alone.late_error, alone.error);
  EXPECT_LT(fixed.error, 0.5 * alone.error);
}

// Heading errors of the robots that drive, against each belief's variance, with a noisy
// heading (0.05 rad per metre driven) and four beacons.
struct HeadingConsistency {
  double nees = 0.0;   // mean over the samples
  double error = 0.0;  // mean |heading error| (rad)
  int samples = 0;
};

HeadingConsistency MeasureHeading(bool from_track) {
  HeadingConsistency c;
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    LoopSetup setup = LocalizedHallway(4, seed);
    setup.scenario.localization.odometry.heading_sigma_per_metre = 0.05;
    setup.scenario.localization.heading_from_track = from_track;
    const LoopRun run = RunLoop(setup);
    for (const StepRecord& r : run.records) {
      for (size_t i = 0; i < r.belief.size(); ++i) {
        if (r.world.robots[i].distance < 0.5) continue;
        const double e = WrapAngle(r.belief[i].X_WB.theta - r.truth.robots[i].base.theta);
        c.nees += e * e / r.belief[i].covariance(2, 2);
        c.error += std::abs(e);
        ++c.samples;
      }
    }
  }
  c.nees /= c.samples;
  c.error /= c.samples;
  return c;
}

// The track between fixes holds the heading that odometry alone lets drift (mean error measured
// 0.032 rad against 0.062), and its variance stays consistent (NEES measured 1.05, odometry
// alone 0.96, against 1 for one degree of freedom).
TEST(LocalizationLoopTest, TheTrackBetweenFixesCorrectsTheHeading) {
  const HeadingConsistency odometry = MeasureHeading(false);
  const HeadingConsistency track = MeasureHeading(true);
  ASSERT_GT(track.samples, 1000);
  EXPECT_LT(track.error, 0.7 * odometry.error);
  EXPECT_NEAR(track.nees, 1.0, 0.3);
  EXPECT_NEAR(odometry.nees, 1.0, 0.3);
}

// The hallway from images (the real path), robots on dead reckoning with a noisy heading
// (0.05 rad per metre) and no range beacon, with or without four 0.3 m tags on the south wall.
struct SightedRun {
  double heading_error = 0.0;               // mean |heading error| (rad) of robots that drove 0.5 m
  double position_error = 0.0;              // the same of the position (m)
  int fused = 0;                            // sightings fused
  double worst_after_fusion = 0.0;          // largest position error right after a fusion (m)
  double worst_heading_after_fusion = 0.0;  // the same of the heading (rad)
};

SightedRun RunSighted(bool wall_tags) {
  Scenario s = LoadScenario(VANTAGE_SOURCE_DIR "/data/scenarios/paper_fig6_hallway.yaml");
  s.localization.enabled = true;
  s.localization.odometry.heading_sigma_per_metre = 0.05;
  if (wall_tags) {
    for (int k = 0; k < 4; ++k) {
      WallTagSpec tag;
      tag.id = 30 + k;
      tag.size = 0.3;
      tag.p_W = Vector2(-6.0 + 4.0 * k, -1.98);
      tag.facing = M_PI / 2;
      s.localization.wall_tags.push_back(tag);
    }
  }
  ValidateScenario(s);
  const LoopSetup setup = MakeLoopSetup(s, LoopConfig{}, 8.0, 3);
  Perception perception(setup, true);
  LoopState state = StartLoop(setup);
  SightedRun run;
  int samples = 0;
  for (int k = 0; k < setup.steps; ++k) {
    StepResult step = Step(setup, perception, state);
    const StepRecord& r = step.record;
    run.fused += r.sightings_fused;
    for (size_t i = 0; i < r.belief.size(); ++i) {
      const double e = (r.belief[i].X_WB.position() - r.truth.robots[i].base.position()).norm();
      if (state.next_sighting[i] != step.next.next_sighting[i]) {
        run.worst_after_fusion = std::max(run.worst_after_fusion, e);
        run.worst_heading_after_fusion =
            std::max(run.worst_heading_after_fusion,
                     std::abs(WrapAngle(r.belief[i].X_WB.theta - r.truth.robots[i].base.theta)));
      }
      if (r.world.robots[i].distance < 0.5) continue;
      run.heading_error +=
          std::abs(WrapAngle(r.belief[i].X_WB.theta - r.truth.robots[i].base.theta));
      run.position_error += e;
      ++samples;
    }
    state = std::move(step.next);
  }
  run.heading_error /= samples;
  run.position_error /= samples;
  return run;
}

// Tags on the wall fix the robots' whole pose from their own images: right after a sighting a
// robot is within 5 cm and 0.02 rad of where it is (measured 2.7 cm and 0.014 rad at worst,
// from up to 8 cm and 0.056 rad before), so over the run its errors are lower than dead
// reckoning's (measured 0.031 against 0.048 m, 0.037 against 0.046 rad: the driving robots'
// cameras watch the targets, and see a tag only in a full-frame pass, at most once a period).
TEST(LocalizationLoopTest, WallTagsSeenInTheImagesFixThePose) {
  const SightedRun blind = RunSighted(false);
  const SightedRun sighted = RunSighted(true);
  EXPECT_EQ(blind.fused, 0);
  EXPECT_GT(sighted.fused, 10);
  EXPECT_LT(sighted.worst_after_fusion, 0.05);
  EXPECT_LT(sighted.worst_heading_after_fusion, 0.02);
  EXPECT_LT(sighted.heading_error, 0.9 * blind.heading_error);
  EXPECT_LT(sighted.position_error, 0.8 * blind.position_error);
}

// The stages see the robots where they believe they are: the camera pose perception puts its
// measurements into the world with, and a holonomic command meant in the believed frame turned
// by the heading error for the true base.
TEST(LocalizationLoopTest, PerceptionAndCommandsUseTheBeliefs) {
  const LoopSetup setup = LocalizedHallway(4, 1);
  LoopState state = StartLoop(setup);
  state.belief[2].X_WB = {-1.8, 2.9, -1.5707963267948966 + 0.1};
  const sim::GroundTruth truth = sim::MakeGroundTruth(setup.scenario, state.world);
  const std::vector<Eigen::Isometry3d> X_WC = BelievedCameras(setup, state, truth);
  const Eigen::Isometry3d expected =
      CameraPose(state.belief[2].X_WB, truth.robots[2].pan, setup.scenario.robots[2].mount_height);
  EXPECT_TRUE(X_WC[2].isApprox(expected, 1e-12));
  EXPECT_TRUE(X_WC[0].isApprox(truth.robots[0].X_WC, 1e-12));  // its belief is the truth
  EXPECT_EQ(AsBelieved(setup, state).world.robots[2].base.x, -1.8);
  std::vector<sim::RobotCommand> commands(1);
  commands[0].robot_id = setup.scenario.robots[2].id;
  commands[0].velocity_W = {0.5, 0.0};
  ToTrueFrame(setup, state, truth, commands);
  // Believed heading 0.1 rad left of the truth: the base drives 0.1 rad right of what was meant.
  EXPECT_NEAR(commands[0].velocity_W.x(), 0.5 * std::cos(-0.1), 1e-12);
  EXPECT_NEAR(commands[0].velocity_W.y(), 0.5 * std::sin(-0.1), 1e-12);
}

}  // namespace
}  // namespace vantage::loop
