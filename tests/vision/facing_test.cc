// Facing from a tag's pose: exact on synthetic poses for every face, and on rendered images
// (vantage::sim's renderer) through detection and IPPE pose, against the renderer's ground truth.

#include "vantage/vision/facing.h"
#include "vantage/model/body_frames.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "vantage/core/camera.h"
#include "vantage/core/error.h"
#include "vantage/sim/render_scene.h"
#include "vantage/sim/renderer.h"
#include "vantage/vision/detector.h"
#include "vantage/vision/pose.h"

namespace vantage::vision {
namespace {

constexpr double kDeg = M_PI / 180.0;

double AngleError(double a, double b) { return std::abs(WrapAngle(a - b)); }

// A camera at the tag's height, `distance` m from the tag on a ray `yaw` rad from its outward
// normal, looking at the tag centre.
Eigen::Isometry3d CameraLookingAtTag(const Eigen::Isometry3d& X_WT, double distance, double yaw) {
  const Eigen::Vector3d outward = -X_WT.linear().col(2);
  const double normal = std::atan2(outward.y(), outward.x());
  const Vector2 p_WC = X_WT.translation().head<2>() + distance * UnitVector(normal + yaw);
  const Vector2 to_tag = X_WT.translation().head<2>() - p_WC;
  return CameraPose(Pose2{p_WC.x(), p_WC.y(), std::atan2(to_tag.y(), to_tag.x())}, 0.0,
                    X_WT.translation().z());
}

TEST(FacingTest, ExactFromEveryFaceAndHeading) {
  TargetBody body;
  body.tags = {TagSpec{0, Face::kFront, 0.2, 1.2}, TagSpec{1, Face::kLeft, 0.2, 1.2},
               TagSpec{2, Face::kBack, 0.2, 1.2}, TagSpec{3, Face::kRight, 0.2, 1.2}};
  for (double phi : {0.0, 0.7, -2.0, 3.1}) {
    const Eigen::Isometry3d X_WG = TargetPose(Pose2{1.0, -2.0, phi});
    for (const TagSpec& tag : body.tags) {
      const Eigen::Isometry3d X_WT = X_WG * TagPoseInTarget(body, tag);
      for (double yaw : {-0.8, 0.0, 0.5}) {
        const Eigen::Isometry3d X_WC = CameraLookingAtTag(X_WT, 2.5, yaw);
        const Eigen::Isometry3d X_CT = X_WC.inverse() * X_WT;
        EXPECT_LT(AngleError(FacingFromTag(X_WC, X_CT, tag.face), phi), 1e-12)
            << "phi " << phi << ", face " << static_cast<int>(tag.face);
        // Standing `yaw` to the tag's left of its normal, the camera sees the tag turned toward
        // its own right: the relative yaw is -yaw.
        EXPECT_NEAR(RelativeYaw(X_CT), -yaw, 1e-12);
      }
    }
  }
}

TEST(FacingTest, VerticalNormalIsAnError) {
  // Camera and tag both with z along W's z: a tag lying flat on the floor, seen from below.
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  EXPECT_THROW(FacingFromTag(identity, identity, Face::kFront), InputError);
}

TEST(FacingTest, EvaluationFromTheEstimateIsEq3) {
  const EvaluationParams params;
  EXPECT_NEAR(EvaluationFromEstimate({0.0, 2.0}, {0.0, 0.0}, M_PI / 2, params), 1.0, 1e-12);
  EXPECT_NEAR(EvaluationFromEstimate({1.0, 1.5}, {0.0, 0.0}, 1.2, params),
              ETotal({1.0, 1.5}, Pose2{0.0, 0.0, 1.2}, params), 1e-15);
}

// Rendered 640x480 images (fx = 600), 0.2 m front tag at 2 m: the facing error from one image.
TEST(FacingTest, FromRenderedImages) {
  sim::RenderScene scene;
  scene.region = MakeBoxRegion(-8, -8, 8, 8);
  sim::RenderTarget target;
  target.id = 1;
  const double phi = 0.4;
  target.X_WG = TargetPose(Pose2{1.0, 0.5, phi});
  target.body.tags.push_back(TagSpec{7, Face::kFront, 0.2, 0.5});
  scene.targets.push_back(target);
  const Eigen::Isometry3d X_WT = target.X_WG * TagPoseInTarget(target.body, target.body.tags[0]);
  const CameraIntrinsics k;
  sim::Renderer renderer(k);
  const TagDetector detector;
  struct Case {
    double yaw_deg;
    double bound_deg;  // single-frame facing error allowed
  };
  // Head-on a single planar tag is ambiguous (the two IPPE solutions differ by a few degrees);
  // from 20 degrees on the right solution is clear.
  for (const Case& c : {Case{0.0, 4.0}, Case{20.0, 1.0}, Case{-40.0, 1.0}, Case{60.0, 1.0}}) {
    const Eigen::Isometry3d X_WC = CameraLookingAtTag(X_WT, 2.0, c.yaw_deg * kDeg);
    const std::vector<TagDetection> detections = detector.Detect(renderer.Render(scene, X_WC));
    ASSERT_EQ(detections.size(), 1u) << "yaw " << c.yaw_deg;
    const std::vector<TagPose> poses =
        EstimateTagPoses(detections[0], 0.2, CameraModelFromIntrinsics(k));
    ASSERT_FALSE(poses.empty());
    const double error = AngleError(FacingFromTag(X_WC, poses[0].X_CT, Face::kFront), phi);
    EXPECT_LT(error, c.bound_deg * kDeg)
        << "yaw " << c.yaw_deg << " deg: facing error " << error / kDeg << " deg";
    std::printf("relative yaw %+.0f deg: facing error %.3f deg\n", c.yaw_deg, error / kDeg);
  }
}

}  // namespace
}  // namespace vantage::vision
