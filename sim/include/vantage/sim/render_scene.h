#pragma once

/// @file
/// What the renderer draws, and the exact 3-D geometry of targets and tags it draws from.
/// Frames (docs/notation.md): W world (z up), G target (x along its facing direction, z up),
/// T tag (libapriltag: x right, y down, z into the tag), C camera optical (x right, y down,
/// z forward), B robot base, P pan head.

#include <array>
#include <vector>

#include <Eigen/Geometry>

#include "vantage/src/geometry.h"
#include "vantage/src/scenario.h"

namespace vantage::sim {

/// A target as the renderer draws it.
struct RenderTarget {
  int id = 0;                                       ///< target id
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  ///< target pose in W (m)
  TargetBody body;                                  ///< shape, size and tags
};

/// Everything in view. Plain value.
struct RenderScene {
  Region region;                     ///< floor polygon, walls along its boundary, obstacles
  double wall_height = 2.5;          ///< boundary wall height (m); obstacles carry their own
  std::vector<RenderTarget> targets;  ///< the targets
};

/// X_WG for a target standing on the floor at planar pose (x, y, phi).
Eigen::Isometry3d TargetPose(const Pose2& X_WG);

/// X_WC of a robot camera: base at planar pose (x, y, theta) on the floor, pan head turned by
/// `pan` (rad, counter-clockwise about z, relative to the base), optical centre at
/// `mount_height` (m) on the pan axis, looking along the pan head's x axis, level.
Eigen::Isometry3d CameraPose(const Pose2& base, double pan, double mount_height);

/// X_GT: the pose of a tag in its target's frame, libapriltag's tag frame (z into the tag, so
/// z_T points into the body; x_T to the right as seen by a viewer facing the tag; y_T down).
/// The tag's face lies a hair (1 mm) outside the body so it is never hidden by the body itself.
Eigen::Isometry3d TagPoseInTarget(const TargetBody& body, const TagSpec& tag);

/// The four corners of the black border of a tag of `size` (m) in T, in libapriltag's detection
/// order: (-s/2, +s/2), (+s/2, +s/2), (+s/2, -s/2), (-s/2, -s/2) in tag (x, y), z = 0.
std::array<Eigen::Vector3d, 4> TagCornersInTag(double size);

/// Projects a point in C with the pinhole intrinsics (pixel-centre convention). Requires z > 0.
Eigen::Vector2d Project(const CameraIntrinsics& intrinsics, const Eigen::Vector3d& p_C);

}  // namespace vantage::sim
