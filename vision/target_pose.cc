#include "vantage/vision/target_pose.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "vantage/src/error.h"
#include "vantage/vision/pose.h"

namespace vantage::vision {
namespace {

// Hypotheses closer than this in position (m) (and distinct_angle in rotation) are one minimum.
constexpr double kDistinctDistance = 0.01;
// The map to the planar pose is differentiated numerically with this step (rad or m).
constexpr double kJacobianStep = 1e-6;

using Vector6d = Eigen::Matrix<double, 6, 1>;

void Validate(const TargetPoseConfig& c) {
  VANTAGE_THROW_UNLESS(std::isfinite(c.corner_sigma_px) && c.corner_sigma_px > 0.0,
                       "target pose corner_sigma_px is " << c.corner_sigma_px);
  VANTAGE_THROW_UNLESS(
      std::isfinite(c.max_reprojection_error_px) && c.max_reprojection_error_px > 0.0,
      "target pose max_reprojection_error_px is " << c.max_reprojection_error_px);
  VANTAGE_THROW_UNLESS(std::isfinite(c.distinct_angle) && c.distinct_angle > 0.0,
                       "target pose distinct_angle is " << c.distinct_angle);
  VANTAGE_THROW_UNLESS(c.max_iterations >= 1, "target pose max_iterations is " << c.max_iterations);
}

Vector6d ToVector(const Eigen::Isometry3d& X) {
  cv::Mat R_cv, rvec;
  cv::eigen2cv(Eigen::Matrix3d(X.linear()), R_cv);
  cv::Rodrigues(R_cv, rvec);
  Vector6d v;
  v << rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2), X.translation();
  return v;
}

Eigen::Isometry3d FromVector(const Vector6d& v) {
  const cv::Mat rvec = (cv::Mat_<double>(3, 1) << v(0), v(1), v(2));
  cv::Mat R_cv;
  cv::Rodrigues(rvec, R_cv);
  Eigen::Matrix3d R;
  cv::cv2eigen(R_cv, R);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = v.tail<3>();
  return X;
}

double RotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

// The joint problem of one target: every corner of its visible tags, in G and in the image.
struct CornerSet {
  std::vector<cv::Point3d> object_G;
  std::vector<cv::Point2d> image_px;
};

// The hypothesis at `X_CG_start`, refined by Levenberg-Marquardt over all corners when `refine`.
TargetPoseHypothesis Refine(const Eigen::Isometry3d& X_CG_start, const CornerSet& corners,
                            const cv::Matx33d& K, const cv::Mat& distortion,
                            const TargetPoseConfig& config, bool refine) {
  const Vector6d start = ToVector(X_CG_start);
  cv::Mat rvec = (cv::Mat_<double>(3, 1) << start(0), start(1), start(2));
  cv::Mat tvec = (cv::Mat_<double>(3, 1) << start(3), start(4), start(5));
  if (refine) {
    cv::solvePnPRefineLM(corners.object_G, corners.image_px, K, distortion, rvec, tvec,
                         cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                          config.max_iterations, 1e-10));
  }
  std::vector<cv::Point2d> projected;
  cv::Mat jacobian;
  cv::projectPoints(corners.object_G, rvec, tvec, K, distortion, projected, jacobian);
  const int n = static_cast<int>(projected.size());
  double sum_squares = 0.0;
  Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 0; i < n; ++i) {
    const double du = projected[i].x - corners.image_px[i].x;
    const double dv = projected[i].y - corners.image_px[i].y;
    sum_squares += du * du + dv * dv;
    for (int row = 2 * i; row < 2 * i + 2; ++row) {
      Eigen::Matrix<double, 1, 6> j;
      for (int c = 0; c < 6; ++c) j(c) = jacobian.at<double>(row, c);
      JtJ += j.transpose() * j;
    }
  }
  TargetPoseHypothesis h;
  Vector6d v;
  v << rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2), tvec.at<double>(0),
      tvec.at<double>(1), tvec.at<double>(2);
  h.X_CG = FromVector(v);
  h.reprojection_error_px = std::sqrt(sum_squares / n);
  const double sigma2 = config.corner_sigma_px * config.corner_sigma_px;
  h.log_likelihood = -sum_squares / (2.0 * sigma2);
  // Four coplanar corners always constrain all six parameters (J^T J is positive definite, if
  // poorly conditioned head-on); the pseudo-inverse only guards exact degeneracy.
  h.covariance = sigma2 * JtJ.completeOrthogonalDecomposition().pseudoInverse();
  return h;
}

}  // namespace

