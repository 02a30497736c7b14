// Tests of motion blur by exposure (sim/exposure.h): the world rewound along its velocities, how
// many instants an exposure needs, and the blurred image: as wide as the image motion, the same
// light as the sharp frame at mid-exposure, and exactly the sharp frame when nothing moves.

#include "vantage/sim/exposure.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/input_error.h"
#include "vantage/io/scenario_io.h"

namespace vantage::sim {
namespace {

using ::testing::HasSubstr;

// A robot at the origin looking along +x; target 1, 3 m ahead, crosses the view at 1 m/s along
// +y (image right to left) with its front tag toward the camera; target 2 enters later.
Scenario Scene() {
  return ParseScenario(
      "region:\n"
      "  boundary: [[-5, -5], [8, -5], [8, 5], [-5, 5]]\n"
      "camera: {width: 320, height: 240, fx: 300, fy: 300}\n"
      "parameters: {rate: 10, duration: 5, seed: 3}\n"
      "degradations: {exposure_time: 0.02}\n"
      "robots:\n"
      "  - {id: 1, start: [0, 0, 0], mount_height: 1.2}\n"
      "targets:\n"
      "  - {id: 1, tags: {front: 0}, facing: 3.141592653589793, trajectory: {type: "
      "constant_velocity, start: [3, -1], velocity: [0, 1]}}\n"
      "  - {id: 2, tags: {front: 1}, trajectory: {type: constant_velocity, start: [4, 2], "
      "velocity: [0, 0], enter_time: 4}}\n",
      "exposure_test.yaml");
}

TEST(Exposure, RewindsAlongTheVelocities) {
  const Scenario s = Scene();
  WorldState w = WorldAt(s, 1.0);
  w.robots[0].velocity_W = {0.5, -0.2};
  w.robots[0].turn_rate = 0.3;
  w.robots[0].pan_rate = -0.1;
  const WorldState back = Rewound(w, 0.02);
  EXPECT_NEAR(back.time, w.time - 0.02, 1e-12);
  EXPECT_NEAR(back.robots[0].base.x, w.robots[0].base.x - 0.01, 1e-12);
  EXPECT_NEAR(back.robots[0].base.y, w.robots[0].base.y + 0.004, 1e-12);
  EXPECT_NEAR(back.robots[0].base.theta, w.robots[0].base.theta - 0.006, 1e-12);
  EXPECT_NEAR(back.robots[0].pan, w.robots[0].pan + 0.002, 1e-12);
  EXPECT_NEAR(back.targets[0].X_WG.y, w.targets[0].X_WG.y - 0.02, 1e-12);
  EXPECT_NEAR(back.targets[0].X_WG.theta, w.targets[0].X_WG.theta, 1e-12);
  EXPECT_FALSE(back.targets[1].present);
  EXPECT_EQ(back.targets[1].X_WG.x, w.targets[1].X_WG.x);
  EXPECT_THAT(test::InputErrorOf([&] { Rewound(w, -1.0); }), HasSubstr("rewind time is -1 s"));
}

TEST(Exposure, SamplesFollowTheImageMotion) {
  const Scenario s = Scene();
  WorldState w = WorldAt(s, 1.0);
  // 1 m/s at 3 m for 0.02 s with fx = 300 px: 2 px, so 3 instants.
  EXPECT_EQ(ExposureSamples(s, w, 0, 0.02), 3);
  EXPECT_EQ(ExposureSamples(s, w, 0, 0.0), 1);
  w.robots[0].pan_rate = 1.0;  // 1 rad/s: 6 px over the exposure
  EXPECT_EQ(ExposureSamples(s, w, 0, 0.02), 7);
  w.robots[0].pan_rate = 20.0;
  EXPECT_EQ(ExposureSamples(s, w, 0, 0.02), 8);  // at most 8
  w.robots[0].pan_rate = 0.0;
  w.targets[0].velocity = {0.0, 0.0};
  EXPECT_EQ(ExposureSamples(s, w, 0, 0.02), 1);  // nothing moves
}

// The columns of `row` where `image` differs from `sharp` by more than 12 grey levels: where the
// motion smeared an edge.
int SmearedWidth(const cv::Mat& sharp, const cv::Mat& image, int row) {
  int changed = 0;
  for (int u = 0; u < image.cols; ++u) {
    if (std::abs(int(image.at<uchar>(row, u)) - int(sharp.at<uchar>(row, u))) > 12) ++changed;
  }
  return changed;
}

TEST(Exposure, BlursByTheImageMotionAndKeepsTheLight) {
  const Scenario s = Scene();
  WorldState w = WorldAt(s, 1.0);
  Renderer renderer(*s.camera);
  const cv::Mat blurred = RenderExposure(renderer, s, w, 0, 0.02);
  const auto sharp_at = [&](double back) {
    const WorldState at = Rewound(w, back);
    return renderer.Render(MakeRenderScene(s, at), MakeGroundTruth(s, at).robots[0].X_WC);
  };
  const cv::Mat end = sharp_at(0.0), middle = sharp_at(0.01), start = sharp_at(0.02);
  // The target moved 2 px over the exposure, rendered at 3 instants: the frame is their mean.
  cv::Mat mean;
  cv::addWeighted(start, 1.0 / 3, end, 1.0 / 3, 0.0, mean, CV_32F);
  cv::Mat middle_f;
  middle.convertTo(middle_f, CV_32F, 1.0 / 3);
  mean += middle_f;
  cv::Mat blurred_f;
  blurred.convertTo(blurred_f, CV_32F);
  EXPECT_LE(cv::norm(blurred_f, mean, cv::NORM_INF), 0.5 + 1e-4);  // rounded once
  EXPECT_GT(cv::norm(blurred, end, cv::NORM_L1), 0.0);
  // The same light as the sharp frame at mid-exposure (a box shutter only moves it).
  EXPECT_NEAR(cv::mean(blurred)[0], cv::mean(middle)[0], 0.05);
  // A row through the plain lower body (0.6 m below the camera, 3 m away): its two side edges
  // each smear over about the 2 px of motion.
  const int row = 120 + 60;
  EXPECT_GE(SmearedWidth(end, blurred, row), 2);
  EXPECT_LE(SmearedWidth(end, blurred, row), 2 * (2 + 1));
  EXPECT_EQ(SmearedWidth(end, end, row), 0);

  // Nothing moving: exactly the sharp frame.
  w.targets[0].velocity = {0.0, 0.0};
  const cv::Mat still = RenderExposure(renderer, s, w, 0, 0.02);
  EXPECT_EQ(cv::norm(still, end, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(RenderExposure(renderer, s, WorldAt(s, 1.0), 0, 0.0), end, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace vantage::sim
