// Sub-pixel corner refinement (vision/corner_refine.h) against the renderer's exact geometry:
// tags rendered at 1-4 m and -60..60 degrees, the refined corners against the projected
// corners, beside libapriltag's own; and the cases where refinement must decline.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include "vantage/core/frames.h"
#include "vantage/core/random.h"
#include "vantage/model/body_frames.h"
#include "vantage/sim/render_scene.h"
#include "vantage/sim/renderer.h"
#include "vantage/sim/visp_tag_renderer.h"
#include "vantage/vision/corner_refine.h"
#include "vantage/vision/detector.h"

namespace vantage::vision {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kTagHeight = 1.2;

struct RenderedTag {
  cv::Mat image;
  std::array<Eigen::Vector2d, 4> corners_px;  // exact projection
};

// A 0.2 m front tag seen by a level camera `distance` m away, `yaw` rad off its normal, aimed a
// little off-centre so the tag does not sit on the image's centre pixel.
RenderedTag Render(double distance, double yaw, sim::Renderer& renderer) {
  sim::RenderScene scene;
  scene.region = MakeBoxRegion(-10.0, -10.0, 10.0, 10.0);
  sim::RenderTarget target;
  target.id = 1;
  target.X_WG = TargetPose(Pose2{0.0, 0.0, 0.37});
  target.body.tags.push_back(TagSpec{5, Face::kFront, 0.2, kTagHeight});
  scene.targets.push_back(target);
  const Eigen::Isometry3d X_WT = target.X_WG * TagPoseInTarget(target.body, target.body.tags[0]);
  const Eigen::Vector3d p_WT = X_WT.translation();
  const Vector2 p_WC = p_WT.head<2>() + distance * UnitVector(0.37 + yaw);
  const double heading = std::atan2(p_WT.y() - p_WC.y(), p_WT.x() - p_WC.x()) + 0.013;
  const Eigen::Isometry3d X_WC =
      CameraPose(Pose2{p_WC.x(), p_WC.y(), heading}, 0.0, kTagHeight + 0.03);
  RenderedTag out;
  out.image = renderer.Render(scene, X_WC);
  const auto corners_T = TagCornersInTag(0.2);
  const CameraIntrinsics& k = renderer.intrinsics();
  for (int c = 0; c < 4; ++c) {
    const Eigen::Vector3d p_C = X_WC.inverse() * X_WT * corners_T[c];
    out.corners_px[c] = {k.fx * p_C.x() / p_C.z() + k.cx, k.fy * p_C.y() / p_C.z() + k.cy};
  }
  return out;
}

TEST(CornerRefineTest, RenderedCornersWithinAFewHundredthsOfAPixel) {
  sim::Renderer renderer{CameraIntrinsics{}};
  DetectorConfig raw_config;
  raw_config.subpixel_corners = false;
  const TagDetector raw(raw_config);
  const TagDetector refined;
  double max_raw = 0.0, max_refined = 0.0, sum_raw = 0.0, sum_refined = 0.0;
  int n = 0, kept = 0;
  for (double distance : {1.0, 2.0, 3.0, 4.0}) {
    for (double yaw_deg : {-60.0, -30.0, 0.0, 10.0, 45.0, 60.0}) {
      SCOPED_TRACE(testing::Message() << distance << " m, " << yaw_deg << " deg");
      const RenderedTag tag = Render(distance, yaw_deg * kDeg, renderer);
      const auto a = raw.Detect(tag.image);
      const auto b = refined.Detect(tag.image);
      ASSERT_EQ(a.size(), 1u);
      ASSERT_EQ(b.size(), 1u);
      // Cells of 1.9 px across the long edges: refinement declines (min_cell_px).
      const bool tiny = std::cos(yaw_deg * kDeg) / distance < 0.13;
      if (tiny) {
        EXPECT_FALSE(b[0].corners_refined);
        for (int c = 0; c < 4; ++c) EXPECT_EQ(b[0].corners_px[c], a[0].corners_px[c]) << c;
        ++kept;
        continue;
      }
      EXPECT_TRUE(b[0].corners_refined);
      for (int c = 0; c < 4; ++c) {
        const double e_raw = (a[0].corners_px[c] - tag.corners_px[c]).norm();
        const double e_refined = (b[0].corners_px[c] - tag.corners_px[c]).norm();
        EXPECT_LT(e_refined, 0.08) << "corner " << c;
        max_raw = std::max(max_raw, e_raw);
        max_refined = std::max(max_refined, e_refined);
        sum_raw += e_raw;
        sum_refined += e_refined;
        ++n;
      }
      // The centre is where the refined diagonals cross.
      const auto& p = tag.corners_px;
      const Eigen::Vector2d d1 = p[2] - p[0], d2 = p[3] - p[1];
      Eigen::Matrix2d m;
      m << d1.x(), -d2.x(), d1.y(), -d2.y();
      const Eigen::Vector2d st = m.inverse() * (p[1] - p[0]);
      EXPECT_LT((b[0].center_px - (p[0] + st(0) * d1)).norm(), 0.08);
    }
  }
  EXPECT_EQ(kept, 2);
  EXPECT_LT(sum_refined / n, 0.03);
  EXPECT_LT(sum_refined, 0.5 * sum_raw);  // at least twice as accurate as libapriltag's
  std::cout << "[ measured ] rendered corners over " << n << " refined: libapriltag max " << max_raw
            << " px, mean " << sum_raw / n << " px; refined max " << max_refined << " px, mean "
            << sum_refined / n << " px\n";
}

TEST(CornerRefineTest, DeclinesTinyTagsAndFlatImages) {
  const cv::Mat flat(100, 100, CV_8UC1, cv::Scalar(128));
  const std::array<Eigen::Vector2d, 4> square = {Eigen::Vector2d(20, 80), Eigen::Vector2d(80, 80),
                                                 Eigen::Vector2d(80, 20), Eigen::Vector2d(20, 20)};
  EXPECT_FALSE(RefineTagCorners(flat, square).has_value());  // no edges at all
  cv::Mat dark = flat.clone();
  const std::array<Eigen::Vector2d, 4> tiny = {Eigen::Vector2d(40, 50), Eigen::Vector2d(50, 50),
                                               Eigen::Vector2d(50, 40), Eigen::Vector2d(40, 40)};
  EXPECT_FALSE(RefineTagCorners(dark, tiny).has_value());  // 10 px: cells of 1.25 px
  EXPECT_FALSE(RefineTagCorners(cv::Mat(), square).has_value());
  EXPECT_FALSE(RefineTagCorners(cv::Mat(100, 100, CV_8UC3), square).has_value());
}

// A dark square on white, anti-aliased by 4x4 supersampling: exact corners are known.
TEST(CornerRefineTest, SupersampledSquareGivesItsCorners) {
  constexpr int kScale = 4;
  cv::Mat big(200 * kScale, 200 * kScale, CV_8UC1, cv::Scalar(230));
  // Corners at (50.3, 149.6), (150.1, 149.6), (150.1, 50.2), (50.3, 50.2) in pixel-centre
  // coordinates: pixel u covers [u - 0.5, u + 0.5].
  const double x0 = 50.3, x1 = 150.1, y0 = 50.2, y1 = 149.6;
  const auto to_big = [](double u) { return static_cast<int>(std::lround((u + 0.5) * kScale)); };
  cv::rectangle(big, cv::Point(to_big(x0), to_big(y0)), cv::Point(to_big(x1) - 1, to_big(y1) - 1),
                cv::Scalar(25), cv::FILLED);
  cv::Mat small;
  cv::resize(big, small, cv::Size(200, 200), 0, 0, cv::INTER_AREA);
  // The supersampled edges sit on the quarter-pixel grid nearest the requested ones.
  const auto snapped = [](double u) {
    return std::lround((u + 0.5) * kScale) / double(kScale) - 0.5;
  };
  const std::array<Eigen::Vector2d, 4> truth = {
      Eigen::Vector2d(snapped(x0), snapped(y1)), Eigen::Vector2d(snapped(x1), snapped(y1)),
      Eigen::Vector2d(snapped(x1), snapped(y0)), Eigen::Vector2d(snapped(x0), snapped(y0))};
  std::array<Eigen::Vector2d, 4> rough = truth;
  const double jitter[4][2] = {{0.4, -0.3}, {-0.35, 0.2}, {0.3, 0.4}, {-0.2, -0.45}};
  for (int c = 0; c < 4; ++c) rough[c] += Eigen::Vector2d(jitter[c][0], jitter[c][1]);
  const auto refined = RefineTagCorners(small, rough);
  ASSERT_TRUE(refined.has_value());
  for (int c = 0; c < 4; ++c) EXPECT_LT(((*refined)[c] - truth[c]).norm(), 0.03) << c;
}

TEST(CornerRefineTest, KeepsCornersThatWouldMoveTooFar) {
  cv::Mat image(200, 200, CV_8UC1, cv::Scalar(230));
  cv::rectangle(image, cv::Point(50, 50), cv::Point(149, 149), cv::Scalar(25), cv::FILLED);
  // Corners 2 px inside the true square: the fit finds the edges 2 px away and declines.
  const std::array<Eigen::Vector2d, 4> off = {Eigen::Vector2d(52, 147), Eigen::Vector2d(147, 147),
                                              Eigen::Vector2d(147, 52), Eigen::Vector2d(52, 52)};
  EXPECT_FALSE(RefineTagCorners(image, off).has_value());
  CornerRefineConfig loose;
  loose.max_shift_px = 4.0;
  loose.min_edge_grey = 0.0;  // its edges lie on pixel boundaries: no evidence of area pixels
  const auto refined = RefineTagCorners(image, off, loose);
  ASSERT_TRUE(refined.has_value());
  EXPECT_LT(((*refined)[0] - Eigen::Vector2d(49.5, 149.5)).norm(), 0.05);
}

// A point-sampled tag (ViSP's vpImageSimulator, no anti-aliasing) has staircase edges whose fit
// was worse than libapriltag's corners: the refinement declines it; the same tag area-integrated
// is refined, to within 0.1 px of the projection.
TEST(CornerRefineTest, DeclinesAliasedEdgesAndRefinesAreaSampledOnes) {
  const CameraIntrinsics k;  // 640 x 480, fx = fy = 600, the principal point at the centre
  const TagDetector detector([] {
    DetectorConfig c;
    c.subpixel_corners = false;
    return c;
  }());
  int declined = 0, refined = 0;
  for (double distance : {1.0, 2.0, 3.0}) {
    for (double yaw : {-0.6, 0.1, 0.5}) {
      Eigen::Isometry3d X_CT = Eigen::Isometry3d::Identity();
      X_CT.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(0.12, Eigen::Vector3d::UnitZ()))
                          .toRotationMatrix();
      X_CT.translation() = Eigen::Vector3d(0.05, -0.03, distance);
      std::array<Eigen::Vector2d, 4> exact;
      const auto corners_T = TagCornersInTag(0.2);
      for (int c = 0; c < 4; ++c) exact[c] = Project(CameraModel{k, {}}, X_CT * corners_T[c]);
      for (const auto sampling : {sim::TagSampling::kPoint, sim::TagSampling::kArea}) {
        const cv::Mat grey = sim::RenderTagVisp(k, "tag36h11", 0, 0.2, X_CT, sampling);
        const auto found = detector.Detect(grey);
        ASSERT_EQ(found.size(), 1u) << distance << " m, yaw " << yaw;
        const auto result = RefineTagCorners(grey, found[0].corners_px);
        if (sampling == sim::TagSampling::kPoint) {
          EXPECT_FALSE(result.has_value()) << distance << " m, yaw " << yaw;
          declined += !result.has_value();
        } else {
          ASSERT_TRUE(result.has_value()) << distance << " m, yaw " << yaw;
          ++refined;
          for (int c = 0; c < 4; ++c) EXPECT_LE(((*result)[c] - exact[c]).norm(), 0.1);
        }
      }
    }
  }
  std::printf("aliased tags declined: %d of 9; area-sampled refined: %d of 9\n", declined, refined);
}

