// ViSP's vpImageSimulator as vantage's second renderer: its tag images put the black border
// where the pinhole projection of the exact pose puts it, in both sampling modes.

#include "vantage/sim/visp_tag_renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "vantage/core/error.h"
#include "vantage/core/frames.h"

namespace vantage::sim {
namespace {

constexpr double kTagSize = 0.2;

// The default camera: 640 x 480, fx = fy = 600, the principal point at the image centre.
CameraIntrinsics Intrinsics() { return CameraIntrinsics{}; }

// The tag at `distance` (m) along a ray `off_x`, `off_y` (m per m) off the optical axis, turned
// by `yaw` about its vertical and `roll` about its normal (rad).
Eigen::Isometry3d TagPose(double distance, double yaw, double roll, double off_x, double off_y) {
  Eigen::Isometry3d X_CT = Eigen::Isometry3d::Identity();
  X_CT.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()))
                      .toRotationMatrix();
  X_CT.translation() = distance * Eigen::Vector3d(off_x, off_y, 1.0).normalized();
  return X_CT;
}

std::array<Eigen::Vector2d, 4> Projected(const CameraIntrinsics& k, const Eigen::Isometry3d& X_CT) {
  std::array<Eigen::Vector2d, 4> out;
  const auto corners = TagCornersInTag(kTagSize);
  for (int c = 0; c < 4; ++c) out[c] = Project(CameraModel{k, {}}, X_CT * corners[c]);
  return out;
}

// The border's corners measured in the image without a detector: along each scanline crossing
// an edge, the edge sits where the normalised intensities over a window sum to the white length
// (exact for area-integrated pixels; for point samples each scanline is rounded to a whole
// pixel and the line fit averages that out). Total least squares lines, intersected.
std::array<Eigen::Vector2d, 4> MeasureCorners(const cv::Mat& grey,
                                              const std::array<Eigen::Vector2d, 4>& expected,
                                              const VispTagLook& look) {
  const int window = 2;
  const Eigen::Vector2d centre = 0.25 * (expected[0] + expected[1] + expected[2] + expected[3]);
  std::array<Eigen::Vector3d, 4> lines;
  for (int e = 0; e < 4; ++e) {
    const Eigen::Vector2d p = expected[e], d = expected[(e + 1) % 4] - p;
    const bool vertical = std::abs(d.y()) > std::abs(d.x());
    const double a = vertical ? p.y() : p.x(), da = vertical ? d.y() : d.x();
    const double s_lo = std::min(a + 0.2 * da, a + 0.8 * da);
    const double s_hi = std::max(a + 0.2 * da, a + 0.8 * da);
    std::vector<Eigen::Vector2d> points;
    for (int s = static_cast<int>(std::ceil(s_lo)); s <= static_cast<int>(std::floor(s_hi)); ++s) {
      const Eigen::Vector2d crossing = p + ((s - a) / da) * d;
      const double r = vertical ? crossing.x() : crossing.y();
      const double inside = vertical ? centre.x() - crossing.x() : centre.y() - crossing.y();
      const int lo = static_cast<int>(std::floor(r)) - window + 1;
      const int hi = static_cast<int>(std::floor(r)) + window;
      double white_length = 0.0;
      for (int i = lo; i <= hi; ++i) {
        const double g = vertical ? grey.at<uchar>(s, i) : grey.at<uchar>(i, s);
        white_length += (g - look.black) / (look.white - look.black);
      }
      const double edge = inside > 0 ? lo - 0.5 + white_length : hi + 0.5 - white_length;
      points.push_back(vertical ? Eigen::Vector2d(edge, s) : Eigen::Vector2d(s, edge));
    }
    EXPECT_GE(points.size(), 10u);
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& q : points) mean += q;
    mean /= static_cast<double>(points.size());
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (const auto& q : points) scatter += (q - mean) * (q - mean).transpose();
    const Eigen::Vector2d normal =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(scatter).eigenvectors().col(0);
    lines[e] = Eigen::Vector3d(normal.x(), normal.y(), normal.dot(mean));
  }
  std::array<Eigen::Vector2d, 4> corners;
  for (int c = 0; c < 4; ++c) {
    const Eigen::Vector3d& l0 = lines[(c + 3) % 4];
    const Eigen::Vector3d& l1 = lines[c];
    Eigen::Matrix2d m;
    m << l0.x(), l0.y(), l1.x(), l1.y();
    corners[c] = m.colPivHouseholderQr().solve(Eigen::Vector2d(l0.z(), l1.z()));
  }
  return corners;
}

