#include "vantage/placement/evaluation.h"

#include <algorithm>
#include <cmath>

#include "vantage/core/error.h"

namespace vantage {

void Validate(const EvaluationParams& params) {
  VANTAGE_THROW_UNLESS(std::isfinite(params.d_opt) && params.d_opt > 0.0,
                       "d_opt is " << params.d_opt << " m");
  VANTAGE_THROW_UNLESS(std::isfinite(params.sigma) && params.sigma > 0.0,
                       "sigma is " << params.sigma << " m");
  VANTAGE_THROW_UNLESS(std::isfinite(params.view_angle),
                       "view_angle is " << params.view_angle << " rad");
  VANTAGE_THROW_UNLESS(std::isfinite(params.fov) && params.fov >= 0.0 && params.fov < 2.0 * M_PI,
                       "fov is " << params.fov << " rad");
  VANTAGE_THROW_UNLESS(std::isfinite(params.clearance) && params.clearance >= 0.0,
                       "clearance is " << params.clearance << " m");
}

double AimAngle(const Vector2& p_WC, const Vector2& p_WG) {
  const Vector2 d = p_WG - p_WC;
  return std::atan2(d.y(), d.x());
}

double EDist(const Vector2& p_WC, const Pose2& X_WG, double d_opt, double sigma) {
  const double z = ((p_WC - X_WG.position()).norm() - d_opt) / sigma;
  return std::exp(-0.5 * z * z);
}

double EFacing(const Vector2& p_WC, const Pose2& X_WG, double view_angle) {
  // cos(theta_aim - phi - alpha) is the dot product of the unit vector from the camera to the
  // target with the unit vector at phi + alpha; this avoids atan2 and cos in the hot path.
  const Vector2 to_target = X_WG.position() - p_WC;
  const double distance = to_target.norm();
  if (distance == 0.0) return 0.0;
  return 0.5 * (1.0 - to_target.dot(UnitVector(X_WG.theta + view_angle)) / distance);
}

double ETotal(const Vector2& p_WC, const Pose2& X_WG, const EvaluationParams& params) {
  return EDist(p_WC, X_WG, params.d_opt, params.sigma) * EFacing(p_WC, X_WG, params.view_angle);
}

GroupAim AimAtGroup(const Vector2& p_WC, const std::vector<Pose2>& targets) {
  VANTAGE_DEMAND(!targets.empty());
  if (targets.size() == 1) return {AimAngle(p_WC, targets.front().position()), 0.0};
  // The smallest arc holding every bearing is the circle minus its largest gap.
  std::vector<double> bearings;
  bearings.reserve(targets.size());
  for (const Pose2& target : targets) bearings.push_back(AimAngle(p_WC, target.position()));
  std::sort(bearings.begin(), bearings.end());
  double largest_gap = bearings.front() + 2.0 * M_PI - bearings.back();
  double arc_start = bearings.front();
  for (size_t i = 1; i < bearings.size(); ++i) {
    const double gap = bearings[i] - bearings[i - 1];
    if (gap > largest_gap) {
      largest_gap = gap;
      arc_start = bearings[i];
    }
  }
  const double span = 2.0 * M_PI - largest_gap;
  return {WrapAngle(arc_start + 0.5 * span), span};
}

double ECombined(const Vector2& p_WC, const std::vector<Pose2>& targets,
                 const EvaluationParams& params) {
  double value = 1.0;
  for (const Pose2& target : targets) value *= ETotal(p_WC, target, params);
  if (params.fov > 0.0 && targets.size() > 1 && AimAtGroup(p_WC, targets).span > params.fov) {
    return 0.0;
  }
  return value;
}

double EvaluateInRegion(const Vector2& p_WC, const std::vector<Pose2>& targets,
                        const EvaluationParams& params, const Region& region) {
  if (!IsFree(region, p_WC)) return 0.0;
  if (params.clearance > 0.0 && PointClearance(region, p_WC) < params.clearance) return 0.0;
  for (const Pose2& target : targets) {
    if (!HasLineOfSight(region, p_WC, target.position())) return 0.0;
  }
  return ECombined(p_WC, targets, params);
}

}  // namespace vantage
