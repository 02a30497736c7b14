#include "vantage/core/frames.h"

#include <cmath>

#include "vantage/core/error.h"

namespace vantage {

Eigen::Isometry3d TargetPose(const Pose2& X_WG) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(X_WG.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(X_WG.x, X_WG.y, 0.0);
  return pose;
}

Eigen::Isometry3d CameraPose(const Pose2& base, double pan, double mount_height) {
  const double view = base.theta + pan;
  const Eigen::Vector3d forward(std::cos(view), std::sin(view), 0.0);
  const Eigen::Vector3d down(0.0, 0.0, -1.0);
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  // Columns are C's axes in W: x right (= y_C x z_C), y down, z forward.
  X_WC.linear().col(0) = down.cross(forward);
  X_WC.linear().col(1) = down;
  X_WC.linear().col(2) = forward;
  X_WC.translation() = Eigen::Vector3d(base.x, base.y, mount_height);
  return X_WC;
}

std::array<Eigen::Vector3d, 4> TagCornersInTag(double size) {
  const double h = 0.5 * size;
  return {Eigen::Vector3d(-h, h, 0.0), Eigen::Vector3d(h, h, 0.0), Eigen::Vector3d(h, -h, 0.0),
          Eigen::Vector3d(-h, -h, 0.0)};
}

}  // namespace vantage
