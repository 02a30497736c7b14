#include "vantage/vision/target_pose.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "vantage/core/error.h"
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

double RotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

// The joint problem of one target: every corner of its visible tags, in G and in the image.
struct CornerSet {
  std::vector<Eigen::Vector3d> object_G;
  std::vector<Eigen::Vector2d> image_px;  // undistorted: as the pinhole camera would see them
};

// Residuals (projected - detected, px) of all corners at X_CG and, when J is given, their
// Jacobian with respect to a left perturbation [w; v] of the pose in C:
// X_CG' = (exp(w) R_CG, exp(w) p_CG + v), so d p_C = -[p_C]x w + v.
double Residuals(const Eigen::Isometry3d& X_CG, const CornerSet& corners, const CameraIntrinsics& k,
                 Eigen::VectorXd& r, Eigen::MatrixXd* J) {
  const int n = static_cast<int>(corners.object_G.size());
  r.resize(2 * n);
  if (J) J->resize(2 * n, 6);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p_C = X_CG * corners.object_G[i];
    const double z = std::max(p_C.z(), 1e-9);
    const double u = k.fx * p_C.x() / z + k.cx, v = k.fy * p_C.y() / z + k.cy;
    r(2 * i) = u - corners.image_px[i].x();
    r(2 * i + 1) = v - corners.image_px[i].y();
    sum += r(2 * i) * r(2 * i) + r(2 * i + 1) * r(2 * i + 1);
    if (!J) continue;
    Eigen::Matrix<double, 2, 3> dpi;
    dpi << k.fx / z, 0.0, -k.fx * p_C.x() / (z * z), 0.0, k.fy / z, -k.fy * p_C.y() / (z * z);
    Eigen::Matrix<double, 3, 6> dp;
    dp.leftCols<3>() << 0.0, p_C.z(), -p_C.y(), -p_C.z(), 0.0, p_C.x(), p_C.y(), -p_C.x(), 0.0;
    dp.rightCols<3>().setIdentity();
    J->middleRows<2>(2 * i) = dpi * dp;
  }
  return sum;
}

Eigen::Isometry3d Perturb(const Eigen::Isometry3d& X, const Vector6d& delta) {
  const double angle = delta.head<3>().norm();
  const Eigen::Matrix3d R =
      angle > 0.0 ? Eigen::AngleAxisd(angle, delta.head<3>() / angle).toRotationMatrix()
                  : Eigen::Matrix3d::Identity();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = R * X.linear();
  out.translation() = R * X.translation() + delta.tail<3>();
  return out;
}

