// Tests of the OSMesa renderer and the image degradations (sim/renderer.cc, sim/degrade.cc):
// rendered tags detected by the real libapriltag exactly where the ground truth projects them,
// determinism, occlusion, colour, the degradations' statistics and the missing-OSMesa error.
//
// Set VANTAGE_RENDER_PREVIEW_DIR to a folder to also write preview PNGs of a few views there.

#include "vantage/model/body_frames.h"
#include "vantage/sim/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <opencv2/imgproc.hpp>

#include "vantage/core/error.h"
#include "vantage/sim/render_scene.h"

namespace vantage::sim {
namespace {

using ::testing::HasSubstr;

// ---------------------------------------------------------------------------------------------
// Detection helper: libapriltag tag36h11, decimate 1, edge refinement on, one thread.

struct Detection {
  int id = -1;
  // Corners in libapriltag's order, in the pinhole pixel-centre convention of docs/notation.md.
  std::array<Eigen::Vector2d, 4> corners;
};

class Detector {
 public:
  Detector() : family_(tag36h11_create()), detector_(apriltag_detector_create()) {
    apriltag_detector_add_family(detector_, family_);
    detector_->quad_decimate = 1.0f;
    detector_->quad_sigma = 0.0f;
    detector_->refine_edges = true;
    detector_->nthreads = 1;
  }
  ~Detector() {
    apriltag_detector_destroy(detector_);
    tag36h11_destroy(family_);
  }
  Detector(const Detector&) = delete;
  Detector& operator=(const Detector&) = delete;

  std::vector<Detection> Detect(const cv::Mat& grey) const {
    EXPECT_EQ(grey.type(), CV_8UC1);
    image_u8_t image{grey.cols, grey.rows, static_cast<int32_t>(grey.step[0]), grey.data};
    zarray_t* found = apriltag_detector_detect(detector_, &image);
    std::vector<Detection> detections;
    for (int i = 0; i < zarray_size(found); ++i) {
      apriltag_detection_t* d = nullptr;
      zarray_get(found, i, &d);
      Detection detection;
      detection.id = d->id;
      // libapriltag puts the top-left pixel's centre at (0.5, 0.5); ours is at (0, 0). This is
      // the one place the offset is removed.
      for (int c = 0; c < 4; ++c) detection.corners[c] = {d->p[c][0] - 0.5, d->p[c][1] - 0.5};
      detections.push_back(detection);
    }
    apriltag_detections_destroy(found);
    return detections;
  }

