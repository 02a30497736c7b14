#pragma once

/// @file
/// What the renderer draws, and the exact 3-D geometry of targets and tags it draws from.
/// Frames (docs/notation.md): W world (z up), G target (x along its facing direction, z up),
/// T tag (libapriltag: x right, y down, z into the tag), C camera optical (x right, y down,
/// z forward), B robot base, P pan head.

#include <array>
#include <vector>

#include <Eigen/Geometry>

#include "vantage/core/frames.h"
#include "vantage/core/geometry.h"
#include "vantage/model/scenario.h"

namespace vantage::sim {

/// A target as the renderer draws it.
struct RenderTarget {
  int id = 0;                                              ///< target id
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  ///< target pose in W (m)
  TargetBody body;                                         ///< shape, size and tags
};

/// Everything in view. Plain value.
struct RenderScene {
  Region region;                      ///< floor polygon, walls along its boundary, obstacles
  double wall_height = 2.5;           ///< boundary wall height (m); obstacles carry their own
  std::vector<RenderTarget> targets;  ///< the targets
};

/// Projects a point in C with the pinhole intrinsics (pixel-centre convention). Requires z > 0.
Eigen::Vector2d Project(const CameraIntrinsics& intrinsics, const Eigen::Vector3d& p_C);

}  // namespace vantage::sim
