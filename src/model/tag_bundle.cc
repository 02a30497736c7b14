#include "vantage/model/tag_bundle.h"

#include <algorithm>
#include <cmath>

#include "vantage/core/error.h"
#include "vantage/core/frames.h"
#include "vantage/model/body_frames.h"

namespace vantage {
namespace {

// Coplanarity tolerances of IsCoplanar: distance of a tag centre from the first tag's plane (m)
// and angle between normals (rad).
constexpr double kPlaneDistance = 1e-3;
constexpr double kPlaneAngle = 0.01;

}  // namespace

TagBundle BundleFromTarget(const TargetSpec& target) {
  TagBundle bundle;
  bundle.target_id = target.id;
  bundle.name = "target " + std::to_string(target.id);
  bundle.family = target.body.family;
  for (const TagSpec& spec : target.body.tags) {
    bundle.tags.push_back(BundleTag{spec.id, spec.size, TagPoseInTarget(target.body, spec)});
  }
  return bundle;
}

std::vector<TagBundle> BundlesFromScenario(const Scenario& scenario) {
  std::vector<TagBundle> bundles;
  for (const TargetSpec& target : scenario.targets) bundles.push_back(BundleFromTarget(target));
  return bundles;
}

TagBundle SingleTagBundle(int tag_id, double size, const std::string& family) {
  VANTAGE_THROW_UNLESS(std::isfinite(size) && size > 0.0, "tag size is " << size << " m");
  TagBundle bundle;
  bundle.target_id = tag_id;
  bundle.name = "tag " + std::to_string(tag_id);
  bundle.family = family;
  BundleTag tag{tag_id, size, Eigen::Isometry3d::Identity()};
  VANTAGE_DEMAND(UprightTagPose(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), tag.X_GT));
  bundle.tags.push_back(tag);
  return bundle;
}

bool IsCoplanar(const TagBundle& bundle) {
  if (bundle.tags.size() < 2) return true;
  const Eigen::Vector3d n0 = bundle.tags[0].X_GT.linear().col(2);
  const Eigen::Vector3d p0 = bundle.tags[0].X_GT.translation();
  for (const BundleTag& tag : bundle.tags) {
    const Eigen::Vector3d n = tag.X_GT.linear().col(2);
    if (std::acos(std::clamp(n.dot(n0), -1.0, 1.0)) > kPlaneAngle) return false;
    if (std::abs((tag.X_GT.translation() - p0).dot(n0)) > kPlaneDistance) return false;
  }
  return true;
}

const TagBundle* FindBundleOfTag(const std::vector<TagBundle>& bundles, const std::string& family,
                                 int id) {
  for (const TagBundle& bundle : bundles) {
    if (bundle.family != family) continue;
    for (const BundleTag& tag : bundle.tags) {
      if (tag.id == id) return &bundle;
    }
  }
  return nullptr;
}

}  // namespace vantage