 private:
  apriltag_family_t* family_;
  apriltag_detector_t* detector_;
};

const Detector& SharedDetector() {
  static const Detector* detector = new Detector();
  return *detector;
}

// ---------------------------------------------------------------------------------------------
// Scenes

constexpr int kTagId = 7;
constexpr double kTagSize = 0.2;    // m, across the black border
constexpr double kTagHeight = 1.2;  // m, tag centre above the floor

CameraIntrinsics Intrinsics() { return CameraIntrinsics{}; }  // 640 x 480, f = 600, centred

TargetBody BoxBody(int tag_id = kTagId) {
  TargetBody body;
  body.tags.push_back(TagSpec{tag_id, Face::kFront, kTagSize, kTagHeight});
  return body;
}

RenderScene RoomScene() {
  RenderScene scene;
  scene.region = MakeBoxRegion(-6.0, -6.0, 6.0, 6.0);
  scene.wall_height = 2.5;
  return scene;
}

RenderTarget Target(int id, const Pose2& pose, TargetBody body = BoxBody()) {
  return RenderTarget{id, TargetPose(pose), std::move(body)};
}

// The room with an obstacle and two targets, seen whole from (-2.5, 0.3).
RenderScene RoomWithTwoTargets() {
  RenderScene scene = RoomScene();
  scene.region.obstacles.push_back(
      MakeObstacle(Polygon{{{1.0, 1.0}, {2.0, 1.0}, {2.0, 1.6}, {1.0, 1.6}}}, 1.0, "obstacle 1"));
  scene.targets.push_back(Target(1, Pose2{0.0, 0.0, M_PI}));
  scene.targets.push_back(Target(2, Pose2{1.5, -1.0, 2.5}));
  return scene;
}

// A camera `distance` m from the target's front tag, on a horizontal ray `yaw` rad from the
// tag's outward normal, at `height` m, aimed at the tag centre and then turned by `offset_yaw`
// (rad, left) and `offset_pitch` (rad, up) so the tag is not always at the image centre. No roll.
Eigen::Isometry3d CameraFacingTag(const RenderTarget& target, double distance, double yaw,
                                  double height, double offset_yaw = 0.0,
                                  double offset_pitch = 0.0) {
  const Eigen::Isometry3d X_WT = target.X_WG * TagPoseInTarget(target.body, target.body.tags[0]);
  const Eigen::Vector3d p_WT = X_WT.translation();
  const Eigen::Vector3d outward = -X_WT.linear().col(2);
  const double normal_angle = std::atan2(outward.y(), outward.x());
  const Eigen::Vector3d p_WC = p_WT + distance * Eigen::Vector3d(std::cos(normal_angle + yaw),
                                                                 std::sin(normal_angle + yaw), 0.0);
  const Eigen::Vector3d p(p_WC.x(), p_WC.y(), height);
  const Eigen::Vector3d to_tag = p_WT - p;
  const double heading = std::atan2(to_tag.y(), to_tag.x()) + offset_yaw;
  const double pitch = std::atan2(to_tag.z(), to_tag.head<2>().norm()) + offset_pitch;
  Eigen::Isometry3d X_WC = CameraPose(Pose2{p.x(), p.y(), heading}, 0.0, height);
  // Pitch up: about the camera's x axis (x right, y down) a positive rotation tilts z towards -y.
  X_WC.linear() = X_WC.linear() * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX());
  return X_WC;
}

std::array<Eigen::Vector2d, 4> ProjectedCorners(const CameraIntrinsics& k,
                                                const Eigen::Isometry3d& X_WC,
                                                const RenderTarget& target, const TagSpec& tag) {
  const Eigen::Isometry3d X_CT = X_WC.inverse() * target.X_WG * TagPoseInTarget(target.body, tag);
  std::array<Eigen::Vector2d, 4> corners;
  const auto corners_T = TagCornersInTag(tag.size);
  for (int c = 0; c < 4; ++c) corners[c] = Project(k, X_CT * corners_T[c]);
  return corners;
}

Renderer& SharedRenderer() {
  static Renderer* renderer = new Renderer(Intrinsics());
  return *renderer;
}

// ---------------------------------------------------------------------------------------------
// Exactness

struct ViewCase {
  double distance;  // m
  double yaw_deg;   // view ray from the tag normal
  double height;    // camera height (m); != kTagHeight pitches the camera
  double offset_yaw_deg;
  double offset_pitch_deg;
};

// libapriltag's corners against the ground truth. Its edge refinement steps 0.25 px along each
// edge normal over a window of +-2 px, which alone puts a straight edge up to ~0.125 px off and
// a corner up to ~0.35 px off at oblique views: renders supersampled 4x and area-averaged (as
// close to ideal as pixels get) gave the same statistics as these (max 0.34 px, mean 0.15 px
// over 540 corners), and the rendering itself is within 0.02 px (RenderedBorderIsWhereItProjects).
// So the bounds here are libapriltag's, not the renderer's: every corner within 0.4 px, the mean
// within 0.2 px, no bias beyond 0.1 px, and 85% of corners within 0.25 px (measured 91%).
TEST(RendererTest, DetectedCornersMatchProjectedGroundTruth) {
  const CameraIntrinsics k = Intrinsics();
  Renderer& renderer = SharedRenderer();
  RenderScene scene = RoomScene();
  scene.targets.push_back(Target(1, Pose2{0.3, -0.4, 0.35}));
  const RenderTarget& target = scene.targets[0];

  std::vector<ViewCase> cases;
  for (double distance : {1.0, 1.5, 2.0, 3.0, 4.0}) {
    for (double yaw : {-60.0, -45.0, -30.0, -15.0, 0.0, 10.0, 30.0, 45.0, 60.0}) {
      cases.push_back({distance, yaw, kTagHeight, 0.0, 0.0});
    }
  }
  // Pitched (camera below the tag, looking up), and the tag away from the image centre.
  for (double distance : {1.0, 2.0, 3.0}) {
    for (double yaw : {-40.0, 0.0, 25.0}) cases.push_back({distance, yaw, 0.5, 0.0, 0.0});
  }
  cases.push_back({2.0, 0.0, kTagHeight, 12.0, 0.0});
  cases.push_back({2.0, 20.0, kTagHeight, -15.0, 8.0});
  cases.push_back({3.0, -35.0, 0.8, 10.0, -6.0});
  cases.push_back({1.2, 5.0, 0.6, -20.0, 10.0});

  std::vector<double> errors;
  Eigen::Vector2d bias = Eigen::Vector2d::Zero();
  for (const ViewCase& c : cases) {
    SCOPED_TRACE(testing::Message() << "distance " << c.distance << " m, yaw " << c.yaw_deg
                                    << " deg, height " << c.height << " m, offsets "
                                    << c.offset_yaw_deg << ", " << c.offset_pitch_deg << " deg");
    const Eigen::Isometry3d X_WC =
        CameraFacingTag(target, c.distance, c.yaw_deg * M_PI / 180.0, c.height,
                        c.offset_yaw_deg * M_PI / 180.0, c.offset_pitch_deg * M_PI / 180.0);
    const cv::Mat image = renderer.Render(scene, X_WC);
    const std::vector<Detection> detections = SharedDetector().Detect(image);
    ASSERT_EQ(detections.size(), 1u);
    EXPECT_EQ(detections[0].id, kTagId);
    const auto expected = ProjectedCorners(k, X_WC, target, target.body.tags[0]);
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d error = detections[0].corners[i] - expected[i];
      EXPECT_LE(error.norm(), 0.4) << "corner " << i;
      errors.push_back(error.norm());
      bias += error;
    }
  }
  bias /= static_cast<double>(errors.size());
  std::sort(errors.begin(), errors.end());
  const double max = errors.back();
  const double mean = std::accumulate(errors.begin(), errors.end(), 0.0) / errors.size();
  const double within =
      static_cast<double>(std::upper_bound(errors.begin(), errors.end(), 0.25) - errors.begin()) /
      errors.size();
  EXPECT_LE(mean, 0.2);
  EXPECT_LE(bias.norm(), 0.1);
  EXPECT_GE(within, 0.85);
  std::printf(
      "libapriltag corners vs ground truth, %zu views, %zu corners: max %.3f px, mean %.3f px, "
      "median %.3f px, bias (%+.3f, %+.3f) px, %.1f%% within 0.25 px\n",
      cases.size(), errors.size(), max, mean, errors[errors.size() / 2], bias.x(), bias.y(),
      100.0 * within);
}

