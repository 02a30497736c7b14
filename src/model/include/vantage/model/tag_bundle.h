#pragma once

/// @file
/// Tag bundles: the tags a target carries, each at a known pose in the target's frame, so the
/// target's pose can be estimated from every visible tag at once (vision/target_pose.h). A bundle
/// whose tags are not all in one plane (a front tag and a side tag) has a unique pose even where
/// a single planar tag is ambiguous (seen head-on). The file format (docs/bundles.md) is
/// read by vantage/io/bundle_io.h.
/// Frames (docs/notation.md): G target (x along its facing, z up, origin on the floor under its
/// centre), T tag (libapriltag: x right, y down, z into the tag).

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vantage/model/scenario.h"

namespace vantage {

/// One tag of a bundle. Plain value.
struct BundleTag {
  int id = 0;         ///< id within the bundle's family
  double size = 0.2;  ///< width across the black border (m), libapriltag's "tagsize". > 0.
  /// X_GT: the tag's pose in the target frame (m). Its z axis points into the target.
  Eigen::Isometry3d X_GT = Eigen::Isometry3d::Identity();
};

/// The tags of one target. Plain value.
struct TagBundle {
  int target_id = 0;                ///< the target it marks
  std::string name;                 ///< a label for outputs (may be empty)
  std::string family = "tag36h11";  ///< libapriltag family of every tag
  std::vector<BundleTag> tags;      ///< at least one; ids unique within the family
};

/// The bundle of a scenario target: its body's tags at TagPoseInTarget.
TagBundle BundleFromTarget(const TargetSpec& target);

/// The bundles of every target of a scenario, in its order.
std::vector<TagBundle> BundlesFromScenario(const Scenario& scenario);

/// A bundle of one tag whose target frame is the tag itself turned to G's convention: G's
/// origin at the tag centre, x along the tag's outward normal (toward a viewer), z up (the tag's
/// -y). What footage without a bundle file uses, one target per tag id.
TagBundle SingleTagBundle(int tag_id, double size, const std::string& family = "tag36h11");

/// Whether every tag of the bundle lies in one plane (within 1 mm and 0.01 rad), in which case a
/// view of its tags can have the two-fold planar ambiguity.
bool IsCoplanar(const TagBundle& bundle);

/// The bundle with the tag `id` of `family`, or nullptr. Bundles must have unique tag ids per
/// family (ParseTagBundles checks files; BundlesFromScenario inherits the scenario's check).
const TagBundle* FindBundleOfTag(const std::vector<TagBundle>& bundles, const std::string& family,
                                 int id);

}  // namespace vantage
