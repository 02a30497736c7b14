#include "vantage/vision/pose.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "vantage/core/error.h"

namespace vantage::vision {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// IPPE assumes a convex quadrilateral (the image of a square); a self-intersecting or degenerate
// one means the corners were not matched to each other, and OpenCV would still return a pose.
bool IsConvexQuad(const std::array<Eigen::Vector2d, 4>& q) {
  int positive = 0, negative = 0;
  for (int i = 0; i < 4; ++i) {
    const double turn = Cross(q[(i + 1) % 4] - q[i], q[(i + 2) % 4] - q[(i + 1) % 4]);
    if (turn > 0.0) ++positive;
    if (turn < 0.0) ++negative;
  }
  return positive == 4 || negative == 4;
}

Eigen::Isometry3d ToIsometry(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat R_cv;
  cv::Rodrigues(rvec, R_cv);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  cv::cv2eigen(R_cv, R);
  cv::cv2eigen(tvec, t);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = t;
  return X;
}

}  // namespace

std::vector<TagPose> EstimateTagPoses(const std::array<Eigen::Vector2d, 4>& corners_px,
                                      double tag_size, const CameraModel& camera) {
  VANTAGE_THROW_UNLESS(std::isfinite(tag_size) && tag_size > 0.0,
                       "tag size is " << tag_size << " m");
  for (int c = 0; c < 4; ++c) {
    VANTAGE_THROW_UNLESS(corners_px[c].allFinite(), "tag corner " << c << " is ("
                                                                  << corners_px[c].x() << ", "
                                                                  << corners_px[c].y() << ") px");
  }
  VANTAGE_THROW_UNLESS(
      IsConvexQuad(corners_px),
      "tag corners (" << corners_px[0].transpose() << "), (" << corners_px[1].transpose() << "), ("
                      << corners_px[2].transpose() << "), (" << corners_px[3].transpose()
                      << ") px do not form a convex quadrilateral");
  ValidateCameraModel(camera, "camera");

  // libapriltag's corner order in its tag frame is exactly the object-point order that
  // SOLVEPNP_IPPE_SQUARE requires (TagCornersInTag), so corners pass through unpermuted.
  const std::array<Eigen::Vector3d, 4> corners_T = TagCornersInTag(tag_size);
  std::vector<cv::Point3d> object(4);
  for (int c = 0; c < 4; ++c) object[c] = {corners_T[c].x(), corners_T[c].y(), corners_T[c].z()};
  const CameraIntrinsics& k = camera.intrinsics;
  const cv::Matx33d K(k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0);

  // solvePnPGeneric would undistort the corners itself, but only with undistortPoints' default
  // of 5 fixed-point iterations; Undistort runs them to convergence, so noise-free corners give
  // the exact pose, and it knows the fisheye model too.
  const std::vector<Eigen::Vector2d> ideal_px =
      Undistort(camera, {corners_px.begin(), corners_px.end()});
  std::vector<cv::Point2d> undistorted;
  for (const Eigen::Vector2d& q : ideal_px) undistorted.emplace_back(q.x(), q.y());
  std::vector<cv::Mat> rvecs, tvecs;
  cv::solvePnPGeneric(object, undistorted, K, cv::noArray(), rvecs, tvecs, false,
                      cv::SOLVEPNP_IPPE_SQUARE);
  VANTAGE_DEMAND(rvecs.size() == tvecs.size());
  // OpenCV 4.6's IPPE_SQUARE returns NaN for some exact, well-conditioned squares (seen on
  // noise-free projections 20 degrees off-axis); general IPPE solves the same problem from the
  // homography and does not.
  const auto finite = [&] {
    for (size_t s = 0; s < rvecs.size(); ++s) {
      if (!cv::checkRange(rvecs[s]) || !cv::checkRange(tvecs[s])) return false;
    }
    return !rvecs.empty();
  };
  if (!finite()) {
    rvecs.clear();
    tvecs.clear();
    cv::solvePnPGeneric(object, undistorted, K, cv::noArray(), rvecs, tvecs, false,
                        cv::SOLVEPNP_IPPE);
    VANTAGE_DEMAND(rvecs.size() == tvecs.size());
    for (size_t s = rvecs.size(); s-- > 0;) {
      if (!cv::checkRange(rvecs[s]) || !cv::checkRange(tvecs[s])) {
        rvecs.erase(rvecs.begin() + s);
        tvecs.erase(tvecs.begin() + s);
      }
    }
  }

  std::vector<TagPose> poses;
  for (std::size_t s = 0; s < rvecs.size(); ++s) {
    TagPose pose;
    pose.X_CT = ToIsometry(rvecs[s], tvecs[s]);
    // Reprojected here rather than taken from OpenCV so the error is the RMS corner distance
    // (OpenCV's is per coordinate) in the image as recorded, through the camera's own lens.
    std::vector<Eigen::Vector3d> p_C;
    for (int c = 0; c < 4; ++c) p_C.push_back(pose.X_CT * corners_T[c]);
    // A solution with a corner behind the camera cannot have made the image.
    if (std::any_of(p_C.begin(), p_C.end(), [](const Eigen::Vector3d& p) { return p.z() <= 0.0; }))
      continue;
    const std::vector<Eigen::Vector2d> reprojected = ProjectAll(camera, p_C);
    double sum_squares = 0.0;
    for (int c = 0; c < 4; ++c) sum_squares += (reprojected[c] - corners_px[c]).squaredNorm();
    pose.reprojection_error_px = std::sqrt(sum_squares / 4.0);
    poses.push_back(pose);
  }
  std::stable_sort(poses.begin(), poses.end(), [](const TagPose& a, const TagPose& b) {
    return a.reprojection_error_px < b.reprojection_error_px;
  });
  return poses;
}

std::vector<TagPose> EstimateTagPoses(const TagDetection& detection, double tag_size,
                                      const CameraModel& camera) {
  return EstimateTagPoses(detection.corners_px, tag_size, camera);
}

}  // namespace vantage::vision