// An estimator of the tag's outer border independent of libapriltag, to check the rendering on
// its own: along each scanline that crosses a border edge, the edge sits where the black and
// white areas balance (the sum of the normalised intensities over a window around the edge is
// the white length), which holds for any area-preserving anti-aliasing. Lines fitted to those
// points on the four edges meet at the corners. `expected` (the projected corners) only places
// the windows; the window half-width is `window` px. The border is black (0); `white` is the
// quiet zone's grey level (uniform: the face is flat-shaded).
std::array<Eigen::Vector2d, 4> MeasureBorderCorners(const cv::Mat& grey,
                                                    const std::array<Eigen::Vector2d, 4>& expected,
                                                    int window, double white) {
  const Eigen::Vector2d centre = 0.25 * (expected[0] + expected[1] + expected[2] + expected[3]);
  std::array<Eigen::Vector3d, 4> lines;  // a x + b y = c, (a, b) unit
  for (int e = 0; e < 4; ++e) {
    const Eigen::Vector2d p = expected[e], q = expected[(e + 1) % 4];
    const Eigen::Vector2d d = q - p;
    const bool vertical = std::abs(d.y()) > std::abs(d.x());  // scan rows, else columns
    // Sample the middle of the edge, away from the corners.
    const double t_lo = 0.2, t_hi = 0.8;
    const double s_lo = vertical ? std::min(p.y() + t_lo * d.y(), p.y() + t_hi * d.y())
                                 : std::min(p.x() + t_lo * d.x(), p.x() + t_hi * d.x());
    const double s_hi = vertical ? std::max(p.y() + t_lo * d.y(), p.y() + t_hi * d.y())
                                 : std::max(p.x() + t_lo * d.x(), p.x() + t_hi * d.x());
    std::vector<Eigen::Vector2d> points;
    for (int s = static_cast<int>(std::ceil(s_lo)); s <= static_cast<int>(std::floor(s_hi)); ++s) {
      // Where the expected edge crosses scanline s, and which side the tag's inside is.
      const double along = vertical ? (s - p.y()) / d.y() : (s - p.x()) / d.x();
      const Eigen::Vector2d crossing = p + along * d;
      const double r = vertical ? crossing.x() : crossing.y();
      const double inside = vertical ? centre.x() - crossing.x() : centre.y() - crossing.y();
      auto at = [&](int i) {
        return vertical ? static_cast<double>(grey.at<uchar>(s, i))
                        : static_cast<double>(grey.at<uchar>(i, s));
      };
      const int lo = static_cast<int>(std::floor(r)) - window + 1;
      const int hi = static_cast<int>(std::floor(r)) + window;
      double white_length = 0.0;
      for (int i = lo; i <= hi; ++i) white_length += at(i) / white;
      // Pixel i spans [i - 0.5, i + 0.5]: white on the low side ends at lo - 0.5 + length.
      const double edge = inside > 0 ? lo - 0.5 + white_length : hi + 0.5 - white_length;
      points.push_back(vertical ? Eigen::Vector2d(edge, s) : Eigen::Vector2d(s, edge));
    }
    EXPECT_GE(points.size(), 5u);
    // Total least squares line through the points.
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& point : points) mean += point;
    mean /= static_cast<double>(points.size());
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (const auto& point : points) scatter += (point - mean) * (point - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(scatter);
    const Eigen::Vector2d normal = solver.eigenvectors().col(0);  // smallest eigenvalue
    lines[e] = Eigen::Vector3d(normal.x(), normal.y(), normal.dot(mean));
  }
  std::array<Eigen::Vector2d, 4> corners;
  for (int c = 0; c < 4; ++c) {
    // Corner c joins edge c - 1 (into it) and edge c (out of it).
    const Eigen::Vector3d& l0 = lines[(c + 3) % 4];
    const Eigen::Vector3d& l1 = lines[c];
    Eigen::Matrix2d a;
    a << l0.x(), l0.y(), l1.x(), l1.y();
    corners[c] = a.colPivHouseholderQr().solve(Eigen::Vector2d(l0.z(), l1.z()));
  }
  return corners;
}

