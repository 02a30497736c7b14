#pragma once

/// @file
/// A target's facing from a tag's pose: the first step from "where is the tag?" to "which way is
/// the target looking?", and the evaluation E of the observing camera (eq. 3) computed
/// from that estimate. Frames (docs/notation.md): W world, C camera optical, T tag (libapriltag:
/// z into the tag), G target (x along its facing phi, z up).

#include <Eigen/Geometry>

#include "vantage/core/frames.h"
#include "vantage/core/geometry.h"
#include "vantage/model/scenario.h"
#include "vantage/placement/evaluation.h"

namespace vantage::vision {

/// The target's facing angle phi in W (rad, in (-pi, pi]): the outward normal of the tag (-z_T)
/// expressed in W, taken on the floor plane, turned back by the face's direction.
/// @param X_WC camera pose in W (from the robot pose, pan and mount); @param X_CT tag pose in C.
/// @throws InputError when the tag normal is vertical (no heading on the floor).
double FacingFromTag(const Eigen::Isometry3d& X_WC, const Eigen::Isometry3d& X_CT, Face face);

/// The tag's yaw relative to the camera (rad): the angle of the tag's outward normal about the
/// camera's vertical (y) axis, 0 when the tag faces the camera squarely, positive when the tag
/// turns toward the camera's +x (its right in the image).
double RelativeYaw(const Eigen::Isometry3d& X_CT);

/// The evaluation E (eq. 3) of a camera at p_WC for a target estimated at p_WG with facing phi.
double EvaluationFromEstimate(const Vector2& p_WC, const Vector2& p_WG, double phi,
                              const EvaluationParams& params);

}  // namespace vantage::vision
