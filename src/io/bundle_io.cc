#include "vantage/io/bundle_io.h"

#include <climits>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/model/body_frames.h"
#include "yaml_reading.h"

namespace vantage {
namespace {

using namespace detail;  // NOLINT: the shared YAML readers

void ReadBundleTag(const YAML::Node& node, const std::string& path, double default_size,
                   BundleTag& tag, Problems& problems) {
  if (!CheckKeys(node, path, {"id", "size", "face", "distance", "height", "position", "normal"},
                 problems)) {
    return;
  }
  long long id = 0;
  if (Require(node, path, "id", problems) &&
      ReadInteger(node, path, "id", 0, INT_MAX, id, problems)) {
    tag.id = static_cast<int>(id);
  }
  tag.size = default_size;
  ReadNumber(node, path, "size", tag.size, problems, Within(kMinLength, kMaxLength, "m"));
  const bool by_face =
      node["face"].IsDefined() || node["distance"].IsDefined() || node["height"].IsDefined();
  const bool by_pose = node["position"].IsDefined() || node["normal"].IsDefined();
  if (by_face == by_pose) {
    problems.Add(node, path,
                 by_face ? "give either face/distance/height or position/normal, not both"
                         : "missing a placement: face, distance, height or position, normal");
    return;
  }
  if (by_face) {
    const auto face =
        Require(node, path, "face", problems)
            ? ReadChoice(node, path, "face", {"front", "back", "left", "right"}, problems)
            : std::nullopt;
    double distance = 0.0, height = 0.0;
    const bool ok =
        Require(node, path, "distance", problems) &&
        ReadNumber(node, path, "distance", distance, problems, Within(0.0, kMaxLength, "m"));
    const bool height_ok =
        Require(node, path, "height", problems) &&
        ReadNumber(node, path, "height", height, problems, Within(-kMaxLength, kMaxLength, "m"));
    if (!face || !ok || !height_ok) return;
    const Face f = *face == "front"  ? Face::kFront
                   : *face == "back" ? Face::kBack
                   : *face == "left" ? Face::kLeft
                                     : Face::kRight;
    const double angle = FaceDirection(f);
    const Eigen::Vector3d n(std::cos(angle), std::sin(angle), 0.0);
    VANTAGE_DEMAND(UprightTagPose(distance * n + height * Eigen::Vector3d::UnitZ(), n, tag.X_GT));
    return;
  }
  if (!Require(node, path, "position", problems) || !Require(node, path, "normal", problems))
    return;
  const auto p =
      ReadTuple(node["position"], Join(path, "position"), 3, "[x, y, z] in metres", problems);
  const auto n = ReadTuple(node["normal"], Join(path, "normal"), 3,
                           "[nx, ny, nz], the outward normal in G", problems);
  if (!p || !n) return;
  if (std::abs((*p)[0]) > kMaxLength || std::abs((*p)[1]) > kMaxLength ||
      std::abs((*p)[2]) > kMaxLength) {
    problems.Add(node["position"], Join(path, "position"),
                 "each value must be within +-" + Format(kMaxLength) + " m, got " +
                     YAML::Dump(node["position"]));
    return;
  }
  const Eigen::Vector3d p_G((*p)[0], (*p)[1], (*p)[2]);
  const Eigen::Vector3d n_G((*n)[0], (*n)[1], (*n)[2]);
  if (n_G.norm() < 1e-9 || !UprightTagPose(p_G, n_G, tag.X_GT)) {
    problems.Add(node["normal"], Join(path, "normal"),
                 "must be a non-zero direction that is not vertical (an upright tag needs a "
                 "horizontal component), got " +
                     YAML::Dump(node["normal"]));
  }
}

}  // namespace

std::vector<TagBundle> ParseTagBundles(const std::string& yaml_text, const std::string& source) {
  Problems problems(source);
  const YAML::Node root = LoadYaml(yaml_text, source);
  if (!CheckKeys(root, "", {"bundles"}, problems) || !Require(root, "", "bundles", problems)) {
    problems.ThrowIfAny();
  }
  const YAML::Node list = root["bundles"];
  if (!list.IsSequence() || list.size() == 0) {
    problems.Add(list, "bundles", "expected a non-empty list of bundles");
    problems.ThrowIfAny();
  }
  if (list.size() > static_cast<size_t>(kMaxTargets)) {  // one bundle per target
    problems.Add(list, "bundles",
                 "has " + std::to_string(list.size()) + " bundles, at most " +
                     std::to_string(kMaxTargets) + " (docs/limits.md)");
    problems.ThrowIfAny();
  }
  std::vector<std::string> families;
  for (const TagFamilyInfo& f : kTagFamilies) families.push_back(f.name);
  std::map<std::pair<std::string, int>, std::string> owners;
  std::map<int, std::string> targets;
  std::vector<TagBundle> bundles;
  for (size_t b = 0; b < list.size(); ++b) {
    const std::string path = Index("bundles", b);
    const YAML::Node node = list[b];
    if (!CheckKeys(node, path, {"target", "name", "family", "size", "tags"}, problems)) continue;
    TagBundle bundle;
    if (Require(node, path, "target", problems) &&
        ReadId(node, path, "target", bundle.target_id, problems)) {
      const auto owner = targets.emplace(bundle.target_id, path);
      if (!owner.second) {
        problems.Add(node["target"], Join(path, "target"),
                     "target " + std::to_string(bundle.target_id) + " already has a bundle at " +
                         owner.first->second);
      }
    }
    if (node["name"].IsDefined()) {
      if (node["name"].IsScalar()) {
        bundle.name = node["name"].Scalar();
      } else {
        problems.Add(node["name"], Join(path, "name"), "expected a string");
      }
    } else {
      bundle.name = "target " + std::to_string(bundle.target_id);
    }
    if (const auto family = ReadChoice(node, path, "family", families, problems)) {
      bundle.family = *family;
    }
    double size = 0.2;
    ReadNumber(node, path, "size", size, problems, Within(kMinLength, kMaxLength, "m"));
    const YAML::Node tags = node["tags"];
    if (!Require(node, path, "tags", problems)) continue;
    if (!tags.IsSequence() || tags.size() == 0) {
      problems.Add(tags, Join(path, "tags"), "expected a non-empty list of tags");
      continue;
    }
    if (tags.size() > static_cast<size_t>(kMaxBundleTags)) {
      problems.Add(tags, Join(path, "tags"),
                   "has " + std::to_string(tags.size()) + " tags, at most " +
                       std::to_string(kMaxBundleTags) + " (docs/limits.md)");
      continue;
    }
    const TagFamilyInfo* family = FindTagFamily(bundle.family);
    for (size_t t = 0; t < tags.size(); ++t) {
      const std::string tag_path = Index(Join(path, "tags"), t);
      BundleTag tag;
      tag.id = -1;  // stays -1 unless a valid id is read
      ReadBundleTag(tags[t], tag_path, size, tag, problems);
      if (tag.id < 0) {  // its id is missing or bad, already reported: not a claim on id 0
        bundle.tags.push_back(tag);
        continue;
      }
      if (family && tag.id >= family->codes) {
        problems.Add(tags[t]["id"], Join(tag_path, "id"),
                     "must be <= " + std::to_string(family->codes - 1) + " (" + family->name +
                         " has " + std::to_string(family->codes) + " tags), got " +
                         std::to_string(tag.id));
      }
      const auto owner = owners.emplace(std::pair{bundle.family, tag.id}, tag_path);
      if (!owner.second) {
        problems.Add(tags[t]["id"], Join(tag_path, "id"),
                     bundle.family + " id " + std::to_string(tag.id) + " is already used by " +
                         owner.first->second);
      }
      bundle.tags.push_back(tag);
    }
    bundles.push_back(bundle);
  }
  problems.ThrowIfAny();
  return bundles;
}

std::vector<TagBundle> LoadTagBundles(const std::string& path) {
  return ParseTagBundles(ReadInputFile(path, "bundle"), path);
}

}  // namespace vantage
