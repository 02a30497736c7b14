// A target's pose from its bundle (vision/target_pose.h): exact recovery from noise-free
// corners, the planar ambiguity of one tag seen head-on (two hypotheses, large tilt variance)
// against a bundle with a side tag (one hypothesis), rendered images, and the errors.

#include <cmath>
#include <iostream>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/input_error.h"
#include "vantage/core/frames.h"
#include "vantage/core/random.h"
#include "vantage/sim/render_scene.h"
#include "vantage/sim/renderer.h"
#include "vantage/vision/observe.h"
#include "vantage/vision/pose.h"
#include "vantage/vision/target_pose.h"

namespace vantage::vision {
namespace {

using ::testing::HasSubstr;
using vantage::test::InputErrorOf;

constexpr double kDeg = M_PI / 180.0;

double RotationError(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

// The eval body: a 0.3 m x 0.5 m box with 0.2 m tags at 1.2 m; the bundle adds both sides.
TargetSpec Target(bool sides) {
  TargetSpec t;
  t.id = 4;
  t.body.length = 0.3;
  t.body.width = 0.5;
  t.body.tags.push_back(TagSpec{0, Face::kFront, 0.2, 1.2});
  if (sides) {
    t.body.tags.push_back(TagSpec{1, Face::kLeft, 0.2, 1.2});
    t.body.tags.push_back(TagSpec{2, Face::kRight, 0.2, 1.2});
  }
  return t;
}

// A level camera at the front tag's height, `distance` m from the target, `angle` rad off its
// facing, aimed at the target origin's vertical.
Eigen::Isometry3d CameraAt(double distance, double angle) {
  const Vector2 p = distance * UnitVector(angle);
  return CameraPose(Pose2{p.x(), p.y(), angle + M_PI}, 0.0, 1.2);
}

// Exact detections of the bundle's tags that face the camera (normal within 80 degrees).
std::vector<TagDetection> ProjectTags(const TagBundle& bundle, const Eigen::Isometry3d& X_CG,
                                      const CameraModel& camera, double noise_px,
                                      std::uint64_t* rng) {
  std::vector<TagDetection> out;
  for (const BundleTag& tag : bundle.tags) {
    const Eigen::Isometry3d X_CT = X_CG * tag.X_GT;
    const Eigen::Vector3d to_camera = -X_CT.translation().normalized();
    if (-X_CT.linear().col(2).dot(to_camera) < std::cos(80 * kDeg)) continue;
    TagDetection d;
    d.id = tag.id;
    const auto corners = TagCornersInTag(tag.size);
    for (int c = 0; c < 4; ++c) {
      d.corners_px[c] = Project(camera, X_CT * corners[c]);
      if (rng)
        d.corners_px[c] += noise_px * Eigen::Vector2d{NextGaussian(*rng), NextGaussian(*rng)};
    }
    d.decision_margin = 50;
    d.corners_refined = true;  // exact or Gaussian corners: what the refinement aims at
    out.push_back(d);
  }
  return out;
}

const CameraModel kCamera{CameraIntrinsics{}, {}};

TEST(TargetPoseTest, NoiseFreeCornersGiveTheTargetPose) {
  for (bool sides : {false, true}) {
    const TagBundle bundle = BundleFromTarget(Target(sides));
    for (double angle_deg : {-50.0, -20.0, 0.0, 35.0, 70.0}) {
      SCOPED_TRACE(testing::Message() << (sides ? "bundle" : "single") << " " << angle_deg);
      const Eigen::Isometry3d X_WC = CameraAt(2.0, angle_deg * kDeg);
      const Eigen::Isometry3d X_CG = X_WC.inverse();  // G = W here: the target at the origin
      const auto detections = ProjectTags(bundle, X_CG, kCamera, 0.0, nullptr);
      const auto observations = EstimateTargetPoses(detections, "tag36h11", {bundle}, kCamera);
      ASSERT_EQ(observations.size(), 1u);
      const TargetObservation& o = observations[0];
      EXPECT_EQ(o.target_id, 4);
      const auto& best = o.hypotheses.front();
      EXPECT_LT(best.reprojection_error_px, 1e-6);
      EXPECT_LT(RotationError(best.X_CG.linear(), X_CG.linear()), 1e-6);
      EXPECT_LT((best.X_CG.translation() - X_CG.translation()).norm(), 1e-6);
      EXPECT_NEAR(FacingFromTarget(X_WC, best.X_CG), 0.0, 1e-6);
      EXPECT_EQ(o.coplanar, o.tag_ids.size() == 1);
    }
  }
}

// Head-on, one tag explains its corners by two poses a few degrees of tilt apart; a side tag in
// view removes the second. The covariance says how well the facing is known.
TEST(TargetPoseTest, ASideTagRemovesTheHeadOnAmbiguity) {
  std::uint64_t rng = 42;
  const Eigen::Isometry3d X_WC_front = CameraAt(3.0, 0.0);
  const TagBundle single = BundleFromTarget(Target(false));
  const auto d1 = ProjectTags(single, X_WC_front.inverse(), kCamera, 0.2, &rng);
  const auto o1 = EstimateTargetPoses(d1, "tag36h11", {single}, kCamera);
  ASSERT_EQ(o1.size(), 1u);
  ASSERT_EQ(o1[0].hypotheses.size(), 2u);
  EXPECT_TRUE(o1[0].coplanar);
  const double split = std::abs(WrapAngle(FacingFromTarget(X_WC_front, o1[0].hypotheses[0].X_CG) -
                                          FacingFromTarget(X_WC_front, o1[0].hypotheses[1].X_CG)));
  EXPECT_GT(split, 1.0 * kDeg);
  const double sigma_head_on =
      std::sqrt(PlanarPoseInWorld(X_WC_front, o1[0].hypotheses[0]).covariance(2, 2));

  // From 45 degrees the front and the right tags are both seen (the camera is off the right
  // side, angle -45): two planes, one answer.
  const Eigen::Isometry3d X_WC_side = CameraAt(3.0, -45.0 * kDeg);
  const TagBundle bundle = BundleFromTarget(Target(true));
  const auto d2 = ProjectTags(bundle, X_WC_side.inverse(), kCamera, 0.2, &rng);
  ASSERT_EQ(d2.size(), 2u);
  const auto o2 = EstimateTargetPoses(d2, "tag36h11", {bundle}, kCamera);
  ASSERT_EQ(o2.size(), 1u);
  EXPECT_FALSE(o2[0].coplanar);
  EXPECT_EQ(o2[0].tag_ids, (std::vector<int>{0, 2}));
  // Any second minimum explains the corners far worse.
  if (o2[0].hypotheses.size() > 1) {
    EXPECT_GT(o2[0].hypotheses[1].reprojection_error_px,
              5.0 * o2[0].hypotheses[0].reprojection_error_px);
  }
  const double facing = FacingFromTarget(X_WC_side, o2[0].hypotheses[0].X_CG);
  EXPECT_LT(std::abs(facing), 0.5 * kDeg);
  const double sigma_bundle =
      std::sqrt(PlanarPoseInWorld(X_WC_side, o2[0].hypotheses[0]).covariance(2, 2));
  EXPECT_LT(sigma_bundle, 0.25 * sigma_head_on);
  std::cout << "[ measured ] 3 m, 0.2 px noise: head-on single tag split " << split / kDeg
            << " deg, facing sigma " << sigma_head_on / kDeg << " deg; bundle at 45 deg sigma "
            << sigma_bundle / kDeg << " deg, error " << facing / kDeg << " deg\n";
}

// The covariance is honest: over seeded noise, the facing errors' spread matches the predicted
// sigma (within a factor of 1.5) where the fit is unambiguous.
TEST(TargetPoseTest, CovarianceMatchesTheScatter) {
  const TagBundle single = BundleFromTarget(Target(false));
  const Eigen::Isometry3d X_WC = CameraAt(2.0, 40.0 * kDeg);
  std::uint64_t rng = 7;
  TargetPoseConfig config;
  config.corner_sigma_px = 0.3;
  double sum_squares = 0.0, sum_predicted = 0.0;
  constexpr int kTrials = 300;
  for (int i = 0; i < kTrials; ++i) {
    const auto d = ProjectTags(single, X_WC.inverse(), kCamera, 0.3, &rng);
    const auto o = EstimateTargetPoses(d, "tag36h11", {single}, kCamera, config);
    ASSERT_EQ(o.size(), 1u);
    const PlanarEstimate e = PlanarPoseInWorld(X_WC, o[0].hypotheses[0]);
    sum_squares += e.X_WG.theta * e.X_WG.theta;
    sum_predicted += e.covariance(2, 2);
  }
  const double ratio = std::sqrt(sum_squares / sum_predicted);
  EXPECT_GT(ratio, 0.67);
  EXPECT_LT(ratio, 1.5);
  std::cout << "[ measured ] facing scatter / predicted sigma at 2 m, 40 deg: " << ratio << "\n";
}

TEST(TargetPoseTest, RenderedBundleFacing) {
  sim::Renderer renderer{CameraIntrinsics{}};
  const TargetSpec spec = Target(true);
  const TagBundle bundle = BundleFromTarget(spec);
  sim::RenderScene scene;
  scene.region = MakeBoxRegion(-10, -10, 10, 10);
  scene.targets.push_back(sim::RenderTarget{4, Eigen::Isometry3d::Identity(), spec.body});
  const TagDetector detector;
  for (double angle_deg : {-60.0, -30.0, 0.0, 30.0, 60.0}) {
    SCOPED_TRACE(angle_deg);
    const Eigen::Isometry3d X_WC = CameraAt(2.5, angle_deg * kDeg);
    const FrameObservation frame =
        ObserveFrame(detector, renderer.Render(scene, X_WC), {bundle}, 0.0, kCamera);
    ASSERT_EQ(frame.targets.size(), 1u);
    const auto& best = frame.targets[0].hypotheses[0];
    EXPECT_LT(std::abs(FacingFromTarget(X_WC, best.X_CG)), 0.5 * kDeg);
    EXPECT_LT((best.X_CG.translation() - X_WC.inverse().translation()).norm(), 0.01);
    if (angle_deg == 0.0) {
      EXPECT_EQ(frame.targets[0].tag_ids.size(), 1u);  // the sides are edge-on
    }
    if (std::abs(angle_deg) >= 60.0) {
      EXPECT_EQ(frame.targets[0].tag_ids.size(), 2u);
    }
  }
}

// One tag whose corners are libapriltag's own (the refinement declined the image): the frame's
// hypotheses are IPPE's two poses in IPPE's order, the lower-reprojection rule; the same corners
// marked refined get the Levenberg-Marquardt minima, which fit them at least as well.
TEST(TargetPoseTest, OneUnrefinedTagKeepsIppesPosesAndOrder) {
  const TagBundle bundle = BundleFromTarget(Target(false));
  std::uint64_t rng = 17;
  int differed = 0;
  for (double angle_deg : {-40.0, -3.0, 0.0, 4.0, 25.0, 60.0}) {
    SCOPED_TRACE(testing::Message() << angle_deg << " deg");
    const Eigen::Isometry3d X_CG = CameraAt(2.5, angle_deg * kDeg).inverse();
    auto detections = ProjectTags(bundle, X_CG, kCamera, 0.3, &rng);
    ASSERT_EQ(detections.size(), 1u);
    detections[0].corners_refined = false;
    const std::vector<TagPose> ippe = EstimateTagPoses(detections[0], 0.2, kCamera);
    const auto unrefined = EstimateTargetPoses(detections, "tag36h11", {bundle}, kCamera);
    ASSERT_EQ(unrefined.size(), 1u);
    ASSERT_EQ(unrefined[0].hypotheses.size(), ippe.size());
    const Eigen::Isometry3d X_GT = bundle.tags[0].X_GT;
    for (size_t h = 0; h < ippe.size(); ++h) {
      const Eigen::Isometry3d X_CT = unrefined[0].hypotheses[h].X_CG * X_GT;
      EXPECT_LT(RotationError(X_CT.linear(), ippe[h].X_CT.linear()), 1e-9) << "hypothesis " << h;
      EXPECT_LT((X_CT.translation() - ippe[h].X_CT.translation()).norm(), 1e-9);
      EXPECT_NEAR(unrefined[0].hypotheses[h].reprojection_error_px, ippe[h].reprojection_error_px,
                  1e-9);
    }
    detections[0].corners_refined = true;
    const auto refined = EstimateTargetPoses(detections, "tag36h11", {bundle}, kCamera);
    ASSERT_EQ(refined.size(), 1u);
    EXPECT_LE(refined[0].hypotheses.front().reprojection_error_px,
              ippe.front().reprojection_error_px + 1e-12);
    const Eigen::Isometry3d X_CT = refined[0].hypotheses.front().X_CG * X_GT;
    differed += RotationError(X_CT.linear(), ippe.front().X_CT.linear()) > 1e-6;
  }
  EXPECT_GT(differed, 0);  // the refined path is a different estimate, so the test can fail
}

TEST(TargetPoseTest, UnknownTagsAreIgnoredAndDuplicatesKeepTheStrongest) {
  const TagBundle bundle = BundleFromTarget(Target(false));
  const Eigen::Isometry3d X_WC = CameraAt(2.0, 30 * kDeg);
  auto d = ProjectTags(bundle, X_WC.inverse(), kCamera, 0.0, nullptr);
  ASSERT_EQ(d.size(), 1u);
  TagDetection stranger = d[0];
  stranger.id = 99;
  TagDetection weak = d[0];
  weak.decision_margin = 10;
  for (auto& c : weak.corners_px) c += Eigen::Vector2d(30, 0);  // a different place
  d.push_back(stranger);
  d.insert(d.begin(), weak);
  const auto o = EstimateTargetPoses(d, "tag36h11", {bundle}, kCamera);
  ASSERT_EQ(o.size(), 1u);
  EXPECT_LT((o[0].hypotheses[0].X_CG.translation() - X_WC.inverse().translation()).norm(), 1e-6);
  EXPECT_TRUE(EstimateTargetPoses(d, "tag25h9", {bundle}, kCamera).empty());  // other family
}

TEST(TargetPoseTest, ErrorsNameTheInput) {
  const TagBundle bundle = BundleFromTarget(Target(false));
  TagBundle twin = bundle;
  twin.target_id = 5;
  EXPECT_THAT(InputErrorOf([&] {
                EstimateTargetPoses({}, "tag36h11", {bundle, twin}, kCamera);
              }),
              HasSubstr("tag36h11 tag 0 is in the bundles of target 4 and target 5"));
  TargetPoseConfig config;
  config.corner_sigma_px = 0.0;
  EXPECT_THAT(InputErrorOf([&] { EstimateTargetPoses({}, "tag36h11", {bundle}, kCamera, config); }),
              HasSubstr("corner_sigma_px is 0"));
  config = {};
  config.max_iterations = 0;
  EXPECT_THAT(InputErrorOf([&] { EstimateTargetPoses({}, "tag36h11", {bundle}, kCamera, config); }),
              HasSubstr("max_iterations is 0"));
  EXPECT_THAT(InputErrorOf([&] {
                FacingFromTarget(
                    Eigen::Isometry3d(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY())),
                    Eigen::Isometry3d::Identity());
              }),
              HasSubstr("vertical"));
}

TEST(TargetPoseTest, OnlyStandingHypothesesAreKept) {
  // A camera 2 m in front of a target at the origin. Hypothesis 0 stands (G = W's orientation),
  // 1 leans 50 degrees, 2 lies on its side with its x axis vertical (the fit that has no facing).
  const Eigen::Isometry3d X_WC = CameraAt(2.0, 0.0);
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  auto hypothesis = [&](const Eigen::Matrix3d& R_WG) {
    Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
    X_WG.linear() = R_WG;
    TargetPoseHypothesis h;
    h.X_CG = X_CW * X_WG;
    return h;
  };
  TargetObservation observation;
  observation.target_id = 4;
  observation.hypotheses = {
      hypothesis(Eigen::Matrix3d::Identity()),
      hypothesis(Eigen::AngleAxisd(50.0 * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix()),
      hypothesis(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix())};
  const TargetObservation upright = UprightHypotheses(observation, X_WC);
  EXPECT_EQ(upright.target_id, 4);
  ASSERT_EQ(upright.hypotheses.size(), 2u);
  EXPECT_TRUE(upright.hypotheses[0].X_CG.isApprox(observation.hypotheses[0].X_CG));
  EXPECT_TRUE(upright.hypotheses[1].X_CG.isApprox(observation.hypotheses[1].X_CG));
  EXPECT_THROW(FacingFromTarget(X_WC, observation.hypotheses[2].X_CG), InputError);
  EXPECT_EQ(UprightHypotheses(observation, X_WC, 40.0 * kDeg).hypotheses.size(), 1u);
}

}  // namespace
}  // namespace vantage::vision