// The rendering itself, measured without libapriltag: border corners within 0.05 px of the
// projection (measured 0.013 px; with plain mipmapped texture filtering it was 0.11 px). Views
// where a cell spans at least 4 px along every scanline, so a window of +-2 px holds one edge.
TEST(RendererTest, RenderedBorderIsWhereItProjects) {
  const CameraIntrinsics k = Intrinsics();
  Renderer& renderer = SharedRenderer();
  RenderScene scene = RoomScene();
  scene.targets.push_back(Target(1, Pose2{0.3, -0.4, 0.35}));
  const RenderTarget& target = scene.targets[0];
  double max_error = 0.0;
  for (double distance : {1.0, 1.5, 2.0}) {
    for (double yaw : {-45.0, -20.0, 0.0, 15.0, 40.0}) {
      for (double height : {kTagHeight, kTagHeight + 0.013, 0.7}) {
        SCOPED_TRACE(testing::Message() << "distance " << distance << " m, yaw " << yaw
                                        << " deg, height " << height << " m");
        const Eigen::Isometry3d X_WC =
            CameraFacingTag(target, distance, yaw * M_PI / 180.0, height, 0.07, 0.0);
        const TagSpec& tag = target.body.tags[0];
        const auto expected = ProjectedCorners(k, X_WC, target, tag);
        const cv::Mat grey = renderer.Render(scene, X_WC);
        // The middle of the quiet zone above the tag: 4.5 cells of s / 8 up from the centre.
        const Eigen::Vector2d quiet =
            Project(k, X_WC.inverse() * target.X_WG * TagPoseInTarget(target.body, tag) *
                           Eigen::Vector3d(0.0, -4.5 * tag.size / 8.0, 0.0));
        const double white = grey.at<uchar>(static_cast<int>(std::lround(quiet.y())),
                                            static_cast<int>(std::lround(quiet.x())));
        const auto measured = MeasureBorderCorners(grey, expected, 2, white);
        for (int c = 0; c < 4; ++c) {
          const double error = (measured[c] - expected[c]).norm();
          EXPECT_LE(error, 0.05) << "corner " << c;
          max_error = std::max(max_error, error);
        }
      }
    }
  }
  std::printf("rendered border corners vs projection: max %.4f px\n", max_error);
}

