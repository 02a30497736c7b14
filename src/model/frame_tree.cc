#include "vantage/model/frame_tree.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "vantage/core/error.h"

namespace vantage {
namespace {

// `frame` and its ancestors, nearest first; the edges' count bounds the walk, so a cycle put in
// by hand is reported instead of looping.
std::vector<std::string> Ancestry(const FrameTree& tree, const std::string& frame) {
  std::vector<std::string> chain{frame};
  for (auto it = tree.edges.find(frame); it != tree.edges.end();
       it = tree.edges.find(chain.back())) {
    VANTAGE_THROW_UNLESS(chain.size() <= tree.edges.size(),
                         "frame tree: the parents of '" << frame << "' form a cycle");
    chain.push_back(it->second.parent);
  }
  return chain;
}

// The frames from `a` and from `b` up to (not including) their nearest common ancestor, or
// nothing when they are not connected.
struct FramePath {
  std::vector<std::string> up_from_a, up_from_b;
};

std::optional<FramePath> PathBetween(const FrameTree& tree, const std::string& a,
                                     const std::string& b) {
  const std::vector<std::string> chain_a = Ancestry(tree, a), chain_b = Ancestry(tree, b);
  for (std::size_t i = 0; i < chain_a.size(); ++i) {
    const auto common = std::find(chain_b.begin(), chain_b.end(), chain_a[i]);
    if (common == chain_b.end()) continue;
    FramePath path;
    path.up_from_a.assign(chain_a.begin(), chain_a.begin() + i);
    path.up_from_b.assign(chain_b.begin(), common);
    return path;
  }
  return std::nullopt;
}

// X_RF, the frame `up.front()` in the common ancestor R, over the frames below R; nothing when a
// dynamic edge has no pose at `time_s`.
std::optional<Eigen::Isometry3d> ChainPose(const FrameTree& tree,
                                           const std::vector<std::string>& up, double time_s) {
  Eigen::Isometry3d X_RF = Eigen::Isometry3d::Identity();
  for (auto child = up.rbegin(); child != up.rend(); ++child) {
    const FrameEdge& edge = tree.edges.at(*child);
    if (edge.is_static) {
      X_RF = X_RF * edge.X_PC;
      continue;
    }
    const std::optional<Eigen::Isometry3d> X_PC = PoseAt(edge.samples, time_s);
    if (!X_PC) return std::nullopt;
    X_RF = X_RF * *X_PC;
  }
  return X_RF;
}

// Checks a new edge and returns the child's edge to fill (created when new).
FrameEdge& EdgeFor(FrameTree& tree, const std::string& parent, const std::string& child,
                   bool is_static, const Eigen::Isometry3d& X_PC) {
  VANTAGE_THROW_UNLESS(!parent.empty() && !child.empty(), "frame tree: an edge from '"
                                                              << parent << "' to '" << child
                                                              << "' has an empty frame name");
  VANTAGE_THROW_UNLESS(parent != child,
                       "frame tree: frame '" << child << "' cannot be its own parent");
  VANTAGE_THROW_UNLESS(X_PC.matrix().allFinite(), "frame tree: the pose of '" << child << "' in '"
                                                                              << parent
                                                                              << "' is not finite");
  const auto it = tree.edges.find(child);
  if (it != tree.edges.end()) {
    VANTAGE_THROW_UNLESS(it->second.parent == parent,
                         "frame tree: frame '" << child << "' has parent '" << it->second.parent
                                               << "', and is given a second one, '" << parent
                                               << "'");
    VANTAGE_THROW_UNLESS(it->second.is_static == is_static,
                         "frame tree: the edge from '"
                             << parent << "' to '" << child << "' is "
                             << (it->second.is_static ? "static" : "dynamic")
                             << ", and is given as " << (is_static ? "static" : "dynamic"));
    return it->second;
  }
  const std::vector<std::string> above = Ancestry(tree, parent);
  VANTAGE_THROW_UNLESS(std::find(above.begin(), above.end(), child) == above.end(),
                       "frame tree: an edge from '" << parent << "' to '" << child
                                                    << "' would close a cycle ('" << child
                                                    << "' is an ancestor of '" << parent << "')");
  FrameEdge& edge = tree.edges[child];
  edge.parent = parent;
  edge.is_static = is_static;
  return edge;
}

}  // namespace

void AddStaticTransform(FrameTree& tree, const std::string& parent, const std::string& child,
                        const Eigen::Isometry3d& X_PC) {
  EdgeFor(tree, parent, child, true, X_PC).X_PC = X_PC;
}

void AddDynamicTransform(FrameTree& tree, const std::string& parent, const std::string& child,
                         double time_s, const Eigen::Isometry3d& X_PC) {
  VANTAGE_THROW_UNLESS(std::isfinite(time_s), "frame tree: a pose of '" << child << "' in '"
                                                                        << parent << "' at time "
                                                                        << time_s << " s");
  std::vector<TimedCameraPose>& poses = EdgeFor(tree, parent, child, false, X_PC).samples.poses;
  const auto at = std::lower_bound(poses.begin(), poses.end(), time_s,
                                   [](const TimedCameraPose& p, double t) { return p.time_s < t; });
  if (at != poses.end() && at->time_s == time_s) {
    at->X_WC = X_PC;
  } else {
    poses.insert(at, TimedCameraPose{time_s, X_PC});
  }
}

std::vector<std::string> FrameNames(const FrameTree& tree) {
  std::set<std::string> names;
  for (const auto& [child, edge] : tree.edges) {
    names.insert(child);
    names.insert(edge.parent);
  }
  return {names.begin(), names.end()};
}

std::string RootOf(const FrameTree& tree, const std::string& frame) {
  return Ancestry(tree, frame).back();
}

bool AreConnected(const FrameTree& tree, const std::string& a, const std::string& b) {
  return PathBetween(tree, a, b).has_value();
}

std::optional<Eigen::Isometry3d> LookupTransform(const FrameTree& tree, const std::string& a,
                                                 const std::string& b, double time_s) {
  const std::optional<FramePath> path = PathBetween(tree, a, b);
  if (!path) return std::nullopt;
  const std::optional<Eigen::Isometry3d> X_RA = ChainPose(tree, path->up_from_a, time_s);
  const std::optional<Eigen::Isometry3d> X_RB = ChainPose(tree, path->up_from_b, time_s);
  if (!X_RA || !X_RB) return std::nullopt;
  return X_RA->inverse() * *X_RB;
}

std::vector<double> DynamicSampleTimes(const FrameTree& tree, const std::string& a,
                                       const std::string& b) {
  const std::optional<FramePath> path = PathBetween(tree, a, b);
  std::set<double> times;
  if (!path) return {};
  for (const std::vector<std::string>* up : {&path->up_from_a, &path->up_from_b}) {
    for (const std::string& child : *up) {
      for (const TimedCameraPose& p : tree.edges.at(child).samples.poses) times.insert(p.time_s);
    }
  }
  return {times.begin(), times.end()};
}

}  // namespace vantage
