// Tests of the render geometry (sim/render_scene.cc): the pinhole projection; and the polygon
// triangulation the renderer draws floors and obstacle tops with (sim/scene_mesh.cc). The
// target, camera and tag frames are tested in frames_test.cc.

#include "vantage/sim/render_scene.h"

#include <algorithm>
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../sim/scene_mesh.h"
#include "vantage/core/error.h"

namespace vantage::sim {
namespace {

constexpr double kTol = 1e-12;

// CameraPose (src/frames.h, tested in frames_test.cc) and Project agree on the optical frame.
TEST(ProjectTest, PointAheadOfACameraProjectsToThePrincipalPoint) {
  const CameraIntrinsics k;
  const Eigen::Isometry3d X_WC = CameraPose(Pose2{1.0, 1.0, M_PI / 4}, 0.0, 0.5);
  const Eigen::Vector3d ahead(1.0 + 2.0, 1.0 + 2.0, 0.5);
  const Eigen::Vector2d uv = Project(k, X_WC.inverse() * ahead);
  EXPECT_NEAR(uv.x(), k.cx, 1e-9);
  EXPECT_NEAR(uv.y(), k.cy, 1e-9);
  // A point to the camera's left and above appears left of and above the centre.
  const Eigen::Vector2d left_up = Project(k, X_WC.inverse() * Eigen::Vector3d(2.0, 3.0, 1.0));
  EXPECT_LT(left_up.x(), k.cx);
  EXPECT_LT(left_up.y(), k.cy);
}

TEST(ProjectTest, PinholeWithPixelCentres) {
  CameraIntrinsics k;
  k.fx = 500.0;
  k.fy = 520.0;
  k.cx = 300.25;
  k.cy = 241.75;
  const Eigen::Vector2d uv = Project(k, Eigen::Vector3d(0.4, -0.2, 2.0));
  EXPECT_NEAR(uv.x(), 500.0 * 0.2 + 300.25, kTol);
  EXPECT_NEAR(uv.y(), 520.0 * -0.1 + 241.75, kTol);
  EXPECT_THROW(Project(k, Eigen::Vector3d(0.0, 0.0, 0.0)), InputError);
  EXPECT_THROW(Project(k, Eigen::Vector3d(0.0, 0.0, -1.0)), InputError);
}

// ---------------------------------------------------------------------------------------------
// Triangulation

double TriangulatedArea(const Polygon& polygon) {
  double area = 0.0;
  for (const auto& t : internal::Triangulate(polygon)) {
    const Vector2& a = polygon.vertices[t[0]];
    const double twice = Cross(polygon.vertices[t[1]] - a, polygon.vertices[t[2]] - a);
    EXPECT_GT(twice, 0.0);  // counter-clockwise, non-degenerate
    area += 0.5 * twice;
  }
  return area;
}

TEST(TriangulateTest, CoversConvexAndConcavePolygonsInEitherOrientation) {
  const Polygon l_shape{{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}};
  const Polygon u_shape{{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}}};
  for (Polygon polygon : {l_shape, u_shape}) {
    EXPECT_NEAR(TriangulatedArea(polygon), std::abs(SignedArea(polygon)), 1e-12);
    std::reverse(polygon.vertices.begin(), polygon.vertices.end());
    EXPECT_NEAR(TriangulatedArea(polygon), std::abs(SignedArea(polygon)), 1e-12);
    EXPECT_EQ(internal::Triangulate(polygon).size(), polygon.vertices.size() - 2);
  }
}

TEST(TriangulateTest, DropsCollinearVertices) {
  const Polygon square_with_midpoints{{{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 1}}};
  EXPECT_NEAR(TriangulatedArea(square_with_midpoints), 4.0, 1e-12);
}

}  // namespace
}  // namespace vantage::sim
