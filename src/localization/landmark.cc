#include "vantage/localization/landmark.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace vantage::localization {
namespace {

Eigen::Isometry2d AsIsometry(const Pose2& X) {
  Eigen::Isometry2d out = Eigen::Isometry2d::Identity();
  out.linear() = Eigen::Rotation2Dd(X.theta).toRotationMatrix();
  out.translation() = X.position();
  return out;
}

}  // namespace

PoseMeasurement BasePoseFromLandmark(const Pose2& X_WV_surveyed, const Pose2& X_WV_seen,
                                     const Eigen::Matrix3d& seen_covariance,
                                     const Pose2& X_WB_believed) {
  const Eigen::Isometry2d X =
      AsIsometry(X_WV_surveyed) * AsIsometry(X_WV_seen).inverse() * AsIsometry(X_WB_believed);
  PoseMeasurement out;
  out.X_WB = Pose2{X.translation().x(), X.translation().y(),
                   WrapAngle(X_WV_surveyed.theta - X_WV_seen.theta + X_WB_believed.theta)};
  // p_WB = p_WV + R(dtheta) (p_believed - p_seen) with dtheta = theta_V - theta_seen: seen V
  // moved by (dx, dy) moves the base by -R(dtheta) (dx, dy); turned by dphi about its seen
  // place, by -dphi perp(p_WB - p_WV), and its heading by -dphi.
  const Vector2 d = out.X_WB.position() - X_WV_surveyed.position();
  Eigen::Matrix3d J = -Eigen::Matrix3d::Identity();
  J.topLeftCorner<2, 2>() =
      -Eigen::Rotation2Dd(X_WV_surveyed.theta - X_WV_seen.theta).toRotationMatrix();
  J(0, 2) = d.y();
  J(1, 2) = -d.x();
  const Eigen::Matrix3d C = J * seen_covariance * J.transpose();
  out.covariance = 0.5 * (C + C.transpose());
  return out;
}

PoseBelief FusePoseMeasurement(const Pose2& X_WB, const Eigen::Matrix3d& covariance,
                               const PoseMeasurement& measurement, double gate) {
  PoseBelief out{X_WB, covariance, false, 0.0};
  Eigen::Vector3d innovation(measurement.X_WB.x - X_WB.x, measurement.X_WB.y - X_WB.y,
                             WrapAngle(measurement.X_WB.theta - X_WB.theta));
  const Eigen::Matrix3d S = covariance + measurement.covariance;
  const Eigen::LLT<Eigen::Matrix3d> llt(S);
  if (llt.info() != Eigen::Success || !innovation.allFinite()) return out;
  out.mahalanobis2 = innovation.dot(llt.solve(innovation));
  if (!(out.mahalanobis2 <= gate)) return out;
  const Eigen::Matrix3d K = covariance * llt.solve(Eigen::Matrix3d::Identity());
  const Eigen::Vector3d x = Eigen::Vector3d(X_WB.x, X_WB.y, X_WB.theta) + K * innovation;
  const Eigen::Matrix3d I_K = Eigen::Matrix3d::Identity() - K;
  const Eigen::Matrix3d P =
      I_K * covariance * I_K.transpose() + K * measurement.covariance * K.transpose();
  out.X_WB = Pose2{x.x(), x.y(), WrapAngle(x.z())};
  out.covariance = 0.5 * (P + P.transpose());
  out.fused = true;
  return out;
}

}  // namespace vantage::localization