std::vector<TargetObservation> EstimateTargetPoses(const std::vector<TagDetection>& detections,
                                                   const std::string& family,
                                                   const std::vector<TagBundle>& bundles,
                                                   const CameraModel& camera,
                                                   const TargetPoseConfig& config) {
  Validate(config);
  ValidateCameraModel(camera, "camera");
  // Which bundle and tag each id belongs to.
  std::map<int, std::pair<size_t, size_t>> owner;
  for (size_t b = 0; b < bundles.size(); ++b) {
    if (bundles[b].family != family) continue;
    for (size_t t = 0; t < bundles[b].tags.size(); ++t) {
      const int id = bundles[b].tags[t].id;
      const auto inserted = owner.emplace(id, std::pair{b, t});
      VANTAGE_THROW_UNLESS(inserted.second, family
                                                << " tag " << id << " is in the bundles of target "
                                                << bundles[inserted.first->second.first].target_id
                                                << " and target " << bundles[b].target_id);
    }
  }
  // The strongest detection of each id, grouped by bundle.
  std::map<int, const TagDetection*> best;
  for (const TagDetection& d : detections) {
    if (!owner.count(d.id)) continue;
    auto [it, inserted] = best.emplace(d.id, &d);
    if (!inserted && d.decision_margin > it->second->decision_margin) it->second = &d;
  }
  std::map<size_t, std::vector<std::pair<size_t, const TagDetection*>>> seen;  // bundle -> tags
  for (const auto& [id, detection] : best) {
    const auto [b, t] = owner.at(id);
    seen[b].push_back({t, detection});
  }

  const CameraIntrinsics& k = camera.intrinsics;
  const cv::Matx33d K(k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0);
  const cv::Mat distortion(camera.distortion, /*copyData=*/true);
  std::vector<TargetObservation> observations;
  for (const auto& [b, tags] : seen) {
    const TagBundle& bundle = bundles[b];
    TargetObservation observation;
    observation.target_id = bundle.target_id;
    CornerSet corners;
    TagBundle visible;
    std::vector<Eigen::Isometry3d> starts;
    for (const auto& [t, detection] : tags) {
      const BundleTag& tag = bundle.tags[t];
      std::vector<TagPose> poses;
      try {
        poses = EstimateTagPoses(*detection, tag.size, camera);
      } catch (const InputError&) {
        // A degenerate quad (a sliver at a grazing angle) has no pose and would only pull the
        // joint fit off: the tag is left out.
        continue;
      }
      observation.tag_ids.push_back(tag.id);
      visible.tags.push_back(tag);
      const auto corners_T = TagCornersInTag(tag.size);
      for (int c = 0; c < 4; ++c) {
        const Eigen::Vector3d p_G = tag.X_GT * corners_T[c];
        corners.object_G.emplace_back(p_G.x(), p_G.y(), p_G.z());
        corners.image_px.emplace_back(detection->corners_px[c].x(), detection->corners_px[c].y());
      }
      for (const TagPose& pose : poses) starts.push_back(pose.X_CT * tag.X_GT.inverse());
    }
    if (starts.empty()) continue;
    observation.coplanar = IsCoplanar(visible);
    for (const Eigen::Isometry3d& start : starts) {
      // With one tag the IPPE solutions already fit its four corners (the LM moved the facing
      // by 0.4 mrad and the fit by 0.04 px at most, for 12x the cost: vision_bench); the joint
      // fit matters when several tags share the pose.
      TargetPoseHypothesis h =
          Refine(start, corners, K, distortion, config, observation.tag_ids.size() > 1);
      if (!(h.reprojection_error_px <= config.max_reprojection_error_px)) continue;
      const auto same = std::find_if(
          observation.hypotheses.begin(), observation.hypotheses.end(),
          [&](const TargetPoseHypothesis& other) {
            return RotationAngle(other.X_CG.linear(), h.X_CG.linear()) < config.distinct_angle &&
                   (other.X_CG.translation() - h.X_CG.translation()).norm() < kDistinctDistance;
          });
      if (same == observation.hypotheses.end()) {
        observation.hypotheses.push_back(h);
      } else if (h.reprojection_error_px < same->reprojection_error_px) {
        *same = h;
      }
    }
    if (observation.hypotheses.empty()) continue;
    std::stable_sort(observation.hypotheses.begin(), observation.hypotheses.end(),
                     [](const TargetPoseHypothesis& a, const TargetPoseHypothesis& b) {
                       return a.reprojection_error_px < b.reprojection_error_px;
                     });
    observations.push_back(std::move(observation));
  }
  std::sort(observations.begin(), observations.end(),
            [](const TargetObservation& a, const TargetObservation& b) {
              return a.target_id < b.target_id;
            });
  return observations;
}

double FacingFromTarget(const Eigen::Isometry3d& X_WC, const Eigen::Isometry3d& X_CG) {
  const Eigen::Vector3d x_G_W = X_WC.linear() * X_CG.linear().col(0);
  VANTAGE_THROW_UNLESS(x_G_W.head<2>().norm() > 1e-6,
                       "target x axis in W is (" << x_G_W.transpose() << "): vertical, no facing");
  return std::atan2(x_G_W.y(), x_G_W.x());
}

PlanarEstimate PlanarPoseInWorld(const Eigen::Isometry3d& X_WC,
                                 const TargetPoseHypothesis& hypothesis) {
  const auto planar = [&X_WC](const Eigen::Isometry3d& X_CG) {
    const Eigen::Vector3d p_WG = X_WC * X_CG.translation();
    return Eigen::Vector3d(p_WG.x(), p_WG.y(), FacingFromTarget(X_WC, X_CG));
  };
  const Eigen::Vector3d value = planar(hypothesis.X_CG);
  const Vector6d v = ToVector(hypothesis.X_CG);
  Eigen::Matrix<double, 3, 6> J;
  for (int c = 0; c < 6; ++c) {
    Vector6d plus = v, minus = v;
    plus(c) += kJacobianStep;
    minus(c) -= kJacobianStep;
    Eigen::Vector3d d = planar(FromVector(plus)) - planar(FromVector(minus));
    d.z() = WrapAngle(d.z());
    J.col(c) = d / (2.0 * kJacobianStep);
  }
  PlanarEstimate estimate;
  estimate.X_WG = Pose2{value.x(), value.y(), value.z()};
  estimate.covariance = J * hypothesis.covariance * J.transpose();
  return estimate;
}

}  // namespace vantage::vision
