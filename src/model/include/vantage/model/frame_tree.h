#pragma once

/// @file
/// A tree of coordinate frames, as tf2 keeps one: each frame but the roots has one parent, and
/// the edge from the parent P to the child C is the child's pose X_PC, either fixed (a static
/// edge: a camera's mount on its robot) or sampled over time (a dynamic edge: odometry),
/// interpolated between samples as CameraTrajectory's PoseAt does (linear position, slerp
/// rotation). Poses in monogram notation: X_AB is the pose of frame B in frame A (translation in
/// m), so X_AC = X_AB * X_BC.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vantage/model/camera_trajectory.h"

namespace vantage {

/// The edge from a frame's parent to the frame.
struct FrameEdge {
  std::string parent;  ///< the parent frame P
  bool is_static = true;
  /// Static edges: the child C in P (m).
  Eigen::Isometry3d X_PC = Eigen::Isometry3d::Identity();
  /// Dynamic edges: X_PC over time, at strictly increasing times (s); each sample's `X_WC` is
  /// X_PC (the trajectory's W is P, its C the child).
  CameraTrajectory samples;
};

/// Frames and the edges between them, keyed by the child frame (a child has one parent). Plain
/// value; build it with AddStaticTransform and AddDynamicTransform, which keep it a forest.
struct FrameTree {
  std::map<std::string, FrameEdge> edges;  ///< child frame -> the edge from its parent
};

/// Sets the fixed pose X_PC of `child` in `parent` (a repeated static edge replaces the last,
/// as a republished /tf_static does).
/// @throws InputError naming the frames: empty names, `child` equal to `parent`, a child that
/// already has another parent or a dynamic edge, an edge that would close a cycle, or a pose that
/// is not finite.
void AddStaticTransform(FrameTree& tree, const std::string& parent, const std::string& child,
                        const Eigen::Isometry3d& X_PC);

/// Adds a sample X_PC of `child` in `parent` at `time_s` (s; samples may come in any order, and
/// one at a time already sampled replaces it).
/// @throws InputError as AddStaticTransform (with "a static edge" for "a dynamic edge"), or for a
/// time that is not finite.
void AddDynamicTransform(FrameTree& tree, const std::string& parent, const std::string& child,
                         double time_s, const Eigen::Isometry3d& X_PC);

/// Every frame of the tree (children and parents), in name order.
std::vector<std::string> FrameNames(const FrameTree& tree);

/// The root of `frame`'s tree: its farthest ancestor (`frame` itself when it has no parent, or
/// is not in the tree).
/// @throws InputError naming a frame on the way when the edges form a cycle (a tree edited by
/// hand).
std::string RootOf(const FrameTree& tree, const std::string& frame);

/// Whether frames `a` and `b` are in the same tree (a frame is connected to itself).
/// @throws InputError as RootOf.
bool AreConnected(const FrameTree& tree, const std::string& a, const std::string& b);

/// X_AB, the pose of frame `b` in frame `a` at `time_s` (s): the edges from both up to their
/// common ancestor composed, each dynamic one interpolated at `time_s`. The identity for a == b.
/// Nothing when the frames are not connected, or a dynamic edge on the path has no sample at or
/// on both sides of `time_s`.
/// @throws InputError as RootOf.
std::optional<Eigen::Isometry3d> LookupTransform(const FrameTree& tree, const std::string& a,
                                                 const std::string& b, double time_s);

/// The sample times (s) of the dynamic edges on the path between `a` and `b`, merged, in
/// increasing order without repeats; empty when the frames are not connected or the path is
/// static.
/// @throws InputError as RootOf.
std::vector<double> DynamicSampleTimes(const FrameTree& tree, const std::string& a,
                                       const std::string& b);

}  // namespace vantage
