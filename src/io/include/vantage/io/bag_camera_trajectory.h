#pragma once

/// @file
/// A camera's trajectory from the poses a ROS 2 bag records beside its images (docs/rosbag.md,
/// "Camera poses from the bag"): a pose topic (nav_msgs/msg/Odometry,
/// geometry_msgs/msg/PoseStamped, PoseWithCovarianceStamped, TransformStamped or
/// tf2_msgs/msg/TFMessage) and the bag's /tf_static, joined in a FrameTree and looked up from the
/// world frame W to the camera's optical frame C (vantage's camera frame: x right, y down,
/// z forward, ROS's *_optical_frame).

#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "vantage/model/camera_trajectory.h"

namespace vantage {

/// Which poses of a bag make the camera's trajectory, and in which frames.
struct BagPoseOptions {
  std::string pose_topic;  ///< the topic of the body's (or the frames') poses
  /// The camera's optical frame; empty: the header.frame_id of the first message on
  /// `image_topic`.
  std::string camera_frame;
  std::string image_topic;  ///< the camera's image topic, for `camera_frame` when it is empty
  /// The world frame W; empty: the parent frame (header.frame_id) of the first pose message for
  /// the pose types, the root of the camera frame's tree for TFMessage.
  std::string world_frame;
  /// X_BC, the camera C on the body B whose pose the topic gives (m; a unit rotation). It
  /// replaces /tf_static's parent of C. Without it: /tf_static's path from B to C, and for
  /// PoseStamped and PoseWithCovarianceStamped (whose pose is of an unnamed body, named in the
  /// tree after the topic) the identity: the pose is then the camera's optical frame.
  std::optional<Eigen::Isometry3d> X_BC;
};

/// X_WC at each sample time of the dynamic edges on the path from W to C (s since the epoch,
/// the header stamps as 1e-9 * nanoseconds, the log time for a zero stamp: the clock of the
/// bag's image frames), skipping times at which another dynamic edge on the path has no pose.
/// @throws InputError of one line naming the bag and the topic: a pose topic (or image topic) the
/// bag does not have, a topic whose type is not a pose type, a camera mount with a TFMessage
/// topic, no camera frame (an empty frame_id and no `camera_frame`), no path from the world to
/// the camera frame (listing the frames known), no pose on the path, or as BagReader and
/// DecodeFramePoses.
CameraTrajectory CameraTrajectoryFromBag(const std::string& bag_path,
                                         const BagPoseOptions& options);

}  // namespace vantage
