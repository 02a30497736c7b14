#include "vantage/model/body_frames.h"

#include <algorithm>
#include <cmath>

#include "vantage/core/error.h"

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

bool UprightTagPose(const Eigen::Vector3d& p_G, const Eigen::Vector3d& n_G,
                    Eigen::Isometry3d& X_GT) {
  const Eigen::Vector3d z_T = -n_G.normalized();
  Eigen::Vector3d y_T = -Eigen::Vector3d::UnitZ();
  y_T -= y_T.dot(z_T) * z_T;
  if (y_T.norm() < 1e-6) return false;
  y_T.normalize();
  X_GT = Eigen::Isometry3d::Identity();
  X_GT.linear().col(0) = y_T.cross(z_T);
  X_GT.linear().col(1) = y_T;
  X_GT.linear().col(2) = z_T;
  X_GT.translation() = p_G;
  return true;
}

WallTagPlate WallTagPlateOf(const WallTagSpec& tag) {
  constexpr double kThickness = 0.02;  // m
  WallTagPlate plate;
  plate.body.shape = BodyShape::kBox;
  plate.body.length = kThickness;
  plate.body.width = 2.5 * tag.size;  // holds the widest family's white border
  plate.body.height = tag.center_height + 1.25 * tag.size;
  plate.body.family = tag.family;
  TagSpec front;
  front.id = tag.id;
  front.face = Face::kFront;
  front.size = tag.size;
  front.center_height = tag.center_height;
  plate.body.tags = {front};
  // The front face (x = thickness / 2 in V) through p_W.
  const Vector2 n(std::cos(tag.facing), std::sin(tag.facing));
  const Vector2 origin = tag.p_W - 0.5 * kThickness * n;
  plate.X_WV = Pose2{origin.x(), origin.y(), tag.facing};
  return plate;
}

double FootprintDistance(const TargetBody& body, const Pose2& X_WG, const Vector2& p_W) {
  const Vector2 d = p_W - X_WG.position();
  if (body.shape == BodyShape::kCylinder) return std::max(0.0, d.norm() - 0.5 * body.width);
  // The point in G: rotate by -phi, then the distance to the axis-aligned box.
  const double c = std::cos(X_WG.theta);
  const double s = std::sin(X_WG.theta);
  const Vector2 p_G(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  const Vector2 outside(std::max(0.0, std::abs(p_G.x()) - 0.5 * body.length),
                        std::max(0.0, std::abs(p_G.y()) - 0.5 * body.width));
  return outside.norm();
}

double FootprintRadius(const TargetBody& body) {
  if (body.shape == BodyShape::kCylinder) return 0.5 * body.width;
  return 0.5 * std::hypot(body.length, body.width);
}

}  // namespace vantage
