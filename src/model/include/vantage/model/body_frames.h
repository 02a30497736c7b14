#pragma once

/// @file
/// Where the tags stand on a target's body (frames: docs/notation.md; G target, T tag).

#include <Eigen/Geometry>

#include "vantage/model/scenario.h"

namespace vantage {

/// The direction (rad, counter-clockwise from G's x) of a face's outward normal: front 0, left
/// pi/2, back pi, right -pi/2.
double FaceDirection(Face face);

/// X_GT: the pose of a tag in its target's frame, libapriltag's tag frame (z into the tag, so
/// z_T points into the body; x_T to the right as seen by a viewer facing the tag; y_T down).
/// The tag's face lies a hair (1 mm) outside the body so it is never hidden by the body itself.
Eigen::Isometry3d TagPoseInTarget(const TargetBody& body, const TagSpec& tag);

/// X_GT for an upright tag centred at p_G (m) whose outward normal is n_G: its y axis points as
/// close to down (-z_G) as the tag's plane allows. Returns false (and leaves X_GT unchanged) when
/// the normal is (nearly) vertical, where an upright tag is undefined.
bool UprightTagPose(const Eigen::Vector3d& p_G, const Eigen::Vector3d& n_G,
                    Eigen::Isometry3d& X_GT);

/// A wall tag as the renderer draws it and vision knows it: a plate 2 cm thick, 2.5 tag sizes
/// wide (the widest family's white border fits), from the floor to 1.25 tag sizes above the
/// tag's centre, its front tag the wall tag, standing at
/// X_WV so that its front face passes through the spec's p_W. Plain value.
struct WallTagPlate {
  TargetBody body;  ///< the plate and its one front tag
  Pose2 X_WV;       ///< the plate's frame V in W (m, rad)
};
WallTagPlate WallTagPlateOf(const WallTagSpec& tag);

/// Distance (m) from the point p_W on the floor to the footprint of `body` standing at X_WG (its
/// box rotated by the facing, or its disc); 0 inside.
double FootprintDistance(const TargetBody& body, const Pose2& X_WG, const Vector2& p_W);

/// Radius (m) of the smallest disc about G's origin holding the body's footprint: the half
/// diagonal of a box, the radius of a cylinder.
double FootprintRadius(const TargetBody& body);

}  // namespace vantage