// The hypothesis at `X_CG_start` refined by Levenberg-Marquardt over all corners (undistorted,
// so the model is the pinhole of `k`) for at most `iterations` (0: the start itself, with its
// error and covariance). Written out rather than cv::solvePnPRefineLM, which spent ~60 us per
// fit on cv::Mat overhead where this takes a few (bench/vision_bench.cc).
TargetPoseHypothesis Refine(const Eigen::Isometry3d& X_CG_start, const CornerSet& corners,
                            const CameraIntrinsics& k, const TargetPoseConfig& config,
                            int iterations) {
  Eigen::Isometry3d X = X_CG_start;
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  double cost = Residuals(X, corners, k, r, &J);
  double lambda = 1e-3;
  for (int it = 0; it < iterations; ++it) {
    const Eigen::Matrix<double, 6, 6> JtJ = J.transpose() * J;
    const Vector6d g = J.transpose() * r;
    bool improved = false;
    for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
      Eigen::Matrix<double, 6, 6> A = JtJ;
      A.diagonal() += lambda * JtJ.diagonal().cwiseMax(1e-12);
      const Vector6d delta = -A.ldlt().solve(g);
      if (!delta.allFinite()) break;
      const Eigen::Isometry3d candidate = Perturb(X, delta);
      Eigen::VectorXd r_new;
      const double cost_new = Residuals(candidate, corners, k, r_new, nullptr);
      if (cost_new < cost) {
        X = candidate;
        cost = Residuals(X, corners, k, r, &J);
        lambda = std::max(lambda * 0.1, 1e-9);
        improved = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;  // at a minimum (to rounding)
  }
  TargetPoseHypothesis h;
  h.X_CG = X;
  const int n = static_cast<int>(corners.object_G.size());
  h.reprojection_error_px = std::sqrt(cost / n);
  const double sigma2 = config.corner_sigma_px * config.corner_sigma_px;
  h.log_likelihood = -cost / (2.0 * sigma2);
  // Four coplanar corners always constrain all six parameters (J^T J is positive definite, if
  // poorly conditioned head-on); the pseudo-inverse only guards exact degeneracy.
  const Eigen::Matrix<double, 6, 6> JtJ = J.transpose() * J;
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
  std::vector<TargetObservation> observations;
  for (const auto& [b, tags] : seen) {
    const TagBundle& bundle = bundles[b];
    TargetObservation observation;
    observation.target_id = bundle.target_id;
    CornerSet corners;
    TagBundle visible;
    bool refined_corners = false;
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
      refined_corners = refined_corners || detection->corners_refined;
      const auto corners_T = TagCornersInTag(tag.size);
      for (int c = 0; c < 4; ++c) {
        const Eigen::Vector3d p_G = tag.X_GT * corners_T[c];
        corners.object_G.push_back(p_G);
        corners.image_px.push_back(detection->corners_px[c]);
      }
      for (const TagPose& pose : poses) starts.push_back(pose.X_CT * tag.X_GT.inverse());
    }
    if (starts.empty()) continue;
    observation.coplanar = IsCoplanar(visible);
    corners.image_px = Undistort(camera, corners.image_px);
    // Refined even for one tag: IPPE's solutions are not the maximum-likelihood poses, and near
    // head-on their likelihoods ranked the mirrored one first often enough for the tracker to
    // follow it (eval-facing: 4-5 degrees tracked RMS at 5 degrees, 3 m, without). Except for
    // one tag with libapriltag's own corners (its refinement declined an aliased image): there
    // the fit was no closer to the truth than IPPE's closed form, off-axis slightly worse (ViSP
    // point-sampled renders, docs/benchmarks.md), so the frame keeps IPPE's two poses and order.
    const int iterations = visible.tags.size() == 1 && !refined_corners ? 0 : config.max_iterations;
    for (const Eigen::Isometry3d& start : starts) {
      TargetPoseHypothesis h = Refine(start, corners, k, config, iterations);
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

TargetObservation UprightHypotheses(const TargetObservation& observation,
                                    const Eigen::Isometry3d& X_WC, double max_tilt) {
  TargetObservation upright = observation;
  upright.hypotheses.clear();
  const double min_cos = std::cos(max_tilt);
  for (const TargetPoseHypothesis& h : observation.hypotheses) {
    const Eigen::Vector3d z_G_W = X_WC.linear() * h.X_CG.linear().col(2);
    if (z_G_W.z() >= min_cos) upright.hypotheses.push_back(h);
  }
  return upright;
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
  Eigen::Matrix<double, 3, 6> J;
  for (int c = 0; c < 6; ++c) {
    Vector6d step = Vector6d::Zero();
    step(c) = kJacobianStep;
    Eigen::Vector3d d =
        planar(Perturb(hypothesis.X_CG, step)) - planar(Perturb(hypothesis.X_CG, -step));
    d.z() = WrapAngle(d.z());
    J.col(c) = d / (2.0 * kJacobianStep);
  }
  PlanarEstimate estimate;
  estimate.X_WG = Pose2{value.x(), value.y(), value.z()};
  estimate.covariance = J * hypothesis.covariance * J.transpose();
  return estimate;
}

}  // namespace vantage::vision
