// Tests of the pose messages (io/ros_messages.h: DecodeFramePoses) and of a camera's trajectory
// from a bag's pose topic and /tf_static (io/bag_camera_trajectory.h): every pose type round
// trips in both CDR byte orders, bad quaternions are named with their values, and the trajectory
// is the composition of the bag's frames, with the message of each kind of bad input.

#include "vantage/io/bag_camera_trajectory.h"

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/input_error.h"
#include "support/rosbag_writer.h"
#include "support/temp_folder.h"
#include "vantage/core/error.h"
#include "vantage/io/ros_messages.h"

namespace vantage {
namespace {

namespace fs = std::filesystem;
using test::InputErrorOf;
using ::testing::HasSubstr;

Eigen::Isometry3d Pose(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  X.translation() = p;
  return X;
}

double MaxDifference(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

RosFramePose FramePose(const std::string& parent, const std::string& child, std::int32_t sec,
                       std::uint32_t nanosec, const Eigen::Isometry3d& X_PB) {
  RosFramePose pose;
  pose.header.stamp = {sec, nanosec};
  pose.header.frame_id = parent;
  pose.child_frame_id = child;
  pose.X_PB = X_PB;
  return pose;
}

void ExpectSame(const RosFramePose& got, const RosFramePose& want) {
  EXPECT_EQ(got.header.stamp.sec, want.header.stamp.sec);
  EXPECT_EQ(got.header.stamp.nanosec, want.header.stamp.nanosec);
  EXPECT_EQ(got.header.frame_id, want.header.frame_id);
  EXPECT_EQ(got.child_frame_id, want.child_frame_id);
  EXPECT_LT(MaxDifference(got.X_PB, want.X_PB), 1e-15);
}

TEST(FramePoses, EveryTypeRoundTripsInBothByteOrders) {
  const RosFramePose odom =
      FramePose("odom", "base_link", 1700000000, 123456789, Pose({1, 2, 3}, 0.7, {1, -2, 0.5}));
  const RosFramePose tf =
      FramePose("base_link", "camera", 17, 5, Pose({0, -1, 3}, -2.5, {0.1, 0.2, 0.3}));
  for (const bool little : {true, false}) {
    SCOPED_TRACE(little ? "CDR_LE" : "CDR_BE");
    auto poses = DecodeFramePoses(test::EncodeOdometry(odom, little), "nav_msgs/msg/Odometry", "o");
    ASSERT_EQ(poses.size(), 1u);
    ExpectSame(poses[0], odom);
    RosFramePose unnamed = odom;
    unnamed.child_frame_id.clear();
    poses = DecodeFramePoses(test::EncodePoseStamped(odom, false, little),
                             "geometry_msgs/msg/PoseStamped", "p");
    ASSERT_EQ(poses.size(), 1u);
    ExpectSame(poses[0], unnamed);
    poses = DecodeFramePoses(test::EncodePoseStamped(odom, true, little),
                             "geometry_msgs/msg/PoseWithCovarianceStamped", "c");
    ASSERT_EQ(poses.size(), 1u);
    ExpectSame(poses[0], unnamed);
    poses = DecodeFramePoses(test::EncodeTransformStamped(tf, little),
                             "geometry_msgs/msg/TransformStamped", "t");
    ASSERT_EQ(poses.size(), 1u);
    ExpectSame(poses[0], tf);
    // The second element starts at an offset that is not a multiple of 8 before its doubles
    // are aligned: "odom" and "base_link" make different padding than "base_link", "camera".
    poses =
        DecodeFramePoses(test::EncodeTFMessage({odom, tf}, little), "tf2_msgs/msg/TFMessage", "m");
    ASSERT_EQ(poses.size(), 2u);
    ExpectSame(poses[0], odom);
    ExpectSame(poses[1], tf);
    EXPECT_TRUE(
        DecodeFramePoses(test::EncodeTFMessage({}, little), "tf2_msgs/msg/TFMessage", "m").empty());
  }
}

TEST(FramePoses, QuaternionsNearUnitAreNormalisedOthersNamed) {
  const RosFramePose odom = FramePose("odom", "base", 1, 0, Eigen::Isometry3d::Identity());
  const Eigen::Vector4d near(0.0, 0.0, 0.6, 0.8 * (1.0 + 4e-4));  // norm 1.00026
  const auto poses =
      DecodeFramePoses(test::EncodeOdometry(odom, true, &near), "nav_msgs/msg/Odometry", "o");
  const Eigen::Matrix3d R = poses.at(0).X_PB.linear();
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  const Eigen::Vector4d zero(0, 0, 0, 0), far(0, 0, 0.6, 0.81), nan(NAN, 0, 0, 1);
  EXPECT_EQ(InputErrorOf([&] {
              DecodeFramePoses(test::EncodeOdometry(odom, true, &zero), "nav_msgs/msg/Odometry",
                               "bag.db3 /odom message 3");
            }),
            "bag.db3 /odom message 3: pose quaternion (x 0, y 0, z 0, w 0) has norm 0, not 1 (to "
            "0.001)");
  EXPECT_THAT(InputErrorOf([&] {
                DecodeFramePoses(test::EncodeOdometry(odom, true, &far), "nav_msgs/msg/Odometry",
                                 "o");
              }),
              HasSubstr("o: pose quaternion (x 0, y 0, z 0.6, w 0.81) has norm 1.00802"));
  EXPECT_THAT(InputErrorOf([&] {
                DecodeFramePoses(test::EncodeOdometry(odom, true, &nan), "nav_msgs/msg/Odometry",
                                 "o");
              }),
              HasSubstr("o: pose quaternion (x nan, y 0, z 0, w 1)"));
}

TEST(FramePoses, UnknownTypesAndShortPayloadsAreNamed) {
  const RosFramePose odom = FramePose("odom", "base", 1, 0, Eigen::Isometry3d::Identity());
  EXPECT_FALSE(IsFramePoseType("sensor_msgs/msg/Image"));
  EXPECT_TRUE(IsFramePoseType("tf2_msgs/msg/TFMessage"));
  EXPECT_EQ(InputErrorOf(
                [&] { DecodeFramePoses(test::EncodeOdometry(odom), "sensor_msgs/msg/Imu", "s"); }),
            "s: message type 'sensor_msgs/msg/Imu' is not a pose type (nav_msgs/msg/Odometry, "
            "geometry_msgs/msg/PoseStamped, geometry_msgs/msg/PoseWithCovarianceStamped, "
            "geometry_msgs/msg/TransformStamped, tf2_msgs/msg/TFMessage)");
  std::vector<std::uint8_t> cut = test::EncodeTransformStamped(odom);
  cut.resize(cut.size() - 3);
  EXPECT_THAT(
      InputErrorOf([&] { DecodeFramePoses(cut, "geometry_msgs/msg/TransformStamped", "t"); }),
      HasSubstr("t: CDR message of"));
  std::vector<std::uint8_t> absurd = {0, 1, 0, 0, 0xff, 0xff, 0xff, 0x7f};
  EXPECT_THAT(InputErrorOf([&] { DecodeFramePoses(absurd, "tf2_msgs/msg/TFMessage", "m"); }),
              HasSubstr("m: transforms declares 2147483647 transforms in a message of 8 bytes"));
}

// ---- Trajectories from bags

fs::path TempFolder() { return test::FreshTestFolder("vantage_bag_poses_test"); }

struct Message {
  std::string topic;
  std::vector<std::uint8_t> cdr;
};

// A sqlite3 bag of `messages` on `topics` (name, type), log times 1 ms apart.
std::string WriteBag(const fs::path& folder,
                     const std::vector<std::pair<std::string, std::string>>& topics,
                     const std::vector<Message>& messages) {
  const std::string path = (folder / "poses.db3").string();
  test::SqliteBagWriter bag(path);
  std::map<std::string, int> id;
  for (const auto& [name, type] : topics) id[name] = bag.AddTopic(name, type);
  for (std::size_t i = 0; i < messages.size(); ++i) {
    bag.Write(id.at(messages[i].topic), 1'700'000'000'000'000'000 + 1'000'000 * std::int64_t(i),
              messages[i].cdr);
  }
  return path;
}

// odom -> base_link from /odom at 10 and 10.5 s, base_link -> mount -> camera_optical_frame on
// /tf_static, and an image on /cam/image_raw in camera_optical_frame.
struct OdometryBag {
  Eigen::Isometry3d X_OB0 = Pose({0, 0, 1}, 0.2, {1, 2, 0});
  Eigen::Isometry3d X_OB1 = Pose({0, 0, 1}, 0.6, {2, 2.5, 0});
  Eigen::Isometry3d X_BM = Pose({0, 0, 1}, 0.1, {0.2, 0, 0.5});
  Eigen::Isometry3d X_MC = Pose({1, -1, 1}, 2.0 * M_PI / 3.0, {0.05, 0, 0});  // optical axes
  std::vector<Message> messages;
  std::vector<std::pair<std::string, std::string>> topics = {
      {"/odom", "nav_msgs/msg/Odometry"},
      {"/tf_static", "tf2_msgs/msg/TFMessage"},
      {"/cam/image_raw", "sensor_msgs/msg/Image"}};
  OdometryBag() {
    RosImage image;
    image.header = {{10, 0}, "camera_optical_frame"};
    messages.push_back({"/cam/image_raw", test::EncodeImage(image)});
    messages.push_back({"/tf_static", test::EncodeTFMessage(
                                          {FramePose("base_link", "mount", 0, 0, X_BM),
                                           FramePose("mount", "camera_optical_frame", 0, 0, X_MC)},
                                          false)});
    messages.push_back(
        {"/odom", test::EncodeOdometry(FramePose("odom", "base_link", 10, 0, X_OB0))});
    messages.push_back(
        {"/odom", test::EncodeOdometry(FramePose("odom", "base_link", 10, 500000000, X_OB1))});
  }
};

TEST(BagCameraTrajectory, OdometryAndTfStaticComposeToTheCamera) {
  const OdometryBag b;
  const std::string bag = WriteBag(TempFolder(), b.topics, b.messages);
  BagPoseOptions options;
  options.pose_topic = "/odom";
  options.image_topic = "/cam/image_raw";
  const CameraTrajectory trajectory = CameraTrajectoryFromBag(bag, options);
  ASSERT_EQ(trajectory.poses.size(), 2u);
  EXPECT_EQ(trajectory.poses[0].time_s, 10.0);
  EXPECT_EQ(trajectory.poses[1].time_s, 1e-9 * 10'500'000'000.0);
  EXPECT_LT(MaxDifference(trajectory.poses[0].X_WC, b.X_OB0 * b.X_BM * b.X_MC), 1e-12);
  EXPECT_LT(MaxDifference(trajectory.poses[1].X_WC, b.X_OB1 * b.X_BM * b.X_MC), 1e-12);
  // A mount replaces /tf_static's path to the camera.
  const Eigen::Isometry3d X_BC = Pose({1, 1, 1}, 1.0, {0.3, 0.1, 0.2});
  options.X_BC = X_BC;
  const CameraTrajectory mounted = CameraTrajectoryFromBag(bag, options);
  ASSERT_EQ(mounted.poses.size(), 2u);
  EXPECT_LT(MaxDifference(mounted.poses[1].X_WC, b.X_OB1 * X_BC), 1e-12);
  // The world and camera frames named: the camera in base_link is static, no pose on the path.
  options.X_BC.reset();
  options.world_frame = "mount";
  options.camera_frame = "camera_optical_frame";
  EXPECT_EQ(InputErrorOf([&] { CameraTrajectoryFromBag(bag, options); }),
            "bag '" + bag +
                "' topic /odom: no camera pose on the path from 'mount' to "
                "'camera_optical_frame' (it has no dynamic edge with samples)");
  options.world_frame = "map";
  EXPECT_EQ(InputErrorOf([&] { CameraTrajectoryFromBag(bag, options); }),
            "bag '" + bag +
                "' topic /odom: no path from world frame 'map' to camera frame "
                "'camera_optical_frame' (frames known: base_link, camera_optical_frame, mount, "
                "odom)");
}

TEST(BagCameraTrajectory, PoseStampedIsTheCameraOrItsMount) {
  const fs::path folder = TempFolder();
  const Eigen::Isometry3d X_WB = Pose({0, 1, 1}, 0.4, {3, 1, 1.5});
  const std::string bag =
      WriteBag(folder,
               {{"/cam/pose", "geometry_msgs/msg/PoseWithCovarianceStamped"},
                {"/pose", "geometry_msgs/msg/PoseStamped"}},
               {{"/cam/pose", test::EncodePoseStamped(FramePose("map", "", 5, 0, X_WB), true)},
                {"/pose", test::EncodePoseStamped(FramePose("map", "", 5, 0, X_WB), false)}});
  BagPoseOptions options;
  for (const char* topic : {"/cam/pose", "/pose"}) {
    options.pose_topic = topic;
    options.X_BC.reset();
    const CameraTrajectory camera = CameraTrajectoryFromBag(bag, options);
    ASSERT_EQ(camera.poses.size(), 1u);
    EXPECT_EQ(camera.poses[0].time_s, 5.0);
    EXPECT_LT(MaxDifference(camera.poses[0].X_WC, X_WB), 1e-15);
    const Eigen::Isometry3d X_BC = Pose({0, 0, 1}, -1.0, {0.1, 0.2, 0.3});
    options.X_BC = X_BC;
    EXPECT_LT(MaxDifference(CameraTrajectoryFromBag(bag, options).poses.at(0).X_WC, X_WB * X_BC),
              1e-12);
  }
}

TEST(BagCameraTrajectory, TfTopicsGiveTheCameraInTheRootOfItsTree) {
  const fs::path folder = TempFolder();
  const Eigen::Isometry3d X_MO = Pose({0, 0, 1}, 1.0, {5, 0, 0});
  const Eigen::Isometry3d X_OB = Pose({0, 0, 1}, -0.3, {1, 1, 0});
  const Eigen::Isometry3d X_BC = Pose({1, 0, 0}, -M_PI / 2, {0, 0, 1});
  const std::string bag = WriteBag(
      folder, {{"/tf", "tf2_msgs/msg/TFMessage"}, {"/tf_static", "tf2_msgs/msg/TFMessage"}},
      {{"/tf_static", test::EncodeTFMessage({FramePose("base", "cam", 0, 0, X_BC)})},
       {"/tf", test::EncodeTFMessage({FramePose("map", "odom", 20, 0, X_MO),
                                      FramePose("odom", "base", 20, 0, X_OB)})},
       {"/tf", test::EncodeTFMessage({FramePose("map", "odom", 21, 0, X_MO)})},
       {"/tf", test::EncodeTFMessage({FramePose("odom", "base", 22, 0, X_OB)})}});
  BagPoseOptions options;
  options.pose_topic = "/tf";
  options.camera_frame = "cam";
  const CameraTrajectory trajectory = CameraTrajectoryFromBag(bag, options);
  // 22 s is beyond map -> odom's samples, so only 20 and 21 s have a pose on the whole path.
  ASSERT_EQ(trajectory.poses.size(), 2u);
  EXPECT_EQ(trajectory.poses[1].time_s, 21.0);
  EXPECT_LT(MaxDifference(trajectory.poses[1].X_WC, X_MO * X_OB * X_BC), 1e-12);
  options.X_BC = Eigen::Isometry3d::Identity();
  EXPECT_EQ(InputErrorOf([&] { CameraTrajectoryFromBag(bag, options); }),
            "bag '" + bag +
                "' topic /tf: a camera mount cannot be given with a tf2_msgs/msg/TFMessage topic "
                "(the camera's frame is in the tf tree)");
}

TEST(BagCameraTrajectory, BadTopicsAreNamed) {
  const OdometryBag b;
  const fs::path folder = TempFolder();
  const std::string bag = WriteBag(folder, b.topics, b.messages);
  BagPoseOptions options;
  options.image_topic = "/cam/image_raw";
  options.pose_topic = "/nothing";
  EXPECT_EQ(InputErrorOf([&] { CameraTrajectoryFromBag(bag, options); }),
            "bag '" + bag + "' topic /nothing: no such topic");
  options.pose_topic = "/empty";
  fs::create_directories(folder / "empty");
  const std::string empty =
      WriteBag(folder / "empty", {{"/empty", "geometry_msgs/msg/PoseStamped"}}, {});
  EXPECT_EQ(InputErrorOf([&] { CameraTrajectoryFromBag(empty, options); }),
            "bag '" + empty + "' topic /empty: no pose message");
  options.pose_topic = "/cam/image_raw";
  EXPECT_EQ(InputErrorOf([&] { CameraTrajectoryFromBag(bag, options); }),
            "bag '" + bag +
                "' topic /cam/image_raw: type sensor_msgs/msg/Image is not a pose type "
                "(nav_msgs/msg/Odometry, geometry_msgs/msg/PoseStamped, "
                "PoseWithCovarianceStamped, TransformStamped, tf2_msgs/msg/TFMessage)");
}

}  // namespace
}  // namespace vantage