TEST(RendererTest, EveryFaceAndCylinderTagDecodesWhereProjected) {
  const CameraIntrinsics k = Intrinsics();
  Renderer& renderer = SharedRenderer();
  for (BodyShape shape : {BodyShape::kBox, BodyShape::kCylinder}) {
    for (Face face : {Face::kFront, Face::kBack, Face::kLeft, Face::kRight}) {
      SCOPED_TRACE(testing::Message()
                   << "shape " << static_cast<int>(shape) << " face " << static_cast<int>(face));
      TargetBody body;
      body.shape = shape;
      body.tags.push_back(TagSpec{11 + static_cast<int>(face), face, kTagSize, kTagHeight});
      RenderScene scene = RoomScene();
      scene.targets.push_back(Target(2, Pose2{-0.5, 0.2, 1.1}, body));
      const Eigen::Isometry3d X_WC = CameraFacingTag(scene.targets[0], 2.0, 0.3, kTagHeight);
      const std::vector<Detection> detections =
          SharedDetector().Detect(renderer.Render(scene, X_WC));
      ASSERT_EQ(detections.size(), 1u);
      EXPECT_EQ(detections[0].id, body.tags[0].id);
      const auto expected = ProjectedCorners(k, X_WC, scene.targets[0], body.tags[0]);
      // libapriltag's bound (see DetectedCornersMatchProjectedGroundTruth).
      for (int i = 0; i < 4; ++i) EXPECT_LE((detections[0].corners[i] - expected[i]).norm(), 0.4);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Image conventions, determinism, occlusion, colour

TEST(RendererTest, ImageHasTheIntrinsicsSizeAndIsUpright) {
  Renderer& renderer = SharedRenderer();
  RenderScene scene = RoomScene();
  const Eigen::Isometry3d X_WC = CameraPose(Pose2{-3.0, 0.0, 0.0}, 0.0, 1.0);
  const cv::Mat grey = renderer.Render(scene, X_WC);
  const cv::Mat rgb = renderer.Render(scene, X_WC, /*rgb=*/true);
  EXPECT_EQ(grey.type(), CV_8UC1);
  EXPECT_EQ(rgb.type(), CV_8UC3);
  EXPECT_EQ(grey.size(), cv::Size(640, 480));
  // A level camera 1 m up in a room 2.5 m high: the floor fills the bottom row, the far wall the
  // middle; the ceiling is open, so the top rows of the far view are the sky's clear colour.
  const cv::Vec3b sky = rgb.at<cv::Vec3b>(0, 320);
  const cv::Vec3b floor = rgb.at<cv::Vec3b>(479, 320);
  EXPECT_GT(sky[0], sky[2]);      // bluish: B > R
  EXPECT_GT(floor[2], floor[0]);  // warm floor: R > B
}

TEST(RendererTest, SameSceneGivesTheSameBytesAcrossCallsAndInstances) {
  const RenderScene scene = RoomWithTwoTargets();
  const Eigen::Isometry3d X_WC = CameraPose(Pose2{-2.5, 0.3, -0.1}, 0.05, 0.5);
  Renderer first(Intrinsics());
  const cv::Mat a = first.Render(scene, X_WC);
  RenderScene other = scene;
  other.targets.pop_back();
  first.Render(other, CameraPose(Pose2{2.0, 2.0, 3.0}, 0.0, 0.7), true);  // disturb the state
  const cv::Mat b = first.Render(scene, X_WC);
  Renderer second(Intrinsics());
  const cv::Mat c = second.Render(scene, X_WC);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a, c, cv::NORM_INF), 0.0);
  // Moving a renderer keeps its context and cache.
  Renderer moved = std::move(second);
  EXPECT_EQ(cv::norm(a, moved.Render(scene, X_WC), cv::NORM_INF), 0.0);
}

// Rendering only some regions (a tracking camera's search) gives exactly the full render's
// pixels inside them and 0 elsewhere, for grey and colour, regions that overlap, cross the
// image's border or lie outside it, at seeded random places.
TEST(RendererTest, RegionsHoldTheFullRendersPixelsExactly) {
  const RenderScene scene = RoomWithTwoTargets();
  const Eigen::Isometry3d X_WC = CameraPose(Pose2{-2.5, 0.3, -0.1}, 0.05, 0.5);
  Renderer renderer(Intrinsics());
  std::mt19937 rng(11);
  const int w = Intrinsics().width, h = Intrinsics().height;
  std::uniform_int_distribution<int> x(-80, w), y(-80, h), size(1, 260);
  for (int trial = 0; trial < 12; ++trial) {
    const bool rgb = trial % 2 == 1;
    std::vector<cv::Rect> regions;
    const int n = 1 + trial % 4;
    for (int i = 0; i < n; ++i) regions.emplace_back(x(rng), y(rng), size(rng), size(rng));
    regions.front().x = std::clamp(regions.front().x, 0, w - 20);  // one at least partly inside
    regions.front().y = std::clamp(regions.front().y, 0, h - 20);
    if (trial == 3) regions.push_back(regions.front());       // the same region twice
    if (trial == 5) regions.emplace_back(w + 10, 5, 40, 40);  // off the image
    const cv::Mat full = renderer.Render(scene, X_WC, rgb);
    const cv::Mat part = renderer.RenderRegions(scene, X_WC, regions, rgb);
    ASSERT_EQ(part.type(), full.type());
    ASSERT_EQ(part.size(), full.size());
    cv::Mat inside(h, w, CV_8UC1, cv::Scalar(0));
    for (const cv::Rect& r : regions) inside(r & cv::Rect(0, 0, w, h)).setTo(255);
    cv::Mat expected = cv::Mat::zeros(full.size(), full.type());
    full.copyTo(expected, inside);
    EXPECT_EQ(cv::norm(part, expected, cv::NORM_INF), 0.0) << "trial " << trial;
    EXPECT_GT(cv::countNonZero(inside), 0) << "trial " << trial;
  }
  // The whole image as one region is the full render.
  EXPECT_EQ(cv::norm(renderer.RenderRegions(scene, X_WC, {cv::Rect(0, 0, w, h)}),
                     renderer.Render(scene, X_WC), cv::NORM_INF),
            0.0);
  EXPECT_EQ(cv::countNonZero(renderer.RenderRegions(scene, X_WC, {})), 0);
}

TEST(RendererTest, ObstacleBetweenCameraAndTagHidesIt) {
  const CameraIntrinsics k = Intrinsics();
  Renderer& renderer = SharedRenderer();
  RenderScene scene = RoomScene();
  scene.targets.push_back(Target(0, Pose2{2.0, 0.0, M_PI}));  // blue; faces the camera at -x
  const Eigen::Isometry3d X_WC = CameraPose(Pose2{-1.0, 0.0, 0.0}, 0.0, kTagHeight);
  // A body pixel under the tag (on the front face, 0.4 m up).
  const Eigen::Vector2d body_px = Project(k, X_WC.inverse() * Eigen::Vector3d(1.85, 0.15, 0.4));

  const cv::Mat clear_view = renderer.Render(scene, X_WC, true);
  const std::vector<Detection> seen = SharedDetector().Detect(renderer.Render(scene, X_WC));
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].id, kTagId);

  scene.region.obstacles.push_back(
      MakeObstacle(Polygon{{{0.4, -1.0}, {0.7, -1.0}, {0.7, 1.0}, {0.4, 1.0}}}, 2.0, "obstacle 1"));
  const cv::Mat blocked_view = renderer.Render(scene, X_WC, true);
  EXPECT_TRUE(SharedDetector().Detect(renderer.Render(scene, X_WC)).empty());
  const cv::Point px(static_cast<int>(std::lround(body_px.x())),
                     static_cast<int>(std::lround(body_px.y())));
  const cv::Vec3b body = clear_view.at<cv::Vec3b>(px);
  const cv::Vec3b hidden = blocked_view.at<cv::Vec3b>(px);
  EXPECT_GT(body[0], body[2]);      // the blue body...
  EXPECT_LT(hidden[0], hidden[2]);  // ...replaced by the brown obstacle
}