// Views with cells of at least 4 px across every scanline, so a +-2 px window holds one edge.
double MaxCornerError(TagSampling sampling, int area_samples = 8) {
  const CameraIntrinsics k = Intrinsics();
  VispTagLook look;
  look.area_samples = area_samples;
  double max_error = 0.0;
  for (double distance : {1.0, 1.5, 2.0}) {
    for (double yaw_deg : {-40.0, -15.0, 0.0, 20.0, 45.0}) {
      for (double roll_deg : {7.0, 23.0}) {
        SCOPED_TRACE(testing::Message()
                     << distance << " m, yaw " << yaw_deg << ", roll " << roll_deg);
        const Eigen::Isometry3d X_CT =
            TagPose(distance, yaw_deg * M_PI / 180, roll_deg * M_PI / 180, 0.08, -0.05);
        const cv::Mat grey = RenderTagVisp(k, "tag36h11", 3, kTagSize, X_CT, sampling, look);
        const auto expected = Projected(k, X_CT);
        const auto measured = MeasureCorners(grey, expected, look);
        for (int c = 0; c < 4; ++c)
          max_error = std::max(max_error, (measured[c] - expected[c]).norm());
      }
    }
  }
  return max_error;
}

// Area-integrated: n x n samples quantise each pixel's coverage to 1/n^2, and an edge nearly
// along a pixel axis to steps of 1/n of a pixel that it does not average away: at 4 samples a
// side within 0.06 px of the projection (measured 0.048 px), at 8 (the default) within 0.015
// (measured 0.009), at 1 (point samples) it is the 0.285 px below. A half-pixel error in the
// principal point of the n-times image would show as 0.375 px at 4.
TEST(VispTagRendererTest, AreaSampledBorderIsWhereItProjects) {
  const double error4 = MaxCornerError(TagSampling::kArea, 4);
  const double error8 = MaxCornerError(TagSampling::kArea, 8);
  std::printf("ViSP area-sampled border corners vs projection: max %.4f px (4x4), %.4f (8x8)\n",
              error4, error8);
  EXPECT_LE(error4, 0.06);
  EXPECT_LE(error8, 0.015);
  EXPECT_NEAR(MaxCornerError(TagSampling::kArea, 1), MaxCornerError(TagSampling::kPoint), 1e-12);
}

// Point-sampled: each scanline's edge is whole pixels, so only the fit over the edge's
// scanlines brings the corner near the projection: within 0.35 px (measured 0.285 px, on edges
// within a few degrees of a pixel axis, whose staircase has too few steps to average).
TEST(VispTagRendererTest, PointSampledBorderIsWhereItProjects) {
  const double error = MaxCornerError(TagSampling::kPoint);
  std::printf("ViSP point-sampled border corners vs projection: max %.4f px\n", error);
  EXPECT_LE(error, 0.35);
}

TEST(VispTagRendererTest, PointSamplesAreTheTagsGreyLevelsOnly) {
  const VispTagLook look;
  const cv::Mat grey = RenderTagVisp(Intrinsics(), "tag25h9", 1, kTagSize,
                                     TagPose(1.0, 0.3, 0.1, 0.0, 0.0), TagSampling::kPoint, look);
  for (int v = 0; v < grey.rows; ++v) {
    for (int u = 0; u < grey.cols; ++u) {
      const int g = grey.at<uchar>(v, u);
      ASSERT_TRUE(g == look.black || g == look.white || g == look.background) << u << ", " << v;
    }
  }
}

TEST(VispTagRendererTest, TagSeenFromBehindLeavesTheBackground) {
  const VispTagLook look;
  const cv::Mat grey = RenderTagVisp(Intrinsics(), "tag36h11", 0, kTagSize,
                                     TagPose(1.0, M_PI, 0.0, 0.0, 0.0), TagSampling::kArea, look);
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(grey, &lo, &hi);
  EXPECT_EQ(lo, look.background);
  EXPECT_EQ(hi, look.background);
}

TEST(VispTagRendererTest, RejectsBadInput) {
  const Eigen::Isometry3d X_CT = TagPose(1.0, 0.0, 0.0, 0.0, 0.0);
  const CameraIntrinsics k = Intrinsics();
  EXPECT_THROW(RenderTagVisp(k, "tag99h1", 0, kTagSize, X_CT, TagSampling::kPoint), InputError);
  EXPECT_THROW(RenderTagVisp(k, "tag36h11", 100000, kTagSize, X_CT, TagSampling::kPoint),
               InputError);
  EXPECT_THROW(RenderTagVisp(k, "tag36h11", 0, 0.0, X_CT, TagSampling::kPoint), InputError);
  Eigen::Isometry3d bad = X_CT;
  bad.translation().x() = NAN;
  EXPECT_THROW(RenderTagVisp(k, "tag36h11", 0, kTagSize, bad, TagSampling::kPoint), InputError);
  VispTagLook look;
  look.white = look.black;
  EXPECT_THROW(RenderTagVisp(k, "tag36h11", 0, kTagSize, X_CT, TagSampling::kPoint, look),
               InputError);
  for (int n : {0, 17}) {
    look = VispTagLook{};
    look.area_samples = n;
    EXPECT_THROW(RenderTagVisp(k, "tag36h11", 0, kTagSize, X_CT, TagSampling::kArea, look),
                 InputError)
        << n;
  }
  CameraIntrinsics zero = k;
  zero.fx = 0.0;
  EXPECT_THROW(RenderTagVisp(zero, "tag36h11", 0, kTagSize, X_CT, TagSampling::kPoint), InputError);
}

}  // namespace
}  // namespace vantage::sim
