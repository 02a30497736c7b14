#include "vantage/vision/facing.h"
#include "vantage/model/body_frames.h"

#include <cmath>

#include "vantage/core/error.h"

namespace vantage::vision {

double FacingFromTag(const Eigen::Isometry3d& X_WC, const Eigen::Isometry3d& X_CT, Face face) {
  const Eigen::Vector3d outward_W = -(X_WC.linear() * X_CT.linear()).col(2);
  const double horizontal = outward_W.head<2>().norm();
  VANTAGE_THROW_UNLESS(horizontal > 1e-6,
                       "tag normal in W is (" << outward_W.transpose() << "): vertical, no facing");
  return WrapAngle(std::atan2(outward_W.y(), outward_W.x()) - FaceDirection(face));
}

double RelativeYaw(const Eigen::Isometry3d& X_CT) {
  // The outward normal points back at a camera that faces the tag: (0, 0, -1) in C at yaw 0.
  const Eigen::Vector3d outward_C = -X_CT.linear().col(2);
  return std::atan2(outward_C.x(), -outward_C.z());
}

double EvaluationFromEstimate(const Vector2& p_WC, const Vector2& p_WG, double phi,
                              const EvaluationParams& params) {
  return ETotal(p_WC, Pose2{p_WG.x(), p_WG.y(), phi}, params);
}

}  // namespace vantage::vision