TEST(RendererTest, GreyIsTheGreyOfTheColourImage) {
  Renderer& renderer = SharedRenderer();
  RenderScene scene = RoomScene();
  scene.targets.push_back(Target(1, Pose2{1.0, 0.5, -2.8}));
  scene.targets.push_back(Target(2, Pose2{1.5, -1.0, 2.5}));
  const Eigen::Isometry3d X_WC = CameraPose(Pose2{-2.0, 0.0, 0.0}, 0.1, 0.8);
  const cv::Mat grey = renderer.Render(scene, X_WC);
  const cv::Mat rgb = renderer.Render(scene, X_WC, true);
  cv::Mat converted;
  cv::cvtColor(rgb, converted, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::norm(grey, converted, cv::NORM_INF), 0.0);
  // And it is a colour image: the channels differ somewhere by a good margin.
  std::vector<cv::Mat> channels;
  cv::split(rgb, channels);
  EXPECT_GT(cv::norm(channels[0], channels[2], cv::NORM_INF), 50.0);
}

TEST(RendererTest, RejectsBadInput) {
  CameraIntrinsics bad = Intrinsics();
  bad.fx = -1.0;
  EXPECT_THROW(Renderer{bad}, InputError);
  Renderer& renderer = SharedRenderer();
  RenderScene scene = RoomScene();
  scene.targets.push_back(Target(1, Pose2{1.0, 0.0, M_PI}));
  const Eigen::Isometry3d X_WC = CameraPose(Pose2{-1.0, 0.0, 0.0}, 0.0, 1.0);
  Eigen::Isometry3d nan_pose = X_WC;
  nan_pose.translation().x() = NAN;
  EXPECT_THROW(renderer.Render(scene, nan_pose), InputError);
  RenderScene unknown_family = scene;
  unknown_family.targets[0].body.family = "tag99h99";
  try {
    renderer.Render(unknown_family, X_WC);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("tag99h99"));
    EXPECT_THAT(e.what(), HasSubstr("tag36h11"));
  }
  RenderScene bad_id = scene;
  bad_id.targets[0].body.tags[0].id = 587;  // tag36h11 has ids 0-586
  EXPECT_THROW(renderer.Render(bad_id, X_WC), InputError);
  // The renderer still works after rejecting input.
  EXPECT_EQ(SharedDetector().Detect(renderer.Render(scene, X_WC)).size(), 1u);
}

