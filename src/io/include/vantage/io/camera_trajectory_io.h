#pragma once

/// @file
/// Camera trajectories as CSV files: one header line naming the columns, then one pose a line,
///
///     time_s,x,y,z,qw,qx,qy,qz
///     0.0,1.5,2.0,1.1,0.5,-0.5,0.5,-0.5
///
/// time_s on the footage's clock (s; the frames' time_s of `vantage footage`), the camera's
/// position in the world (m) and its orientation as a unit quaternion (w first), X_WC with the
/// camera frame C of docs/notation.md (x right, y down, z forward). Columns may come in any
/// order; other columns are ignored; blank lines and lines starting with '#' are skipped.

#include <string>

#include "vantage/model/camera_trajectory.h"

namespace vantage {

/// Parses a camera trajectory CSV (see the file comment). `source` names it in messages.
/// @throws InputError "<source>:<line>: <column>: <problem>" for a missing column, a value that
/// is not a decimal number, a quaternion whose norm is not 1 (to 1e-3; it is then normalised),
/// times that do not increase, or no pose.
CameraTrajectory ParseCameraTrajectory(const std::string& csv_text, const std::string& source);

/// Reads a file and parses it as ParseCameraTrajectory.
/// @throws InputError when the file cannot be read, or as ParseCameraTrajectory.
CameraTrajectory LoadCameraTrajectory(const std::string& path);

}  // namespace vantage
