// Tests of the project's fixed geometry (src/frames.cc): the target, camera and tag frames, the
// face directions and the tag corners.

#include "vantage/core/frames.h"
#include "vantage/model/body_frames.h"

#include <cmath>

#include <gtest/gtest.h>

namespace vantage {
namespace {

constexpr double kTol = 1e-12;

// Expects the vectors to agree to kTol.
void ExpectVector(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected) {
  EXPECT_NEAR((actual - expected).norm(), 0.0, kTol)
      << "actual (" << actual.transpose() << "), expected (" << expected.transpose() << ")";
}

const Eigen::Vector3d kX = Eigen::Vector3d::UnitX();
const Eigen::Vector3d kY = Eigen::Vector3d::UnitY();
const Eigen::Vector3d kZ = Eigen::Vector3d::UnitZ();

TargetBody Box(double length, double width) {
  TargetBody body;
  body.length = length;
  body.width = width;
  return body;
}

TEST(TargetPoseTest, StandsOnTheFloorFacingPhi) {
  const Eigen::Isometry3d X_WG = TargetPose(Pose2{1.0, -2.0, M_PI / 2});
  ExpectVector(X_WG.translation(), Eigen::Vector3d(1.0, -2.0, 0.0));
  ExpectVector(X_WG.linear().col(0), kY);   // facing +y
  ExpectVector(X_WG.linear().col(1), -kX);  // its left is -x
  ExpectVector(X_WG.linear().col(2), kZ);
}

TEST(FaceDirectionTest, CounterClockwiseFromTheFacing) {
  EXPECT_NEAR(FaceDirection(Face::kFront), 0.0, kTol);
  EXPECT_NEAR(FaceDirection(Face::kLeft), M_PI / 2, kTol);
  EXPECT_NEAR(FaceDirection(Face::kBack), M_PI, kTol);
  EXPECT_NEAR(FaceDirection(Face::kRight), -M_PI / 2, kTol);
}

TEST(FaceDirectionTest, IsTheOutwardNormalOfTheFacesTag) {
  for (Face face : {Face::kFront, Face::kBack, Face::kLeft, Face::kRight}) {
    const Eigen::Isometry3d X_GT = TagPoseInTarget(Box(0.3, 0.5), TagSpec{1, face, 0.2, 1.2});
    const double angle = FaceDirection(face);
    ExpectVector(-X_GT.linear().col(2), Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0));
  }
}

TEST(TagPoseInTargetTest, FrontTag) {
  const TargetBody body = Box(0.3, 0.5);
  const Eigen::Isometry3d X_GT = TagPoseInTarget(body, TagSpec{1, Face::kFront, 0.2, 1.2});
  ExpectVector(X_GT.linear().col(2), -kX);  // z_T into the body
  ExpectVector(X_GT.linear().col(0), kY);   // x_T to the viewer's right
  ExpectVector(X_GT.linear().col(1), -kZ);  // y_T down
  ExpectVector(X_GT.translation(), Eigen::Vector3d(0.151, 0.0, 1.2));
}

TEST(TagPoseInTargetTest, BackTag) {
  const Eigen::Isometry3d X_GT = TagPoseInTarget(Box(0.3, 0.5), TagSpec{1, Face::kBack, 0.2, 1.0});
  ExpectVector(X_GT.linear().col(2), kX);
  ExpectVector(X_GT.linear().col(0), -kY);
  ExpectVector(X_GT.linear().col(1), -kZ);
  ExpectVector(X_GT.translation(), Eigen::Vector3d(-0.151, 0.0, 1.0));
}

TEST(TagPoseInTargetTest, LeftTag) {
  const Eigen::Isometry3d X_GT = TagPoseInTarget(Box(0.3, 0.5), TagSpec{1, Face::kLeft, 0.2, 1.1});
  ExpectVector(X_GT.linear().col(2), -kY);
  ExpectVector(X_GT.linear().col(0), -kX);
  ExpectVector(X_GT.linear().col(1), -kZ);
  ExpectVector(X_GT.translation(), Eigen::Vector3d(0.0, 0.251, 1.1));
}

TEST(TagPoseInTargetTest, RightTag) {
  const Eigen::Isometry3d X_GT = TagPoseInTarget(Box(0.3, 0.5), TagSpec{1, Face::kRight, 0.2, 1.1});
  ExpectVector(X_GT.linear().col(2), kY);
  ExpectVector(X_GT.linear().col(0), kX);
  ExpectVector(X_GT.linear().col(1), -kZ);
  ExpectVector(X_GT.translation(), Eigen::Vector3d(0.0, -0.251, 1.1));
}

TEST(TagPoseInTargetTest, CylinderTagsAreTangentAtTheRadius) {
  TargetBody body = Box(0.3, 0.6);
  body.shape = BodyShape::kCylinder;
  for (Face face : {Face::kFront, Face::kBack, Face::kLeft, Face::kRight}) {
    const Eigen::Isometry3d X_GT = TagPoseInTarget(body, TagSpec{1, face, 0.2, 1.2});
    const Eigen::Vector3d p = X_GT.translation();
    EXPECT_NEAR(p.head<2>().norm(), 0.301, kTol);  // radius width / 2 plus the 1 mm stand-off
    EXPECT_NEAR(p.z(), 1.2, kTol);
    // Tangent: the tag's normal is radial.
    ExpectVector(-X_GT.linear().col(2), Eigen::Vector3d(p.x(), p.y(), 0.0).normalized());
  }
}

TEST(TagPoseInTargetTest, IsARightHandedRotation) {
  for (Face face : {Face::kFront, Face::kBack, Face::kLeft, Face::kRight}) {
    const Eigen::Matrix3d R = TagPoseInTarget(Box(0.3, 0.5), TagSpec{1, face, 0.2, 1.2}).linear();
    EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, kTol);
    EXPECT_NEAR(R.determinant(), 1.0, kTol);
  }
}

