// Tests of a moving camera's recorded poses (model/camera_trajectory.h) and their CSV files
// (io/camera_trajectory_io.h): interpolation between poses, the ends, validation, and error
// messages naming file, line and column.

#include "vantage/model/camera_trajectory.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/input_error.h"
#include "vantage/core/error.h"
#include "vantage/io/camera_trajectory_io.h"

namespace vantage {
namespace {

using ::testing::HasSubstr;
using vantage::test::InputErrorOf;

Eigen::Isometry3d Pose(double yaw, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = p;
  return X;
}

TEST(CameraTrajectory, PosesBetweenRecordedOnesAreInterpolated) {
  CameraTrajectory t;
  t.poses = {{1.0, Pose(0.0, {0, 0, 1})}, {3.0, Pose(M_PI / 2, {2, 4, 1})}};
  Validate(t, "t");
  const Eigen::Isometry3d mid = *PoseAt(t, 2.0);
  EXPECT_LT((mid.translation() - Eigen::Vector3d(1, 2, 1)).norm(), 1e-12);
  // Slerp: half the turn, at the constant rate.
  EXPECT_NEAR(Eigen::AngleAxisd(mid.linear()).angle(), M_PI / 4, 1e-12);
  const Eigen::Isometry3d quarter = *PoseAt(t, 1.5);
  EXPECT_NEAR(Eigen::AngleAxisd(quarter.linear()).angle(), M_PI / 8, 1e-12);
  EXPECT_TRUE(PoseAt(t, 3.0)->isApprox(t.poses[1].X_WC, 1e-15));
  EXPECT_TRUE(PoseAt(t, 1.0)->isApprox(t.poses[0].X_WC, 1e-15));
  EXPECT_FALSE(PoseAt(t, 0.999).has_value());
  EXPECT_FALSE(PoseAt(t, 3.001).has_value());
  EXPECT_FALSE(PoseAt(t, NAN).has_value());
}

TEST(CameraTrajectory, ValidationNamesThePose) {
  CameraTrajectory t;
  EXPECT_THAT(InputErrorOf([&] { Validate(t, "t"); }), HasSubstr("t: no camera pose"));
  t.poses = {{1.0, Pose(0.0, {0, 0, 1})}, {1.0, Pose(0.1, {0, 0, 1})}};
  EXPECT_THAT(InputErrorOf([&] { Validate(t, "t"); }),
              HasSubstr("t: camera pose 1: time_s 1 is not after the pose before (1)"));
  t.poses[1].time_s = 2.0;
  t.poses[1].X_WC.linear() *= 2.0;
  EXPECT_THAT(InputErrorOf([&] { Validate(t, "t"); }),
              HasSubstr("t: camera pose 1: the rotation is not a rotation"));
}

TEST(CameraTrajectoryCsv, ColumnsByNameAndErrorsByLine) {
  const std::string csv =
      "# from the robot's odometry\n"
      "qw,qx,qy,qz,time_s,x,y,z,extra\n"
      "1,0,0,0,0.0,1.5,2,1.1,a\n"
      "\n"
      "0.70710678,0,0,0.70710678,0.5,2.5,2,1.1,b\n";
  const CameraTrajectory t = ParseCameraTrajectory(csv, "poses.csv");
  ASSERT_EQ(t.poses.size(), 2u);
  EXPECT_EQ(t.poses[1].time_s, 0.5);
  EXPECT_LT((t.poses[1].X_WC.translation() - Eigen::Vector3d(2.5, 2, 1.1)).norm(), 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(t.poses[1].X_WC.linear()).angle(), M_PI / 2, 1e-6);
  const struct {
    std::string csv, message;
  } cases[] = {
      {"time_s,x,y,z,qw,qx,qy\n", "poses.csv:1: qz: missing from the header"},
      {"time_s,x,y,z,qw,qx,qy,qz\n0,1,2,3,1,0,0,0\n0.1,1,2,fast,1,0,0,0\n",
       "poses.csv:3: z: \"fast\" is not a number"},
      {"time_s,x,y,z,qw,qx,qy,qz\n0,1,2,3,1,0,0\n", "poses.csv:2: qz: missing (the line has 7"},
      {"time_s,x,y,z,qw,qx,qy,qz\n0,1,2,3,2,0,0,0\n",
       "poses.csv:2: qw,qx,qy,qz: the quaternion's norm is 2, not 1"},
      {"time_s,x,y,z,qw,qx,qy,qz\n1,1,2,3,1,0,0,0\n0.5,1,2,3,1,0,0,0\n",
       "poses.csv:3: time_s: 0.5 is not after the line before (1)"},
      {"time_s,x,y,z,qw,qx,qy,qz\n", "poses.csv: no camera pose"},
      {"time_s,x,y,z,qw,qx,qy,qz\n0x10,1,2,3,1,0,0,0\n", "poses.csv:2: time_s: \"0x10\" is not"},
  };
  for (const auto& c : cases) {
    EXPECT_THAT(InputErrorOf([&] { ParseCameraTrajectory(c.csv, "poses.csv"); }),
                HasSubstr(c.message))
        << c.csv;
  }
  EXPECT_THAT(InputErrorOf([] { LoadCameraTrajectory("/nonexistent/poses.csv"); }),
              HasSubstr("'/nonexistent/poses.csv' does not exist"));
}

}  // namespace
}  // namespace vantage