// Views of a point-sampled tag: three found by eval-facing --renderer visp (3 m, 30 and 60
// degrees off, slightly rolled), where an edge close to a pixel row or column, whose fitted line
// sits between two pixel centres, let a staircase through (0.77 px against libapriltag's 0.20);
// then 40 seeded random ones (1-3 m, +-60 degrees of yaw, rolled and pitched by up to 10 degrees).
// Whatever the refinement returns is never worse than libapriltag's corners.
TEST(CornerRefineTest, NeverWorseThanLibapriltagOnAliasedTags) {
  const CameraIntrinsics k;
  const TagDetector detector([] {
    DetectorConfig c;
    c.subpixel_corners = false;
    return c;
  }());
  std::uint64_t rng = 3;
  const auto uniform = [&rng](double lo, double hi) { return lo + (hi - lo) * NextUniform(rng); };
  const auto pose = [](double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& p) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
    X.translation() = p;
    return X;
  };
  std::vector<Eigen::Isometry3d> views = {
      pose(1.044048688, {-0.022803169, -0.999733520, 0.003592206},
           {-0.003209374, 0.064471646, 2.996941765}),
      pose(0.560320010, {0.266469074, 0.962059592, 0.058613764},
           {0.037175234, -0.449398182, 2.955164542}),
      pose(0.537021670, {0.115251060, 0.993330755, 0.003347182},
           {0.016328998, -0.177832881, 2.982848712})};
  for (int view = 0; view < 40; ++view) {
    Eigen::Isometry3d X_CT = Eigen::Isometry3d::Identity();
    X_CT.linear() = (Eigen::AngleAxisd(uniform(-10, 10) * kDeg, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(uniform(-10, 10) * kDeg, Eigen::Vector3d::UnitX()) *
                     Eigen::AngleAxisd(uniform(-60, 60) * kDeg, Eigen::Vector3d::UnitY()))
                        .toRotationMatrix();
    X_CT.translation() = Eigen::Vector3d(uniform(-0.1, 0.1), uniform(-0.1, 0.1), uniform(1, 3));
    views.push_back(X_CT);
  }
  int detected = 0, declined = 0;
  for (size_t view = 0; view < views.size(); ++view) {
    const Eigen::Isometry3d& X_CT = views[view];
    const cv::Mat clean = sim::RenderTagVisp(k, "tag36h11", 0, 0.2, X_CT, sim::TagSampling::kPoint);
    // Sensor noise does not make a staircase graded: the same view with sigma 6 grey levels.
    cv::Mat noise(clean.size(), CV_32F);
    cv::RNG(1000 + view).fill(noise, cv::RNG::NORMAL, 0.0, 6.0);
    cv::Mat noisy;
    clean.convertTo(noisy, CV_32F);
    noisy += noise;
    noisy.convertTo(noisy, CV_8U);  // saturating
    for (const cv::Mat& grey : {clean, noisy}) {
      const auto found = detector.Detect(grey);
      if (found.size() != 1u) continue;
      ++detected;
      const auto corners_T = TagCornersInTag(0.2);
      double plain = 0.0, refined = 0.0;
      const auto result = RefineTagCorners(grey, found[0].corners_px);
      for (int c = 0; c < 4; ++c) {
        const Eigen::Vector2d exact = Project(CameraModel{k, {}}, X_CT * corners_T[c]);
        plain = std::max(plain, (found[0].corners_px[c] - exact).norm());
        if (result) refined = std::max(refined, ((*result)[c] - exact).norm());
      }
      declined += !result;
      if (result) {
        EXPECT_LE(refined, plain) << "view " << view << ": " << X_CT.translation().z() << " m";
      }
    }
  }
  EXPECT_GE(detected, 80);
  EXPECT_EQ(declined, detected);  // in fact every one is judged aliased
}

}  // namespace
}  // namespace vantage::vision