TEST(CameraPoseTest, PanZeroBaseThetaZero) {
  const Eigen::Isometry3d X_WC = CameraPose(Pose2{2.0, 3.0, 0.0}, 0.0, 0.5);
  ExpectVector(X_WC.linear().col(2), kX);   // z_C forward = +x_W
  ExpectVector(X_WC.linear().col(0), -kY);  // x_C right = -y_W
  ExpectVector(X_WC.linear().col(1), -kZ);  // y_C down
  ExpectVector(X_WC.translation(), Eigen::Vector3d(2.0, 3.0, 0.5));
}

TEST(CameraPoseTest, PanAddsToTheBaseHeading) {
  const Eigen::Isometry3d X_WC = CameraPose(Pose2{0.0, 0.0, 0.4}, M_PI / 2 - 0.4, 1.0);
  ExpectVector(X_WC.linear().col(2), kY);  // looking along +y
  ExpectVector(X_WC.linear().col(0), kX);  // right is +x
  ExpectVector(X_WC.linear().col(1), -kZ);
  EXPECT_NEAR(X_WC.linear().determinant(), 1.0, kTol);
}

TEST(TagCornersInTagTest, LibapriltagOrder) {
  const auto c = TagCornersInTag(0.2);
  ExpectVector(c[0], Eigen::Vector3d(-0.1, 0.1, 0.0));
  ExpectVector(c[1], Eigen::Vector3d(0.1, 0.1, 0.0));
  ExpectVector(c[2], Eigen::Vector3d(0.1, -0.1, 0.0));
  ExpectVector(c[3], Eigen::Vector3d(-0.1, -0.1, 0.0));
}

TEST(FootprintTest, BoxRotatedByItsFacing) {
  // 0.3 m along G's x, 0.5 m along G's y, facing +y: in W it spans x in [0.75, 1.25] and
  // y in [1.85, 2.15].
  const TargetBody box = Box(0.3, 0.5);
  const Pose2 X_WG{1.0, 2.0, M_PI / 2};
  EXPECT_NEAR(FootprintDistance(box, X_WG, Vector2(1.0, 2.0)), 0.0, kTol);
  EXPECT_NEAR(FootprintDistance(box, X_WG, Vector2(1.1, 2.1)), 0.0, kTol);
  // Inside only because the box is turned: unturned it would be 0.05 m beyond the front.
  EXPECT_NEAR(FootprintDistance(box, X_WG, Vector2(1.2, 2.0)), 0.0, kTol);
  EXPECT_NEAR(FootprintDistance(box, X_WG, Vector2(1.75, 2.0)), 0.5, kTol);   // off its side
  EXPECT_NEAR(FootprintDistance(box, X_WG, Vector2(1.0, 2.55)), 0.4, kTol);   // ahead of it
  EXPECT_NEAR(FootprintDistance(box, X_WG, Vector2(1.0, 1.45)), 0.4, kTol);   // behind it
  EXPECT_NEAR(FootprintDistance(box, X_WG, Vector2(1.55, 2.55)), 0.5, kTol);  // 0.3, 0.4 corner
  EXPECT_NEAR(FootprintDistance(box, X_WG, Vector2(0.45, 1.45)), 0.5, kTol);
  // Facing +x the same point off the side is 0.6 m from its front face.
  EXPECT_NEAR(FootprintDistance(box, Pose2{1.0, 2.0, 0.0}, Vector2(1.75, 2.0)), 0.6, kTol);
  EXPECT_NEAR(FootprintRadius(box), 0.5 * std::sqrt(0.3 * 0.3 + 0.5 * 0.5), kTol);
}

TEST(FootprintTest, CylinderIsADiscWhateverItsFacing) {
  TargetBody cylinder;
  cylinder.shape = BodyShape::kCylinder;
  cylinder.length = 3.0;  // unused by a cylinder
  cylinder.width = 0.5;   // radius 0.25
  for (double phi : {0.0, 1.0, -2.5}) {
    const Pose2 X_WG{-1.0, 0.5, phi};
    EXPECT_NEAR(FootprintDistance(cylinder, X_WG, Vector2(-1.0, 0.5)), 0.0, kTol);
    EXPECT_NEAR(FootprintDistance(cylinder, X_WG, Vector2(-1.2, 0.5)), 0.0, kTol);
    EXPECT_NEAR(FootprintDistance(cylinder, X_WG, Vector2(-1.0 + 0.6, 0.5 + 0.8)), 0.75, kTol);
    EXPECT_NEAR(FootprintDistance(cylinder, X_WG, Vector2(-1.0, 0.5 - 0.3)), 0.05, kTol);
  }
  EXPECT_NEAR(FootprintRadius(cylinder), 0.25, kTol);
}

}  // namespace
}  // namespace vantage
