// Tests of the planar tag pose (vision/pose.cc): exact recovery from noise-free corners (with and
// without distortion), both IPPE solutions, the head-on ambiguity under seeded corner noise, and
// the twelve poses of the real ViSP photograph against ViSP's reference values.

#include "vantage/vision/pose.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include "support/input_error.h"

#include "vantage/core/camera.h"
#include "vantage/core/error.h"
#include "vantage/vision/detector.h"

namespace vantage::vision {
namespace {

using ::testing::HasSubstr;

const std::string kDataDir = VANTAGE_TEST_DATA_DIR "/visp-apriltag";

constexpr double kDeg = M_PI / 180.0;

// The rotation error: the angle (rad) of R_a^T R_b.
double RotationError(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return Eigen::AngleAxisd(R_a.transpose() * R_b).angle();
}

using vantage::test::InputErrorOf;

CameraModel Pinhole() { return CameraModel{CameraIntrinsics{}, {}}; }  // 640x480, f 600

// A tag at p_CT (m) facing the camera, then turned by `yaw` about its own vertical y axis and
// `pitch` about its x axis (rad). With yaw = pitch = 0 its z axis (into the tag) is C's z.
Eigen::Isometry3d FacingPose(const Eigen::Vector3d& p_CT, double yaw, double pitch,
                             double roll = 0) {
  Eigen::Isometry3d X_CT = Eigen::Isometry3d::Identity();
  X_CT.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()) *
                   Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()))
                      .toRotationMatrix();
  X_CT.translation() = p_CT;
  return X_CT;
}

// The tag's yaw seen from the camera: the angle of its z axis (into the tag) in C's x-z plane.
double Yaw(const Eigen::Isometry3d& X_CT) {
  const Eigen::Vector3d z = X_CT.linear().col(2);
  return std::atan2(z.x(), z.z());
}

std::array<Eigen::Vector2d, 4> ProjectCorners(const CameraModel& camera,
                                              const Eigen::Isometry3d& X_CT, double tag_size) {
  std::array<Eigen::Vector2d, 4> corners_px;
  const auto corners_T = TagCornersInTag(tag_size);
  for (int c = 0; c < 4; ++c) corners_px[c] = Project(camera, X_CT * corners_T[c]);
  return corners_px;
}

TEST(PoseTest, TagCornersFollowLibapriltagAndIppeSquare) {
  const auto corners = TagCornersInTag(0.2);
  EXPECT_EQ(corners[0], Eigen::Vector3d(-0.1, 0.1, 0.0));
  EXPECT_EQ(corners[1], Eigen::Vector3d(0.1, 0.1, 0.0));
  EXPECT_EQ(corners[2], Eigen::Vector3d(0.1, -0.1, 0.0));
  EXPECT_EQ(corners[3], Eigen::Vector3d(-0.1, -0.1, 0.0));
}