// ---------------------------------------------------------------------------------------------
// OSMesa missing

class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    const char* old = std::getenv(name);
    had_ = old != nullptr;
    if (had_) old_ = old;
    setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (had_) {
      setenv(name_, old_.c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }

 private:
  const char* name_;
  bool had_ = false;
  std::string old_;
};

TEST(RendererTest, MissingOsMesaIsAClearInputError) {
  ScopedEnv env("VANTAGE_OSMESA_LIBRARY", "/nonexistent/libOSMesa.so");
  try {
    Renderer renderer(Intrinsics());
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("OSMesa (off-screen OpenGL) is not available"));
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/libOSMesa.so"));
    EXPECT_THAT(e.what(), HasSubstr("libosmesa6"));
    EXPECT_THAT(e.what(), HasSubstr("VANTAGE_OSMESA_LIBRARY"));
  }
}

TEST(RendererTest, ALibraryThatIsNotOsMesaIsAClearInputError) {
  ScopedEnv env("VANTAGE_OSMESA_LIBRARY", "libz.so.1");
  try {
    Renderer renderer(Intrinsics());
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("libz.so.1 is not a usable libOSMesa"));
    EXPECT_THAT(e.what(), HasSubstr("OSMesaCreateContextExt"));
  }
}

TEST(RendererTest, RendersAgainOnceOsMesaIsFound) {
  {
    ScopedEnv env("VANTAGE_OSMESA_LIBRARY", "/nonexistent/libOSMesa.so");
    EXPECT_THROW(Renderer{Intrinsics()}, InputError);
  }
  Renderer renderer(Intrinsics());  // a failed load is not cached
  EXPECT_EQ(renderer.Render(RoomScene(), CameraPose(Pose2{}, 0.0, 1.0)).size(), cv::Size(640, 480));
}

// ---------------------------------------------------------------------------------------------
// Degradations

cv::Mat Flat(int value, int type = CV_8UC1) {
  return cv::Mat(480, 640, type, cv::Scalar::all(value));
}

// A white square on black: vertical and horizontal edges.
cv::Mat Square() {
  cv::Mat image = Flat(20);
  cv::rectangle(image, cv::Rect(200, 140, 240, 200), cv::Scalar(230), cv::FILLED);
  return image;
}

double GradientEnergy(const cv::Mat& image, int dx, int dy) {
  cv::Mat gradient;
  cv::Sobel(image, gradient, CV_64F, dx, dy);
  return cv::sum(gradient.mul(gradient))[0];
}

TEST(DegradeTest, NoDegradationsCopiesTheImage) {
  const cv::Mat image = Square();
  const cv::Mat out = Degrade(image, Degradations{}, Eigen::Vector2d(5.0, 0.0), 1);
  EXPECT_EQ(cv::norm(image, out, cv::NORM_INF), 0.0);
  EXPECT_NE(out.data, image.data);
}

TEST(DegradeTest, NoiseIsSeeded) {
  Degradations d;
  d.noise_sigma = 6.0;
  const cv::Mat image = Square();
  const cv::Mat a = Degrade(image, d, Eigen::Vector2d::Zero(), 42);
  const cv::Mat b = Degrade(image, d, Eigen::Vector2d::Zero(), 42);
  const cv::Mat c = Degrade(image, d, Eigen::Vector2d::Zero(), 43);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.5 * image.total());
}

