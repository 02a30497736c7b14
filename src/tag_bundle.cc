#include "vantage/src/tag_bundle.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "vantage/src/error.h"
#include "vantage/src/frames.h"
#include "yaml_reading.h"

namespace vantage {
namespace {

using namespace detail;  // NOLINT: the shared YAML readers

// Coplanarity tolerances of IsCoplanar: distance of a tag centre from the first tag's plane (m)
// and angle between normals (rad).
constexpr double kPlaneDistance = 1e-3;
constexpr double kPlaneAngle = 0.01;

// X_GT for a tag centred at p_G whose outward normal is n_G, upright: its y axis points as close
// to down (-z_G) as the plane allows. Returns false when the normal is (nearly) vertical.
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
  ReadNumber(node, path, "size", tag.size, problems, Positive);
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
    const bool ok = Require(node, path, "distance", problems) &&
                    ReadNumber(node, path, "distance", distance, problems, NonNegative);
    const bool height_ok = Require(node, path, "height", problems) &&
                           ReadNumber(node, path, "height", height, problems);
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

std::vector<TagBundle> ParseTagBundles(const std::string& yaml_text, const std::string& source) {
  Problems problems(source);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source + ":" + std::to_string(e.mark.line + 1) +
                     ": YAML syntax error: " + e.msg);
  }
  if (!CheckKeys(root, "", {"bundles"}, problems) || !Require(root, "", "bundles", problems)) {
    problems.ThrowIfAny();
  }
  const YAML::Node list = root["bundles"];
  if (!list.IsSequence() || list.size() == 0) {
    problems.Add(list, "bundles", "expected a non-empty list of bundles");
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
    ReadNumber(node, path, "size", size, problems, Positive);
    const YAML::Node tags = node["tags"];
    if (!Require(node, path, "tags", problems)) continue;
    if (!tags.IsSequence() || tags.size() == 0) {
      problems.Add(tags, Join(path, "tags"), "expected a non-empty list of tags");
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
  std::ifstream file(path);
  VANTAGE_THROW_UNLESS(file.good(), "bundle file '" << path << "' cannot be read");
  std::ostringstream text;
  text << file.rdbuf();
  return ParseTagBundles(text.str(), path);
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
