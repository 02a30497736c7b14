// Tests of the frame tree (model/frame_tree.h): chains of static and dynamic edges composed
// against isometries composed by hand, interpolation between samples, frames in different trees,
// a second parent and cycles refused.

#include "vantage/model/frame_tree.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/input_error.h"
#include "vantage/core/error.h"

namespace vantage {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using vantage::test::InputErrorOf;

Eigen::Isometry3d Pose(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  X.translation() = p;
  return X;
}

void ExpectNear(const Eigen::Isometry3d& actual, const Eigen::Isometry3d& expected, double tol) {
  EXPECT_LE((actual.matrix() - expected.matrix()).cwiseAbs().maxCoeff(), tol)
      << "actual\n"
      << actual.matrix() << "\nexpected\n"
      << expected.matrix();
}

// world -> odom (static), odom -> base (dynamic), base -> mount -> camera (static), and a second
// branch world -> marker (static).
struct Robot {
  Eigen::Isometry3d X_WO = Pose({0, 0, 1}, 0.3, {1, 2, 0});
  Eigen::Isometry3d X_OB0 = Pose({0, 0, 1}, 0.1, {0.5, 0, 0});
  Eigen::Isometry3d X_OB1 = Pose({0, 0, 1}, 0.5, {1.5, 1, 0});
  Eigen::Isometry3d X_BM = Pose({0, 1, 0}, -0.2, {0.1, 0, 0.4});
  Eigen::Isometry3d X_MC = Pose({1, -1, 1}, 2.0, {0, 0.05, 0});
  Eigen::Isometry3d X_WK = Pose({1, 0, 0}, 0.7, {-3, 4, 1});
  FrameTree tree;
  Robot() {
    AddStaticTransform(tree, "world", "odom", X_WO);
    AddDynamicTransform(tree, "odom", "base", 11.0, X_OB1);  // out of order on purpose
    AddDynamicTransform(tree, "odom", "base", 10.0, X_OB0);
    AddStaticTransform(tree, "base", "mount", X_BM);
    AddStaticTransform(tree, "mount", "camera", X_MC);
    AddStaticTransform(tree, "world", "marker", X_WK);
  }
};

TEST(FrameTree, ChainsComposeAsByHand) {
  const Robot r;
  const auto X_WC = LookupTransform(r.tree, "world", "camera", 10.0);
  ASSERT_TRUE(X_WC);
  ExpectNear(*X_WC, r.X_WO * r.X_OB0 * r.X_BM * r.X_MC, 1e-12);
  const auto X_CW = LookupTransform(r.tree, "camera", "world", 11.0);
  ASSERT_TRUE(X_CW);
  ExpectNear(*X_CW, (r.X_WO * r.X_OB1 * r.X_BM * r.X_MC).inverse(), 1e-12);
  // Across branches: up from the camera to world, down to the marker.
  const auto X_CK = LookupTransform(r.tree, "camera", "marker", 11.0);
  ASSERT_TRUE(X_CK);
  ExpectNear(*X_CK, (r.X_WO * r.X_OB1 * r.X_BM * r.X_MC).inverse() * r.X_WK, 1e-12);
  // Static paths need no time: any time gives them.
  const auto X_BC = LookupTransform(r.tree, "base", "camera", -1e9);
  ASSERT_TRUE(X_BC);
  ExpectNear(*X_BC, r.X_BM * r.X_MC, 1e-12);
  ExpectNear(*LookupTransform(r.tree, "mount", "mount", 0.0), Eigen::Isometry3d::Identity(), 0.0);
}

TEST(FrameTree, DynamicEdgesAreInterpolatedBetweenSamples) {
  const Robot r;
  const auto X_OB = LookupTransform(r.tree, "odom", "base", 10.5);
  ASSERT_TRUE(X_OB);
  // Halfway: the mean position, and the yaw halfway from 0.1 to 0.5 rad about the same axis.
  ExpectNear(*X_OB, Pose({0, 0, 1}, 0.3, {1.0, 0.5, 0}), 1e-12);
  const auto X_WC = LookupTransform(r.tree, "world", "camera", 10.25);
  ASSERT_TRUE(X_WC);
  ExpectNear(*X_WC, r.X_WO * Pose({0, 0, 1}, 0.2, {0.75, 0.25, 0}) * r.X_BM * r.X_MC, 1e-12);
  // Outside the samples the dynamic edge has no pose, and neither has the path through it.
  EXPECT_FALSE(LookupTransform(r.tree, "world", "camera", 9.999));
  EXPECT_FALSE(LookupTransform(r.tree, "world", "camera", 11.001));
  EXPECT_TRUE(LookupTransform(r.tree, "world", "marker", 11.001));
}

TEST(FrameTree, SampleTimesAreThoseOfTheDynamicEdgesOnThePath) {
  Robot r;
  AddDynamicTransform(r.tree, "marker", "person", 10.5, Eigen::Isometry3d::Identity());
  AddDynamicTransform(r.tree, "marker", "person", 10.0, Eigen::Isometry3d::Identity());
  EXPECT_THAT(DynamicSampleTimes(r.tree, "world", "camera"), ElementsAre(10.0, 11.0));
  EXPECT_THAT(DynamicSampleTimes(r.tree, "camera", "person"), ElementsAre(10.0, 10.5, 11.0));
  EXPECT_TRUE(DynamicSampleTimes(r.tree, "base", "camera").empty());
  // A repeated sample time replaces the pose there.
  AddDynamicTransform(r.tree, "odom", "base", 10.0, r.X_OB1);
  EXPECT_THAT(DynamicSampleTimes(r.tree, "odom", "base"), ElementsAre(10.0, 11.0));
  ExpectNear(*LookupTransform(r.tree, "odom", "base", 10.5), r.X_OB1, 1e-12);
  // Both dynamic edges are needed: 11 s is outside the person's samples.
  EXPECT_FALSE(LookupTransform(r.tree, "camera", "person", 11.0));
  EXPECT_TRUE(LookupTransform(r.tree, "camera", "person", 10.5));
}

TEST(FrameTree, FramesOfDifferentTreesAreNotConnected) {
  Robot r;
  AddStaticTransform(r.tree, "map", "dock", Pose({0, 0, 1}, 1.0, {1, 1, 1}));
  EXPECT_FALSE(LookupTransform(r.tree, "world", "dock", 10.0));
  EXPECT_FALSE(LookupTransform(r.tree, "camera", "nowhere", 10.0));
  EXPECT_FALSE(AreConnected(r.tree, "camera", "dock"));
  EXPECT_TRUE(AreConnected(r.tree, "camera", "marker"));
  EXPECT_TRUE(DynamicSampleTimes(r.tree, "camera", "dock").empty());
  EXPECT_EQ(RootOf(r.tree, "camera"), "world");
  EXPECT_EQ(RootOf(r.tree, "dock"), "map");
  EXPECT_EQ(RootOf(r.tree, "nowhere"), "nowhere");
  EXPECT_THAT(FrameNames(r.tree),
              ElementsAre("base", "camera", "dock", "map", "marker", "mount", "odom", "world"));
}

TEST(FrameTree, ASecondParentAMixedEdgeAndCyclesAreRefused) {
  Robot r;
  EXPECT_EQ(InputErrorOf([&] {
              AddStaticTransform(r.tree, "marker", "camera", Eigen::Isometry3d::Identity());
            }),
            "frame tree: frame 'camera' has parent 'mount', and is given a second one, 'marker'");
  EXPECT_THAT(InputErrorOf([&] {
                AddStaticTransform(r.tree, "odom", "base", Eigen::Isometry3d::Identity());
              }),
              HasSubstr("the edge from 'odom' to 'base' is dynamic, and is given as static"));
  EXPECT_THAT(InputErrorOf([&] {
                AddStaticTransform(r.tree, "camera", "world", Eigen::Isometry3d::Identity());
              }),
              HasSubstr("would close a cycle ('world' is an ancestor of 'camera')"));
  EXPECT_THAT(InputErrorOf([&] {
                AddDynamicTransform(r.tree, "camera", "camera", 0.0, Eigen::Isometry3d::Identity());
              }),
              HasSubstr("'camera' cannot be its own parent"));
  EXPECT_THAT(InputErrorOf([&] {
                AddDynamicTransform(r.tree, "a", "b", NAN, Eigen::Isometry3d::Identity());
              }),
              HasSubstr("at time nan s"));
  EXPECT_THAT(
      InputErrorOf([&] { AddStaticTransform(r.tree, "", "b", Eigen::Isometry3d::Identity()); }),
      HasSubstr("empty frame name"));
  // A tree made cyclic by hand is reported, not walked forever.
  FrameTree loop;
  loop.edges["a"].parent = "b";
  loop.edges["b"].parent = "a";
  EXPECT_THAT(InputErrorOf([&] { RootOf(loop, "a"); }), HasSubstr("form a cycle"));
  EXPECT_THAT(InputErrorOf([&] { LookupTransform(loop, "a", "c", 0.0); }),
              HasSubstr("form a cycle"));
}

}  // namespace
}  // namespace vantage
