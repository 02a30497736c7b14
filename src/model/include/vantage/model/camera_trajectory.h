#pragma once

/// @file
/// The poses of a moving camera over time, as recorded beside footage (a robot's odometry, a
/// motion-capture system): X_WC, the camera frame C (x right, y down, z forward) in the world W,
/// at increasing times.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace vantage {

/// One recorded camera pose.
struct TimedCameraPose {
  double time_s = 0.0;  ///< when (s), on the footage's clock
  /// The camera in the world: rotation (orthonormal) and position (m).
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
};

/// A camera's poses in time order. Plain value; Validate before use.
struct CameraTrajectory {
  std::vector<TimedCameraPose> poses;  ///< at strictly increasing times
};

/// @throws InputError naming `source` and the pose's index unless there is at least one pose,
/// times are finite and strictly increasing, positions finite and rotations orthonormal (to
/// 1e-6).
void Validate(const CameraTrajectory& trajectory, const std::string& source);

/// The camera's pose at `time_s`: between two recorded poses, the position interpolated
/// linearly and the rotation by spherical linear interpolation (the constant angular velocity
/// path between them); at a recorded time, that pose. Nothing before the first or after the
/// last recorded time: the camera's motion there is unknown.
std::optional<Eigen::Isometry3d> PoseAt(const CameraTrajectory& trajectory, double time_s);

}  // namespace vantage