TEST(PoseTest, UprightTagProjectsCounterClockwiseFromBottomLeft) {
  // The order TagDetection documents: bottom-left, bottom-right, top-right, top-left.
  const auto c = ProjectCorners(Pinhole(), FacingPose({0.0, 0.0, 2.0}, 0.0, 0.0), 0.2);
  EXPECT_LT(c[0].x(), c[1].x());
  EXPECT_GT(c[0].y(), c[3].y());
  EXPECT_NEAR(c[1].x(), c[2].x(), 1e-9);
  EXPECT_NEAR(c[2].y(), c[3].y(), 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Noise-free corners

struct Case {
  Eigen::Vector3d p_CT;  // m
  double yaw_deg, pitch_deg, roll_deg;
};

std::vector<Case> Cases() {
  std::vector<Case> cases;
  for (double distance : {0.5, 1.0, 2.0, 4.0}) {
    for (double yaw : {-60.0, -40.0, -15.0, 0.0, 5.0, 25.0, 50.0}) {
      cases.push_back({{0.0, 0.0, distance}, yaw, 0.0, 0.0});
      cases.push_back({{0.15 * distance, -0.1 * distance, distance}, yaw, 10.0, 5.0});
    }
  }
  cases.push_back({{0.3, 0.2, 1.5}, 0.0, -35.0, 90.0});
  cases.push_back({{-0.4, 0.25, 2.5}, 70.0, 20.0, -170.0});
  return cases;
}

void ExpectExactRecovery(const CameraModel& camera, const char* name) {
  constexpr double kTagSize = 0.2;
  double max_translation = 0.0, max_rotation = 0.0;
  for (const Case& c : Cases()) {
    SCOPED_TRACE(testing::Message()
                 << name << ": p_CT " << c.p_CT.transpose() << ", yaw " << c.yaw_deg << ", pitch "
                 << c.pitch_deg << ", roll " << c.roll_deg);
    const Eigen::Isometry3d X_CT =
        FacingPose(c.p_CT, c.yaw_deg * kDeg, c.pitch_deg * kDeg, c.roll_deg * kDeg);
    const auto poses = EstimateTagPoses(ProjectCorners(camera, X_CT, kTagSize), kTagSize, camera);
    ASSERT_EQ(poses.size(), 2u);
    EXPECT_LE(poses[0].reprojection_error_px, poses[1].reprojection_error_px);
    EXPECT_LT(poses[0].reprojection_error_px, 1e-6);
    // The true pose is the best one; the other is its mirror about the line of sight.
    const double translation = (poses[0].X_CT.translation() - X_CT.translation()).norm();
    const double rotation = RotationError(poses[0].X_CT.linear(), X_CT.linear());
    EXPECT_LT(translation, 1e-6);
    EXPECT_LT(rotation, 1e-6);
    max_translation = std::max(max_translation, translation);
    max_rotation = std::max(max_rotation, rotation);
    for (const TagPose& pose : poses) {
      EXPECT_GT(pose.X_CT.translation().z(), 0.0);
      EXPECT_LT((pose.X_CT.linear().transpose() * pose.X_CT.linear() - Eigen::Matrix3d::Identity())
                    .norm(),
                1e-12);
    }
  }
  std::cout << "[ measured ] " << name << ": noise-free recovery, max translation error "
            << max_translation << " m, max rotation error " << max_rotation << " rad\n";
}

TEST(PoseTest, NoiseFreeCornersGiveTheExactPose) { ExpectExactRecovery(Pinhole(), "pinhole"); }

TEST(PoseTest, NoiseFreeCornersGiveTheExactPoseThroughDistortion) {
  CameraModel plumb_bob{CameraIntrinsics{800, 600, 610.0, 605.0, 402.3, 297.8},
                        {-0.28, 0.09, 0.0012, -0.0007, -0.012}};
  ExpectExactRecovery(plumb_bob, "plumb_bob distortion");
  CameraModel rational{CameraIntrinsics{}, {0.1, -0.05, 0.0005, 0.0003, 0.002, 0.3, -0.04, 0.01}};
  ExpectExactRecovery(rational, "rational distortion");
  // A fisheye lens (equidistant, as Kalibr and ViSP's Kannala-Brandt model write it): corners
  // far off-axis are moved by tens of pixels, and the pose must still be exact.
  CameraModel fisheye{CameraIntrinsics{1280, 800, 286.18, 286.4, 642.5, 401.8},
                      {-0.00897, 0.04536, -0.04199, 0.00826},
                      DistortionModel::kEquidistant};
  ExpectExactRecovery(fisheye, "equidistant distortion");
}

TEST(PoseTest, ReprojectionErrorIsTheRmsCornerDistance) {
  const CameraModel camera = Pinhole();
  const Eigen::Isometry3d X_CT = FacingPose({0.1, 0.05, 1.5}, 30 * kDeg, 10 * kDeg);
  auto corners = ProjectCorners(camera, X_CT, 0.2);
  const auto exact = EstimateTagPoses(corners, 0.2, camera);
  // Shifting every corner by the same 1 px is explained almost exactly by a small translation.
  for (auto& c : corners) c += Eigen::Vector2d(0.6, 0.8);
  const auto shifted = EstimateTagPoses(corners, 0.2, camera);
  EXPECT_LT(shifted[0].reprojection_error_px, 0.01);
  // Moving one corner by 2 px cannot be explained: the error is between 2/4 and 2/2 px RMS.
  corners = ProjectCorners(camera, X_CT, 0.2);
  corners[2] += Eigen::Vector2d(2.0, 0.0);
  const auto moved = EstimateTagPoses(corners, 0.2, camera);
  EXPECT_GT(moved[0].reprojection_error_px, 0.25);
  EXPECT_LT(moved[0].reprojection_error_px, 1.0);
  EXPECT_LT(exact[0].reprojection_error_px, 1e-9);
}

TEST(PoseTest, DetectionOverloadUsesTheCorners) {
  const CameraModel camera = Pinhole();
  const Eigen::Isometry3d X_CT = FacingPose({-0.2, 0.1, 2.0}, -20 * kDeg, 5 * kDeg);
  TagDetection detection;
  detection.id = 4;
  detection.corners_px = ProjectCorners(camera, X_CT, 0.15);
  const auto from_detection = EstimateTagPoses(detection, 0.15, camera);
  const auto from_corners = EstimateTagPoses(detection.corners_px, 0.15, camera);
  ASSERT_EQ(from_detection.size(), from_corners.size());
  for (std::size_t i = 0; i < from_corners.size(); ++i) {
    EXPECT_TRUE(from_detection[i].X_CT.isApprox(from_corners[i].X_CT, 0.0));
  }
}

// ---------------------------------------------------------------------------------------------
// Noise: the head-on ambiguity

struct NoiseStats {
  double yaw_rms_deg = 0.0;          // best solution's yaw error, RMS
  double true_first_fraction = 0.0;  // how often the best solution is the closer to the truth
  double mean_split_deg = 0.0;       // mean |yaw difference| between the two solutions
  double closer_yaw_rms_deg = 0.0;   // yaw error of whichever solution is closer, RMS
};

NoiseStats NoisyYaw(double distance, double yaw, double sigma_px, int trials, unsigned seed) {
  const CameraModel camera = Pinhole();
  constexpr double kTagSize = 0.2;
  const Eigen::Isometry3d X_CT = FacingPose({0.0, 0.0, distance}, yaw, 0.0);
  const auto exact = ProjectCorners(camera, X_CT, kTagSize);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_px);
  NoiseStats stats;
  double sum_sq = 0.0, closer_sum_sq = 0.0;
  int true_first = 0;
  for (int t = 0; t < trials; ++t) {
    auto corners = exact;
    for (auto& c : corners) c += Eigen::Vector2d{noise(rng), noise(rng)};
    const auto poses = EstimateTagPoses(corners, kTagSize, camera);
    const double e0 = RotationError(poses[0].X_CT.linear(), X_CT.linear());
    const double e1 = RotationError(poses[1].X_CT.linear(), X_CT.linear());
    if (e0 <= e1) ++true_first;
    const double yaw_error = Yaw(poses[0].X_CT) - yaw;
    sum_sq += yaw_error * yaw_error;
    const double closer = Yaw(poses[e0 <= e1 ? 0 : 1].X_CT) - yaw;
    closer_sum_sq += closer * closer;
    stats.mean_split_deg += std::abs(Yaw(poses[0].X_CT) - Yaw(poses[1].X_CT)) / kDeg / trials;
  }
  stats.yaw_rms_deg = std::sqrt(sum_sq / trials) / kDeg;
  stats.closer_yaw_rms_deg = std::sqrt(closer_sum_sq / trials) / kDeg;
  stats.true_first_fraction = static_cast<double>(true_first) / trials;
  return stats;
}

TEST(PoseTest, HeadOnAmbiguityUnderSeededNoise) {
  // A 0.2 m tag at 2 m through f = 600 px is 60 px wide. Corner noise sigma (px, per axis), 2000
  // trials each, seed 42. Bounds are the measured values (in the comments) plus margin.
  constexpr int kTrials = 2000;
  struct Expectation {
    double sigma_px;
    double yaw_deg;
    double max_yaw_rms_deg;  // bound on the best solution's yaw RMS
    double min_true_first;   // bound on how often the best solution is the closer one
  };
  const Expectation expectations[] = {
      {0.2, 0.0, 5.5, 0.5},     // 4.34 deg, 76 %: the solutions split by 7.5 deg, either wins
      {0.2, 15.0, 1.5, 0.99},   // 1.01 deg, 100 %
      {0.2, 30.0, 0.75, 0.99},  // 0.50 deg, 100 %
      {0.2, 45.0, 0.5, 0.99},   // 0.33 deg, 100 %
      {0.5, 0.0, 8.5, 0.5},     // 6.86 deg, 76 %
      {0.5, 15.0, 10.0, 0.9},   // 7.77 deg, 94 %: the mirror (30 deg away) wins 6 % of the time
      {0.5, 30.0, 3.0, 0.99},   // 2.28 deg, 99.9 %
      {0.5, 45.0, 1.2, 0.99},   // 0.82 deg, 100 %
  };
  for (const Expectation& e : expectations) {
    SCOPED_TRACE(testing::Message() << "yaw " << e.yaw_deg << " deg, sigma " << e.sigma_px);
    const NoiseStats s = NoisyYaw(2.0, e.yaw_deg * kDeg, e.sigma_px, kTrials, 42);
    std::cout << "[ measured ] 2 m, yaw " << e.yaw_deg << " deg, sigma " << e.sigma_px
              << " px: best-solution yaw RMS " << s.yaw_rms_deg << " deg, closer-solution RMS "
              << s.closer_yaw_rms_deg << " deg, best is closer " << 100 * s.true_first_fraction
              << " %, mean split " << s.mean_split_deg << " deg\n";
    EXPECT_LT(s.yaw_rms_deg, e.max_yaw_rms_deg);
    EXPECT_GE(s.true_first_fraction, e.min_true_first);
    EXPECT_LE(s.closer_yaw_rms_deg, s.yaw_rms_deg);
    if (e.yaw_deg == 0.0) {
      // Head-on the wrong solution wins often, and the two are degrees apart.
      EXPECT_LT(s.true_first_fraction, 0.9);
      EXPECT_GT(s.mean_split_deg, 3.0);
    } else {
      // Otherwise the second solution is the mirror about the line of sight: yaw -> -yaw.
      EXPECT_NEAR(s.mean_split_deg, 2.0 * e.yaw_deg, 0.5);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Errors

TEST(PoseTest, ErrorsNameTheInput) {
  const CameraModel camera = Pinhole();
  const auto corners = ProjectCorners(camera, FacingPose({0.0, 0.0, 2.0}, 0.3, 0.0), 0.2);
  EXPECT_THAT(InputErrorOf([&] { EstimateTagPoses(corners, 0.0, camera); }),
              HasSubstr("tag size is 0 m"));
  EXPECT_THAT(InputErrorOf([&] { EstimateTagPoses(corners, NAN, camera); }),
              HasSubstr("tag size is nan m"));
  auto bad = corners;
  bad[2].y() = INFINITY;
  EXPECT_THAT(InputErrorOf([&] { EstimateTagPoses(bad, 0.2, camera); }),
              HasSubstr("tag corner 2 is"));
  bad = corners;
  std::swap(bad[1], bad[2]);  // a bow tie
  EXPECT_THAT(InputErrorOf([&] { EstimateTagPoses(bad, 0.2, camera); }),
              HasSubstr("do not form a convex quadrilateral"));
  bad = corners;
  bad[1] = bad[0];
  EXPECT_THAT(InputErrorOf([&] { EstimateTagPoses(bad, 0.2, camera); }), HasSubstr("convex"));
  CameraModel three{CameraIntrinsics{}, {0.1, 0.0, 0.0}};
  EXPECT_THAT(InputErrorOf([&] { EstimateTagPoses(corners, 0.2, three); }),
              HasSubstr("camera has 3 distortion coefficients"));
  CameraModel no_focal{CameraIntrinsics{}, {}};
  no_focal.intrinsics.fx = 0.0;
  EXPECT_THAT(InputErrorOf([&] { EstimateTagPoses(corners, 0.2, no_focal); }),
              HasSubstr("camera fx is 0"));
}

// ---------------------------------------------------------------------------------------------
// The real photograph against ViSP's reference poses

// ViSP's reference: per tag, cMo as tx ty tz (m) and a theta-u vector (rad), in ViSP's default
// tag frame, which is libapriltag's turned by pi about x (z out of the tag).
std::map<int, Eigen::Isometry3d> ReadReferencePoses(const std::string& path) {
  std::ifstream in(path);
  std::map<int, Eigen::Isometry3d> poses;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("36h11_id:_", 0) != 0) continue;
    const int id = std::stoi(line.substr(10));
    Eigen::Vector3d t, tu;
    in >> t.x() >> t.y() >> t.z() >> tu.x() >> tu.y() >> tu.z();
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(tu.norm(), tu.normalized()).toRotationMatrix();
    X.translation() = t;
    poses[id] = X;
  }
  return poses;
}

Eigen::Vector3d ThetaU(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

TEST(PoseTest, RealPhotoPosesMatchViSPsReference) {
  const std::string image_path = kDataDir + "/AprilTag.png";
  const std::string poses_path = kDataDir + "/ground_truth_pose.txt";
  ASSERT_TRUE(std::ifstream(image_path).good()) << "missing " << image_path;
  ASSERT_TRUE(std::ifstream(poses_path).good()) << "missing " << poses_path;
  const auto reference = ReadReferencePoses(poses_path);
  ASSERT_EQ(reference.size(), 12u);
  // The README's camera (no distortion) and tag size.
  const CameraModel camera{
      CameraIntrinsics{640, 480, 615.1674805, 615.1675415, 312.1889954, 243.4373779}, {}};
  constexpr double kTagSize = 0.053;
  const Eigen::Matrix3d R_TV = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();

  const cv::Mat image = cv::imread(image_path, cv::IMREAD_UNCHANGED);
  // libapriltag's corners (what ViSP's reference poses come from) must reproduce ViSP's poses
  // to its regression tolerance; vantage's sub-pixel corners are a different, line-fitted
  // estimate, so they are held to twice it and the difference is reported.
  for (const bool subpixel : {false, true}) {
    SCOPED_TRACE(subpixel ? "sub-pixel corners" : "libapriltag corners");
    DetectorConfig config;
    config.subpixel_corners = subpixel;
    const double tolerance = subpixel ? 0.01 : 0.005;
    const auto detections = TagDetector(config).Detect(image);
    ASSERT_EQ(detections.size(), 12u);
    double sum_translation = 0.0, sum_rotation = 0.0, max_component = 0.0, max_error_px = 0.0;
    double sum_error_px = 0.0;
    for (const TagDetection& d : detections) {
      SCOPED_TRACE(testing::Message() << "tag " << d.id);
      ASSERT_EQ(reference.count(d.id), 1u);
      const auto poses = EstimateTagPoses(d, kTagSize, camera);
      ASSERT_EQ(poses.size(), 2u);
      max_error_px = std::max(max_error_px, poses[0].reprojection_error_px);
      sum_error_px += poses[0].reprojection_error_px;
      // ViSP's tag frame V: X_CV = X_CT * X_TV.
      const Eigen::Matrix3d R_CV = poses[0].X_CT.linear() * R_TV;
      const Eigen::Vector3d p_CV = poses[0].X_CT.translation();
      const Eigen::Isometry3d& X_CV_ref = reference.at(d.id);
      const Eigen::Vector3d dt = p_CV - X_CV_ref.translation();
      const Eigen::Vector3d dtu = ThetaU(R_CV) - ThetaU(X_CV_ref.linear());
      // ViSP's own regression tolerance (the data's README): 0.005 per component.
      for (int i = 0; i < 3; ++i) {
        EXPECT_LT(std::abs(dt[i]), tolerance) << "t"
                                              << "xyz"[i];
        EXPECT_LT(std::abs(dtu[i]), tolerance) << "tu"
                                               << "xyz"[i];
      }
      max_component =
          std::max({max_component, dt.cwiseAbs().maxCoeff(), dtu.cwiseAbs().maxCoeff()});
      sum_translation += dt.norm();
      sum_rotation += RotationError(R_CV, X_CV_ref.linear());
      // The second solution is far off on these oblique views, and explains the corners worse.
      EXPECT_GT(RotationError(poses[1].X_CT.linear() * R_TV, X_CV_ref.linear()), 1.0);
      EXPECT_GT(poses[1].reprojection_error_px, 2.0 * poses[0].reprojection_error_px);
    }
    std::cout << "[ measured ] real photo vs ViSP, " << (subpixel ? "sub-pixel" : "libapriltag")
              << " corners: mean translation error " << sum_translation / detections.size()
              << " m, mean rotation error " << sum_rotation / detections.size()
              << " rad, max component " << max_component
              << ", best-solution reprojection error mean " << sum_error_px / detections.size()
              << " px, max " << max_error_px << " px\n";
  }
}

}  // namespace
}  // namespace vantage::vision
