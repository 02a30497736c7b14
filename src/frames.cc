#include "vantage/src/frames.h"

#include <cmath>

#include "vantage/src/error.h"

namespace vantage {
namespace {

// The tag's face stands this far (m) outside the body, so depth testing never lets the body
// win; 1 mm is 50 depth-buffer steps at 10 m with the renderer's 5 cm near plane.
constexpr double kTagStandOff = 0.001;

// Distance (m) from G's z axis to the face's plane.
double FaceDistance(const TargetBody& body, Face face) {
  if (body.shape == BodyShape::kCylinder) return 0.5 * body.width;
  return (face == Face::kFront || face == Face::kBack) ? 0.5 * body.length : 0.5 * body.width;
}

}  // namespace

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

double FaceDirection(Face face) {
  switch (face) {
    case Face::kFront:
      return 0.0;
    case Face::kLeft:
      return 0.5 * M_PI;
    case Face::kBack:
      return M_PI;
    case Face::kRight:
      return -0.5 * M_PI;
  }
  VANTAGE_DEMAND(false);
  return 0.0;
}

Eigen::Isometry3d TagPoseInTarget(const TargetBody& body, const TagSpec& tag) {
  const double angle = FaceDirection(tag.face);
  const Eigen::Vector3d outward(std::cos(angle), std::sin(angle), 0.0);
  const Eigen::Vector3d z_T = -outward;        // into the body
  const Eigen::Vector3d y_T(0.0, 0.0, -1.0);   // down
  const Eigen::Vector3d x_T = y_T.cross(z_T);  // right, for a viewer facing the tag
  Eigen::Isometry3d X_GT = Eigen::Isometry3d::Identity();
  X_GT.linear().col(0) = x_T;
  X_GT.linear().col(1) = y_T;
  X_GT.linear().col(2) = z_T;
  X_GT.translation() = (FaceDistance(body, tag.face) + kTagStandOff) * outward +
                       tag.center_height * Eigen::Vector3d::UnitZ();
  return X_GT;
}

std::array<Eigen::Vector3d, 4> TagCornersInTag(double size) {
  const double h = 0.5 * size;
  return {Eigen::Vector3d(-h, h, 0.0), Eigen::Vector3d(h, h, 0.0), Eigen::Vector3d(h, -h, 0.0),
          Eigen::Vector3d(-h, -h, 0.0)};
}

}  // namespace vantage
