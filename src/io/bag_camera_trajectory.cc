#include "vantage/io/bag_camera_trajectory.h"

#include <algorithm>
#include <cstdint>
#include <vector>

#include "vantage/core/error.h"
#include "vantage/io/ros_messages.h"
#include "vantage/io/rosbag.h"
#include "vantage/model/frame_tree.h"

namespace vantage {
namespace {

constexpr const char* kTfStatic = "/tf_static";
constexpr const char* kTfMessage = "tf2_msgs/msg/TFMessage";

const BagTopic* FindTopic(const BagInfo& info, const std::string& name) {
  const auto it = std::find_if(info.topics.begin(), info.topics.end(),
                               [&](const BagTopic& t) { return t.name == name; });
  return it == info.topics.end() ? nullptr : &*it;
}

std::string Joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
  return text.empty() ? "none" : text;
}

// PoseStamped and PoseWithCovarianceStamped say whose pose they are only through their topic.
bool HasUnnamedBody(const std::string& type) {
  return type == "geometry_msgs/msg/PoseStamped" ||
         type == "geometry_msgs/msg/PoseWithCovarianceStamped";
}

// The same clock as the bag's frames (frame_source.cc): equal stamps give equal doubles, so a
// frame finds the pose recorded at its own stamp exactly.
double StampSeconds(const RosTime& stamp, std::int64_t log_time_ns) {
  const std::int64_t ns = TimeNanoseconds(stamp);
  return 1e-9 * static_cast<double>(ns != 0 ? ns : log_time_ns);
}

// The header frame_id of the first message on the image topic.
std::string FirstImageFrame(const std::string& bag_path, const std::string& image_topic) {
  VANTAGE_THROW_UNLESS(
      !image_topic.empty(),
      "bag '" << bag_path << "': no camera frame given and no image topic to take it from");
  BagReader reader(bag_path, {image_topic});
  const std::optional<BagMessage> message = reader.Next();
  VANTAGE_THROW_UNLESS(message.has_value(), "bag '"
                                                << bag_path << "': topic " << image_topic
                                                << " has no message to take the camera frame from");
  const RosHeader header = DecodeHeader(message->data, image_topic + " message 0");
  VANTAGE_THROW_UNLESS(!header.frame_id.empty(),
                       "bag '" << bag_path << "': the first message on " << image_topic
                               << " has an empty frame_id, and no camera frame was given");
  return header.frame_id;
}

// The frame tree of the pose topic and /tf_static, and what the pose topic says of its frames.
struct BagFrames {
  FrameTree tree;
  std::string first_parent;  // the first pose message's header.frame_id
  std::string body;          // the frame whose pose the topic gives (its first child_frame_id)
  long pose_count = 0;       // the poses the topic gave
};

// The pose topic's messages and /tf_static's into a tree; `mounted`: the camera is held by a
// mount (given, or the identity of an unnamed body), not by /tf_static.
BagFrames ReadFrames(BagReader& reader, const std::string& bag_path, const BagTopic& pose_topic,
                     const std::string& camera_frame, bool mounted) {
  const BagTopic* tf_static = FindTopic(reader.Info(), kTfStatic);
  std::vector<std::string> topics{pose_topic.name};
  if (tf_static && tf_static->name != pose_topic.name) topics.push_back(kTfStatic);
  reader.Select(topics);
  const bool unnamed_body = HasUnnamedBody(pose_topic.type);
  BagFrames frames;
  if (unnamed_body) frames.body = pose_topic.name;
  long index = 0, static_index = 0;  // each topic's messages, for the errors
  while (const std::optional<BagMessage> m = reader.Next()) {
    const bool is_static = m->topic == kTfStatic && m->topic != pose_topic.name;
    const std::string source = "bag '" + bag_path + "' " + m->topic + " message " +
                               std::to_string(is_static ? static_index++ : index++);
    const std::string& type = is_static ? tf_static->type : pose_topic.type;
    for (const RosFramePose& pose : DecodeFramePoses(m->data, type, source)) {
      const std::string child = unnamed_body && !is_static ? pose_topic.name : pose.child_frame_id;
      // The mount replaces whatever /tf_static says holds the camera.
      if (is_static && mounted && child == camera_frame) continue;
      try {
        if (is_static) {
          AddStaticTransform(frames.tree, pose.header.frame_id, child, pose.X_PB);
          continue;
        }
        if (frames.pose_count++ == 0) frames.first_parent = pose.header.frame_id;
        if (frames.body.empty()) frames.body = child;
        AddDynamicTransform(frames.tree, pose.header.frame_id, child,
                            StampSeconds(pose.header.stamp, m->log_time_ns), pose.X_PB);
      } catch (const InputError& e) {
        VANTAGE_THROW(source << ": " << e.what());
      }
    }
  }
  return frames;
}

}  // namespace

CameraTrajectory CameraTrajectoryFromBag(const std::string& bag_path,
                                         const BagPoseOptions& options) {
  const std::string where = "bag '" + bag_path + "' topic " + options.pose_topic;
  BagReader reader(bag_path);  // opened once: an MCAP file is scanned when opened
  const BagTopic* topic = FindTopic(reader.Info(), options.pose_topic);
  VANTAGE_THROW_UNLESS(topic != nullptr, where << ": no such topic");
  VANTAGE_THROW_UNLESS(IsFramePoseType(topic->type),
                       where << ": type " << topic->type
                             << " is not a pose type (nav_msgs/msg/Odometry, "
                                "geometry_msgs/msg/PoseStamped, PoseWithCovarianceStamped, "
                                "TransformStamped, tf2_msgs/msg/TFMessage)");
  const bool tf = topic->type == kTfMessage;
  VANTAGE_THROW_UNLESS(!tf || !options.X_BC,
                       where << ": a camera mount cannot be given with a " << kTfMessage
                             << " topic (the camera's frame is in the tf tree)");
  const bool unnamed_body = HasUnnamedBody(topic->type);
  std::string camera = options.camera_frame;
  // An unnamed body's camera is only ever reached through its mount, so its name is free.
  if (camera.empty() && unnamed_body) camera = options.pose_topic + " camera";
  if (camera.empty()) camera = FirstImageFrame(bag_path, options.image_topic);

  const bool mounted = unnamed_body || options.X_BC.has_value();
  BagFrames frames = ReadFrames(reader, bag_path, *topic, camera, mounted);
  VANTAGE_THROW_UNLESS(frames.pose_count > 0, where << ": no pose message");
  if (mounted) {
    AddStaticTransform(frames.tree, frames.body, camera,
                       options.X_BC.value_or(Eigen::Isometry3d::Identity()));
  }
  const std::string world = !options.world_frame.empty() ? options.world_frame
                            : tf                         ? RootOf(frames.tree, camera)
                                                         : frames.first_parent;
  VANTAGE_THROW_UNLESS(AreConnected(frames.tree, world, camera),
                       where << ": no path from world frame '" << world << "' to camera frame '"
                             << camera << "' (frames known: " << Joined(FrameNames(frames.tree))
                             << ")");
  CameraTrajectory trajectory;
  for (double t : DynamicSampleTimes(frames.tree, world, camera)) {
    if (const std::optional<Eigen::Isometry3d> X_WC =
            LookupTransform(frames.tree, world, camera, t))
      trajectory.poses.push_back(TimedCameraPose{t, *X_WC});
  }
  VANTAGE_THROW_UNLESS(!trajectory.poses.empty(),
                       where << ": no camera pose on the path from '" << world << "' to '" << camera
                             << "' (it has no dynamic edge with samples)");
  Validate(trajectory, where);
  return trajectory;
}

}  // namespace vantage