TEST(DegradeTest, NoiseStandardDeviationIsNoiseSigma) {
  for (double sigma : {2.0, 5.0, 12.0}) {
    for (int type : {CV_8UC1, CV_8UC3}) {
      Degradations d;
      d.noise_sigma = sigma;
      const cv::Mat out = Degrade(Flat(128, type), d, Eigen::Vector2d::Zero(), 7);
      cv::Scalar mean, stddev;
      cv::meanStdDev(out.reshape(1), mean, stddev);
      EXPECT_NEAR(stddev[0], sigma, 0.1 * sigma) << "sigma " << sigma << " type " << type;
      EXPECT_NEAR(mean[0], 128.0, 0.2);
    }
  }
}

TEST(DegradeTest, DefocusLowersGradientEnergy) {
  Degradations d;
  const cv::Mat image = Square();
  double previous = GradientEnergy(image, 1, 0) + GradientEnergy(image, 0, 1);
  for (double sigma : {0.7, 1.5, 3.0}) {
    d.defocus_sigma_px = sigma;
    const cv::Mat out = Degrade(image, d, Eigen::Vector2d::Zero(), 1);
    const double energy = GradientEnergy(out, 1, 0) + GradientEnergy(out, 0, 1);
    EXPECT_LT(energy, 0.8 * previous) << "sigma " << sigma;
    previous = energy;
  }
}

TEST(DegradeTest, MotionBlurAlongXBlursVerticalEdgesOnly) {
  Degradations d;
  d.exposure_time = 0.02;
  const cv::Mat image = Square();
  const cv::Mat out = Degrade(image, d, Eigen::Vector2d(8.0, 0.0), 1);
  // Vertical edges carry the x gradient; horizontal edges the y gradient.
  EXPECT_LT(GradientEnergy(out, 1, 0), 0.3 * GradientEnergy(image, 1, 0));
  EXPECT_GT(GradientEnergy(out, 0, 1), 0.9 * GradientEnergy(image, 0, 1));
  // The blur is the 8 px box it should be: the left edge ramps over 8 px.
  const uchar* row = out.ptr<uchar>(240);
  EXPECT_NEAR(row[195], 20, 1);
  EXPECT_NEAR(row[200], 125, 16);
  EXPECT_NEAR(row[205], 230, 1);
  // With exposure 0 there is no blur whatever the motion.
  d.exposure_time = 0.0;
  EXPECT_EQ(cv::norm(Degrade(image, d, Eigen::Vector2d(8.0, 0.0), 1), image, cv::NORM_INF), 0.0);
}

TEST(DegradeTest, DiagonalMotionBlursBothEdges) {
  Degradations d;
  d.exposure_time = 0.01;
  const cv::Mat image = Square();
  const cv::Mat out = Degrade(image, d, Eigen::Vector2d(5.0, -5.0), 1);
  EXPECT_LT(GradientEnergy(out, 1, 0), 0.5 * GradientEnergy(image, 1, 0));
  EXPECT_LT(GradientEnergy(out, 0, 1), 0.5 * GradientEnergy(image, 0, 1));
}

TEST(DegradeTest, GainScalesIntensities) {
  Degradations d;
  d.gain = 1.5;
  const cv::Mat out = Degrade(Square(), d, Eigen::Vector2d::Zero(), 1);
  EXPECT_EQ(out.at<uchar>(10, 10), 30);     // 20 * 1.5
  EXPECT_EQ(out.at<uchar>(240, 320), 255);  // 230 * 1.5 saturates
  d.gain = 0.5;
  const cv::Mat dark = Degrade(Flat(200, CV_8UC3), d, Eigen::Vector2d::Zero(), 1);
  EXPECT_EQ(dark.type(), CV_8UC3);
  EXPECT_EQ(dark.at<cv::Vec3b>(5, 5), cv::Vec3b(100, 100, 100));
}

TEST(DegradeTest, RejectsBadInput) {
  const cv::Mat image = Square();
  Degradations d;
  d.gain = 0.0;
  EXPECT_THROW(Degrade(image, d, Eigen::Vector2d::Zero(), 1), InputError);
  d = Degradations{};
  d.noise_sigma = -1.0;
  EXPECT_THROW(Degrade(image, d, Eigen::Vector2d::Zero(), 1), InputError);
  d = Degradations{};
  EXPECT_THROW(Degrade(cv::Mat(), d, Eigen::Vector2d::Zero(), 1), InputError);
  EXPECT_THROW(Degrade(cv::Mat(4, 4, CV_32F), d, Eigen::Vector2d::Zero(), 1), InputError);
  EXPECT_THROW(Degrade(image, d, Eigen::Vector2d(NAN, 0.0), 1), InputError);
}

}  // namespace
}  // namespace vantage::sim
