#pragma once

/// @file
/// The project's fixed geometry, written once: a target standing on the floor, a camera on a
/// robot's pan head, and the corners of a tag (the tags on a body: vantage/model/body_frames.h).
/// The renderer draws from these, the vision module estimates with them and the servo controllers
/// aim with them. Frames (docs/notation.md): W world (z up), G target (x along its facing
/// direction, z up), T tag (libapriltag: x right, y down, z into the tag), C camera optical (x
/// right, y down, z forward), B robot base, P pan head.

#include <array>

#include <Eigen/Geometry>

#include "vantage/core/geometry.h"

namespace vantage {

/// X_WG for a target standing on the floor at planar pose (x, y, phi).
Eigen::Isometry3d TargetPose(const Pose2& X_WG);

/// X_WC of a robot camera: base at planar pose (x, y, theta) on the floor, pan head turned by
/// `pan` (rad, counter-clockwise about z, relative to the base), optical centre at
/// `mount_height` (m) on the pan axis, looking along the pan head's x axis, level.
Eigen::Isometry3d CameraPose(const Pose2& base, double pan, double mount_height);

/// The four corners of the black border of a tag of `size` (m, across the black border,
/// libapriltag's "tagsize") in T, in libapriltag's detection order, which is also the order
/// OpenCV's SOLVEPNP_IPPE_SQUARE requires: (-s/2, +s/2, 0), (+s/2, +s/2, 0), (+s/2, -s/2, 0),
/// (-s/2, -s/2, 0) (m).
std::array<Eigen::Vector3d, 4> TagCornersInTag(double size);

}  // namespace vantage
