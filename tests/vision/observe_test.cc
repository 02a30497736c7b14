// One frame through the pipeline (vision/observe.h): region-of-interest detection finds what the
// full frame finds, at the same corners; the predicted region holds the tags; tag sizes come from
// bundles; tags in no bundle get the default size.

#include <cmath>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/input_error.h"
#include "vantage/core/frames.h"
#include "vantage/model/body_frames.h"
#include "vantage/sim/render_scene.h"
#include "vantage/sim/renderer.h"
#include "vantage/vision/observe.h"

namespace vantage::vision {
namespace {

using ::testing::HasSubstr;
using vantage::test::InputErrorOf;

struct Scene {
  sim::RenderScene scene;
  std::vector<TagBundle> bundles;
  Eigen::Isometry3d X_WC;
};

// Two targets 1.2 m apart, 3 m in front of the camera; target 2 carries a 0.15 m tag.
Scene TwoTargets() {
  Scene s;
  s.scene.region = MakeBoxRegion(-10, -10, 10, 10);
  for (int i = 0; i < 2; ++i) {
    TargetSpec t;
    t.id = i + 1;
    t.body.tags.push_back(TagSpec{10 + i, Face::kFront, i == 0 ? 0.2 : 0.15, 1.2});
    const Eigen::Isometry3d X_WG = TargetPose(Pose2{0.0, -0.6 + 1.2 * i, 0.1 - 0.3 * i});
    s.scene.targets.push_back(sim::RenderTarget{t.id, X_WG, t.body});
    s.bundles.push_back(BundleFromTarget(t));
  }
  s.X_WC = CameraPose(Pose2{3.0, 0.1, M_PI}, 0.0, 1.1);
  return s;
}

TEST(ObserveTest, RegionsFindWhatTheFullFrameFinds) {
  const Scene s = TwoTargets();
  sim::Renderer renderer{CameraIntrinsics{}};
  const cv::Mat image = renderer.Render(s.scene, s.X_WC);
  const TagDetector detector;
  const CameraModel camera{CameraIntrinsics{}, {}};
  const FrameObservation full = ObserveFrame(detector, image, s.bundles, 0.0, camera);
  ASSERT_EQ(full.tags.size(), 2u);
  ASSERT_EQ(full.targets.size(), 2u);

  SearchRegions regions;
  for (size_t i = 0; i < 2; ++i) {
    const Eigen::Isometry3d X_CG = s.X_WC.inverse() * s.scene.targets[i].X_WG;
    const cv::Rect r = PredictedRegion(s.bundles[i], X_CG, camera, 10.0);
    ASSERT_FALSE(r.empty());
    for (const auto& c : full.tags[i].detection.corners_px) {
      EXPECT_TRUE(r.contains(cv::Point(static_cast<int>(c.x()), static_cast<int>(c.y()))));
    }
    EXPECT_LT(r.area(), image.total() / 10);  // a small part of the frame
    regions.push_back(r);
  }
  regions.push_back(regions[0]);  // overlapping regions report a tag once
  const FrameObservation roi = ObserveFrame(detector, image, s.bundles, 0.0, camera, {}, regions);
  ASSERT_EQ(roi.tags.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(roi.tags[i].detection.id, full.tags[i].detection.id);
    for (int c = 0; c < 4; ++c) {
      EXPECT_LT((roi.tags[i].detection.corners_px[c] - full.tags[i].detection.corners_px[c]).norm(),
                0.02);
    }
    EXPECT_NEAR(roi.tags[i].size, i == 0 ? 0.2 : 0.15, 1e-12);  // from the bundles
  }
  // Regions off the image, or empty, find nothing and do not fail.
  EXPECT_TRUE(ObserveFrame(detector, image, s.bundles, 0.0, camera, {},
                           SearchRegions{cv::Rect(-500, -500, 100, 100), cv::Rect()})
                  .tags.empty());
}

// A search plan: coarse regions (decimated) and fine ones (full resolution) find the tags of the
// full-resolution frame at its corners (refined at full resolution either way); a decimated
// whole frame with a fine region finds both, each once.
TEST(ObserveTest, APlanFindsTheTagsAtTheirCornersDecimatedOrNot) {
  const Scene s = TwoTargets();
  sim::Renderer renderer{CameraIntrinsics{}};
  const cv::Mat image = renderer.Render(s.scene, s.X_WC);
  const TagDetector detector;
  const CameraModel camera{CameraIntrinsics{}, {}};
  const std::vector<TagDetection> full = detector.Detect(image);
  ASSERT_EQ(full.size(), 2u);
  std::vector<cv::Rect> boxes;
  for (size_t i = 0; i < 2; ++i) {
    const Eigen::Isometry3d X_CG = s.X_WC.inverse() * s.scene.targets[i].X_WG;
    boxes.push_back(PredictedRegion(s.bundles[i], X_CG, camera, 20.0));
  }
  SearchPlan regions;
  regions.decimate = 2.0;
  regions.coarse = {boxes[0]};
  regions.fine = {boxes[1]};
  SearchPlan whole;
  whole.whole = true;
  whole.decimate = 2.0;
  whole.fine = {boxes[0], boxes[1]};
  for (const SearchPlan& plan : {regions, whole}) {
    const std::vector<TagDetection> found = DetectTagsIn(detector, image, plan);
    ASSERT_EQ(found.size(), 2u);
    for (size_t i = 0; i < 2; ++i) {
      EXPECT_EQ(found[i].id, full[i].id);
      for (int c = 0; c < 4; ++c) {
        EXPECT_LT((found[i].corners_px[c] - full[i].corners_px[c]).norm(), 0.05);
      }
    }
  }
  // Nothing to search finds nothing.
  EXPECT_TRUE(DetectTagsIn(detector, image, SearchPlan{}).empty());
}

TEST(ObserveTest, TagsInNoBundleUseTheDefaultSize) {
  const Scene s = TwoTargets();
  sim::Renderer renderer{CameraIntrinsics{}};
  const cv::Mat image = renderer.Render(s.scene, s.X_WC);
  const TagDetector detector;
  const CameraModel camera{CameraIntrinsics{}, {}};
  const FrameObservation frame = ObserveFrame(detector, image, {s.bundles[0]}, 0.15, camera);
  ASSERT_EQ(frame.tags.size(), 2u);
  EXPECT_EQ(frame.targets.size(), 1u);
  ASSERT_FALSE(frame.tags[1].poses.empty());
  const Eigen::Isometry3d X_CT =
      s.X_WC.inverse() * s.scene.targets[1].X_WG *
      TagPoseInTarget(s.scene.targets[1].body, s.scene.targets[1].body.tags[0]);
  EXPECT_LT((frame.tags[1].poses[0].X_CT.translation() - X_CT.translation()).norm(), 0.02);
  // Size 0: detections without poses.
  const FrameObservation bare = ObserveFrame(detector, image, {}, 0.0, camera);
  ASSERT_EQ(bare.tags.size(), 2u);
  EXPECT_TRUE(bare.tags[0].poses.empty());
  EXPECT_THAT(InputErrorOf([&] { ObserveFrame(detector, image, {}, -1.0, camera); }),
              HasSubstr("default tag size is -1 m"));
}

TEST(ObserveTest, PredictedRegionIsEmptyBehindTheCamera) {
  const Scene s = TwoTargets();
  const CameraModel camera{CameraIntrinsics{}, {}};
  const Eigen::Isometry3d behind =
      Eigen::Translation3d(0, 0, -3) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());
  EXPECT_TRUE(PredictedRegion(s.bundles[0], behind, camera, 5.0).empty());
}

// The next frame's search box: the corners' box grown by 60% of its larger side, 24 px at least.
TEST(ObserveTest, RegionAroundDetectionGrowsWithTheTag) {
  TagDetection small;
  small.corners_px = {Eigen::Vector2d(100, 120), Eigen::Vector2d(120, 120),
                      Eigen::Vector2d(120, 100), Eigen::Vector2d(100, 100)};
  EXPECT_EQ(RegionAroundDetection(small), cv::Rect(76, 76, 68, 68));  // 20 px: the 24 px floor
  TagDetection large = small;
  large.corners_px[1].x() = 200;  // 100 px wide, 20 px high
  large.corners_px[2].x() = 200;
  EXPECT_EQ(RegionAroundDetection(large), cv::Rect(40, 40, 220, 140));  // margin 60 px
}

}  // namespace
}  // namespace vantage::vision
