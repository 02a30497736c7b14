// The vision module on rendered images (vantage::sim's OSMesa renderer): a target's front tag at
// 2 m, seen head-on and from 40 degrees, detected and its pose estimated; X_CT against the
// renderer's exact ground truth, without and with seeded image noise.

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include "vantage/core/camera.h"
#include "vantage/model/body_frames.h"
#include "vantage/sim/render_scene.h"
#include "vantage/sim/renderer.h"
#include "vantage/vision/detector.h"
#include "vantage/vision/pose.h"

namespace vantage::vision {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kTagId = 3;
constexpr double kTagSize = 0.2;    // m, across the black border
constexpr double kTagHeight = 1.2;  // m, tag centre above the floor

double RotationError(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return Eigen::AngleAxisd(R_a.transpose() * R_b).angle();
}

// The tag's yaw seen from the camera: the angle of its z axis (into the tag) in C's x-z plane.
double Yaw(const Eigen::Isometry3d& X_CT) {
  const Eigen::Vector3d z = X_CT.linear().col(2);
  return std::atan2(z.x(), z.z());
}

struct View {
  sim::RenderScene scene;
  Eigen::Isometry3d X_WC;
  Eigen::Isometry3d X_CT;  // ground truth
};

// A target facing +x at (1, 0.5), and a level camera at the tag's height `distance` m from the
// tag centre on a ray `yaw` rad from the tag's outward normal, aimed at the tag centre.
View MakeView(double distance, double yaw) {
  View view;
  view.scene.region = MakeBoxRegion(-8.0, -8.0, 8.0, 8.0);
  sim::RenderTarget target;
  target.id = 1;
  target.X_WG = TargetPose(Pose2{1.0, 0.5, 0.0});
  target.body.tags.push_back(TagSpec{kTagId, Face::kFront, kTagSize, kTagHeight});
  view.scene.targets.push_back(target);

  const Eigen::Isometry3d X_WT = target.X_WG * TagPoseInTarget(target.body, target.body.tags[0]);
  const Eigen::Vector3d p_WT = X_WT.translation();
  const Eigen::Vector3d outward = -X_WT.linear().col(2);
  const double normal = std::atan2(outward.y(), outward.x());
  const Eigen::Vector2d p_WC = p_WT.head<2>() + distance * UnitVector(normal + yaw);
  const double heading = std::atan2(p_WT.y() - p_WC.y(), p_WT.x() - p_WC.x());
  view.X_WC = CameraPose(Pose2{p_WC.x(), p_WC.y(), heading}, 0.0, kTagHeight);
  view.X_CT = view.X_WC.inverse() * X_WT;
  return view;
}

sim::Renderer& SharedRenderer() {
  static sim::Renderer* renderer = new sim::Renderer(CameraIntrinsics{});
  return *renderer;
}

const TagDetector& SharedDetector() {
  static const TagDetector* detector = new TagDetector();
  return *detector;
}

// Detects the tag and returns both pose solutions, best first (empty when not detected once).
std::vector<TagPose> Estimate(const cv::Mat& image) {
  const auto detections = SharedDetector().Detect(image);
  if (detections.size() != 1 || detections[0].id != kTagId) return {};
  return EstimateTagPoses(detections[0], kTagSize, CameraModelFromIntrinsics(CameraIntrinsics{}));
}

TEST(RenderPoseTest, CleanRendersGiveTheTagPose) {
  struct Case {
    double yaw_deg;
    double max_translation;   // m
    double max_rotation_deg;  // of the better of the two solutions
  };
  // Measured (best solution): head-on 0.7 mm and 1.87 deg (the other solution 1.88 deg: the
  // head-on pair is nearly indistinguishable); 40 deg 1.4 mm and 0.09 deg; -40 deg 1.1 mm and
  // 0.56 deg.
  for (const Case& c : {Case{0.0, 0.005, 4.0}, Case{40.0, 0.005, 1.5}, Case{-40.0, 0.005, 1.5}}) {
    SCOPED_TRACE(testing::Message() << "yaw " << c.yaw_deg << " deg");
    const View view = MakeView(2.0, c.yaw_deg * kDeg);
    const cv::Mat image = SharedRenderer().Render(view.scene, view.X_WC);
    const auto poses = Estimate(image);
    ASSERT_EQ(poses.size(), 2u);
    const double translation = (poses[0].X_CT.translation() - view.X_CT.translation()).norm();
    const double rotation = RotationError(poses[0].X_CT.linear(), view.X_CT.linear());
    const double other = RotationError(poses[1].X_CT.linear(), view.X_CT.linear());
    std::cout << "[ measured ] render at 2 m, yaw " << c.yaw_deg << " deg: translation error "
              << translation << " m, rotation error " << rotation / kDeg << " deg (other "
              << other / kDeg << " deg), yaw " << Yaw(poses[0].X_CT) / kDeg << " vs "
              << Yaw(view.X_CT) / kDeg << " deg, reprojection " << poses[0].reprojection_error_px
              << " / " << poses[1].reprojection_error_px << " px\n";
    EXPECT_LT(translation, c.max_translation);
    EXPECT_LT(rotation / kDeg, c.max_rotation_deg);
    if (c.yaw_deg != 0.0) {
      // Oblique: the mirror solution is about twice the view angle away and fits worse.
      EXPECT_GT(other / kDeg, 60.0);
      EXPECT_GT(poses[1].reprojection_error_px, 3.0 * poses[0].reprojection_error_px);
    }
  }
}

TEST(RenderPoseTest, NoisyRendersShowTheHeadOnAmbiguity) {
  // Grey-level noise of 6 (of 255), 60 seeds per view; the yaw error of the best solution.
  Degradations degradations;
  degradations.noise_sigma = 6.0;
  constexpr int kSeeds = 60;
  struct Case {
    double yaw_deg;
    double max_yaw_rms_deg;
    double max_rotation_rms_deg;
    double max_translation_rms;  // m
  };
  // Measured: head-on yaw RMS 1.07 deg, rotation RMS 1.97 deg, 0.8 mm, the better-fitting
  // solution the closer one 60 % of the time; at 40 deg 0.07 deg, 0.12 deg, 0.9 mm, 100 %.
  for (const Case& c : {Case{0.0, 3.0, 4.0, 0.005}, Case{40.0, 0.5, 0.5, 0.005}}) {
    SCOPED_TRACE(testing::Message() << "yaw " << c.yaw_deg << " deg");
    const View view = MakeView(2.0, c.yaw_deg * kDeg);
    const cv::Mat clean = SharedRenderer().Render(view.scene, view.X_WC);
    double yaw_sq = 0.0, rotation_sq = 0.0, translation_sq = 0.0, split = 0.0;
    int detected = 0, best_is_closer = 0;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const cv::Mat image = sim::Degrade(clean, degradations, Eigen::Vector2d::Zero(), seed);
      const auto poses = Estimate(image);
      if (poses.size() != 2) continue;
      ++detected;
      const double yaw_error = Yaw(poses[0].X_CT) - Yaw(view.X_CT);
      yaw_sq += yaw_error * yaw_error;
      rotation_sq += std::pow(RotationError(poses[0].X_CT.linear(), view.X_CT.linear()), 2);
      translation_sq += (poses[0].X_CT.translation() - view.X_CT.translation()).squaredNorm();
      split += std::abs(Yaw(poses[0].X_CT) - Yaw(poses[1].X_CT));
      if (RotationError(poses[0].X_CT.linear(), view.X_CT.linear()) <=
          RotationError(poses[1].X_CT.linear(), view.X_CT.linear())) {
        ++best_is_closer;
      }
    }
    ASSERT_EQ(detected, kSeeds);
    const double yaw_rms_deg = std::sqrt(yaw_sq / detected) / kDeg;
    const double rotation_rms_deg = std::sqrt(rotation_sq / detected) / kDeg;
    const double translation_rms = std::sqrt(translation_sq / detected);
    std::cout << "[ measured ] noisy renders (sigma 6 grey levels) at 2 m, yaw " << c.yaw_deg
              << " deg: yaw RMS " << yaw_rms_deg << " deg, rotation RMS " << rotation_rms_deg
              << " deg, translation RMS " << translation_rms << " m, best is closer "
              << 100.0 * best_is_closer / detected << " %, mean split " << split / detected / kDeg
              << " deg\n";
    EXPECT_LT(yaw_rms_deg, c.max_yaw_rms_deg);
    EXPECT_LT(rotation_rms_deg, c.max_rotation_rms_deg);
    EXPECT_LT(translation_rms, c.max_translation_rms);
    if (c.yaw_deg != 0.0) {
      EXPECT_EQ(best_is_closer, detected);
    }
  }
}

}  // namespace
}  // namespace vantage::vision
