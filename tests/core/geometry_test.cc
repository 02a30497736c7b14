// Tests of the planar geometry (src/geometry.cc): angles, polygons, the region and line of sight.

#include "vantage/core/geometry.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/input_error.h"

#include "vantage/core/error.h"

namespace vantage {
namespace {

using ::testing::HasSubstr;

constexpr double kTol = 1e-12;  // tolerance for exact-arithmetic results (rad, m, m^2)

Polygon Square(double x0, double y0, double side) {
  return Polygon{{{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}}};
}

// An L: the 2 m x 2 m square [0, 2]^2 without its upper-right quarter [1, 2] x [1, 2].
Polygon LShape() { return Polygon{{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}}; }

// A U-shaped region 3 m x 3 m: two arms x in [0, 1] and [2, 3] joined along y in [0, 1]; the notch
// [1, 2] x [1, 3] is outside.
Polygon UShape() {
  return Polygon{{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}}};
}

using test::InputErrorOf;

// ---------------------------------------------------------------------------------------------
// Angles and vectors

TEST(WrapAngleTest, RangeIsHalfOpenMinusPiToPi) {
  EXPECT_DOUBLE_EQ(WrapAngle(-M_PI), M_PI);
  EXPECT_DOUBLE_EQ(WrapAngle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(WrapAngle(3.0 * M_PI), M_PI);
  EXPECT_DOUBLE_EQ(WrapAngle(-3.0 * M_PI), M_PI);
  EXPECT_NEAR(WrapAngle(2.0 * M_PI), 0.0, kTol);
  EXPECT_NEAR(WrapAngle(3.5 * M_PI), -0.5 * M_PI, kTol);
  EXPECT_NEAR(WrapAngle(-3.5 * M_PI), 0.5 * M_PI, kTol);
}

TEST(WrapAngleTest, SmallValuesUnchanged) {
  EXPECT_EQ(WrapAngle(0.0), 0.0);
  EXPECT_EQ(WrapAngle(0.1), 0.1);
  EXPECT_EQ(WrapAngle(-0.1), -0.1);
  EXPECT_EQ(WrapAngle(1e-300), 1e-300);
  // Just inside -pi stays negative: only -pi itself folds onto +pi.
  const double just_above_minus_pi = std::nextafter(-M_PI, 0.0);
  EXPECT_EQ(WrapAngle(just_above_minus_pi), just_above_minus_pi);
}

TEST(UnitVectorTest, PointsAtAngle) {
  EXPECT_NEAR(UnitVector(0.0).x(), 1.0, kTol);
  EXPECT_NEAR(UnitVector(0.0).y(), 0.0, kTol);
  EXPECT_NEAR(UnitVector(M_PI / 2).x(), 0.0, kTol);
  EXPECT_NEAR(UnitVector(M_PI / 2).y(), 1.0, kTol);
  EXPECT_NEAR(Cross({1, 0}, {0, 1}), 1.0, kTol);
  EXPECT_NEAR(Cross({0, 1}, {1, 0}), -1.0, kTol);
  EXPECT_NEAR(Cross({2, 3}, {4, 5}), 2.0 * 5.0 - 3.0 * 4.0, kTol);
}

// ---------------------------------------------------------------------------------------------
// Polygons

TEST(SignedAreaTest, SignFollowsOrientation) {
  Polygon ccw = Square(0, 0, 2);
  EXPECT_NEAR(SignedArea(ccw), 4.0, kTol);
  const Polygon cw{std::vector<Vector2>(ccw.vertices.rbegin(), ccw.vertices.rend())};
  EXPECT_NEAR(SignedArea(cw), -4.0, kTol);
  EXPECT_NEAR(SignedArea(LShape()), 3.0, kTol);
  EXPECT_NEAR(SignedArea(Polygon{{{0, 0}, {4, 0}, {0, 3}}}), 6.0, kTol);
}

TEST(IsConvexTest, SquareYesLShapeNo) {
  EXPECT_TRUE(IsConvex(Square(-1, -1, 2)));
  Polygon square = Square(0, 0, 1);
  const Polygon cw{std::vector<Vector2>(square.vertices.rbegin(), square.vertices.rend())};
  EXPECT_TRUE(IsConvex(cw));
  EXPECT_FALSE(IsConvex(LShape()));
  EXPECT_FALSE(IsConvex(UShape()));
  // A collinear vertex in the middle of an edge does not break convexity.
  EXPECT_TRUE(IsConvex(Polygon{{{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}}}));
}

TEST(BoundingBoxTest, CoversVertices) {
  const Box2 box = BoundingBox(LShape());
  EXPECT_NEAR(box.min.x(), 0.0, kTol);
  EXPECT_NEAR(box.min.y(), 0.0, kTol);
  EXPECT_NEAR(box.max.x(), 2.0, kTol);
  EXPECT_NEAR(box.max.y(), 2.0, kTol);
  EXPECT_NEAR(box.width(), 2.0, kTol);
  EXPECT_NEAR(box.center().y(), 1.0, kTol);
}

TEST(ContainsTest, InsideOutsideEdgeVertex) {
  const Polygon square = Square(0, 0, 2);
  EXPECT_TRUE(Contains(square, {1.0, 1.0}));
  EXPECT_TRUE(Contains(square, {0.01, 1.99}));
  EXPECT_FALSE(Contains(square, {3.0, 1.0}));
  EXPECT_FALSE(Contains(square, {-0.01, 1.0}));
  EXPECT_FALSE(Contains(square, {1.0, 2.01}));
  // On an edge and on a vertex count as inside.
  EXPECT_TRUE(Contains(square, {2.0, 1.0}));
  EXPECT_TRUE(Contains(square, {1.0, 0.0}));
  EXPECT_TRUE(Contains(square, {0.0, 0.0}));
  EXPECT_TRUE(Contains(square, {2.0, 2.0}));
}

TEST(ContainsTest, ConcaveNotchIsOutside) {
  const Polygon l = LShape();
  EXPECT_FALSE(Contains(l, {1.5, 1.5}));  // the missing quarter
  EXPECT_TRUE(Contains(l, {0.5, 1.5}));
  EXPECT_TRUE(Contains(l, {1.5, 0.5}));
  EXPECT_TRUE(Contains(l, {1.0, 1.0}));  // the reflex vertex
  EXPECT_TRUE(Contains(l, {1.5, 1.0}));  // on the notch's lower wall
  // A ray through the reflex vertex's height must not be miscounted.
  EXPECT_FALSE(Contains(l, {2.5, 1.0}));
  EXPECT_TRUE(Contains(l, {0.5, 1.0}));
}

TEST(SegmentsIntersectTest, Cases) {
  // Crossing diagonals.
  EXPECT_TRUE(SegmentsIntersect({0, 0}, {2, 2}, {0, 2}, {2, 0}));
  // Touching at an endpoint (an L corner) and a T junction.
  EXPECT_TRUE(SegmentsIntersect({0, 0}, {1, 0}, {1, 0}, {1, 1}));
  EXPECT_TRUE(SegmentsIntersect({0, 0}, {2, 0}, {1, 0}, {1, 1}));
  // Collinear overlapping, collinear touching at one point, collinear disjoint.
  EXPECT_TRUE(SegmentsIntersect({0, 0}, {2, 0}, {1, 0}, {3, 0}));
  EXPECT_TRUE(SegmentsIntersect({0, 0}, {1, 0}, {1, 0}, {3, 0}));
  EXPECT_FALSE(SegmentsIntersect({0, 0}, {1, 0}, {2, 0}, {3, 0}));
  EXPECT_FALSE(SegmentsIntersect({0, 0}, {1, 1}, {2, 2}, {3, 3}));
  // Parallel, 0.5 m apart.
  EXPECT_FALSE(SegmentsIntersect({0, 0}, {2, 0}, {0, 0.5}, {2, 0.5}));
  // Would cross if extended, but do not.
  EXPECT_FALSE(SegmentsIntersect({0, 0}, {1, 1}, {3, 0}, {2, 1}));
}

TEST(SegmentIntersectsBoxTest, Cases) {
  const Box2 box{{1, 1}, {2, 2}};
  EXPECT_TRUE(SegmentIntersectsBox({0, 0}, {3, 3}, box));          // through the diagonal
  EXPECT_TRUE(SegmentIntersectsBox({1.5, 1.5}, {1.6, 1.6}, box));  // wholly inside
  EXPECT_TRUE(SegmentIntersectsBox({0, 1.5}, {1.5, 1.5}, box));    // ends inside
  EXPECT_TRUE(SegmentIntersectsBox({0, 2}, {3, 2}, box));          // along the top edge
  EXPECT_TRUE(SegmentIntersectsBox({0, 3}, {3, 0}, box));          // cuts the anti-diagonal
  EXPECT_TRUE(SegmentIntersectsBox({0, 4}, {4, 0}, box));          // touches corner (2, 2)
  EXPECT_FALSE(SegmentIntersectsBox({0, 0}, {0.9, 0.9}, box));     // stops short
  EXPECT_FALSE(SegmentIntersectsBox({0, 2.1}, {3, 2.1}, box));     // passes above
  EXPECT_FALSE(SegmentIntersectsBox({0, 1.9}, {1.9, 0}, box));     // misses corner (1, 1)
  EXPECT_FALSE(SegmentIntersectsBox({3, 0}, {3, 3}, box));         // vertical, to the right
}

TEST(SegmentMeetsPolygonTest, Cases) {
  const Polygon square = Square(0, 0, 1);
  EXPECT_TRUE(SegmentMeetsPolygon({-1, 0.5}, {2, 0.5}, square));     // crosses
  EXPECT_TRUE(SegmentMeetsPolygon({0.2, 0.2}, {0.8, 0.8}, square));  // wholly inside
  EXPECT_TRUE(SegmentMeetsPolygon({-1, 0.5}, {0.5, 0.5}, square));   // ends inside
  EXPECT_FALSE(SegmentMeetsPolygon({-1, 1.5}, {2, 1.5}, square));    // passes above
  EXPECT_FALSE(SegmentMeetsPolygon({-1, -1}, {-0.5, 2}, square));    // passes left
  // The L's notch: a segment inside the notch misses the L; one through the arms meets it.
  const Polygon l = LShape();
  EXPECT_FALSE(SegmentMeetsPolygon({1.2, 1.8}, {1.8, 1.2}, l));
  EXPECT_TRUE(SegmentMeetsPolygon({0.5, 1.5}, {1.5, 0.5}, l));
}

// ---------------------------------------------------------------------------------------------
// Validation

TEST(ValidatePolygonTest, AcceptsSimplePolygons) {
  EXPECT_NO_THROW(ValidatePolygon(Square(0, 0, 1), "square"));
  EXPECT_NO_THROW(ValidatePolygon(LShape(), "L"));
  EXPECT_NO_THROW(ValidatePolygon(UShape(), "U"));
  EXPECT_NO_THROW(ValidatePolygon(Polygon{{{0, 0}, {1, 0}, {0, 1}}}, "triangle"));
}

TEST(ValidatePolygonTest, TooFewVertices) {
  const std::string msg = InputErrorOf([] {
    ValidatePolygon(Polygon{{{0, 0}, {1, 0}}}, "obstacle 3");
  });
  EXPECT_THAT(msg, HasSubstr("obstacle 3"));
  EXPECT_THAT(msg, HasSubstr("has 2 vertices"));
  EXPECT_THAT(InputErrorOf([] { ValidatePolygon(Polygon{}, "boundary"); }),
              HasSubstr("boundary has 0 vertices"));
}

TEST(ValidatePolygonTest, NanVertex) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::string msg = InputErrorOf([nan] {
    ValidatePolygon(Polygon{{{0, 0}, {1, 0}, {nan, 1}}}, "pillar");
  });
  EXPECT_THAT(msg, HasSubstr("pillar"));
  EXPECT_THAT(msg, HasSubstr("vertex 3"));
  EXPECT_THAT(msg, HasSubstr("nan"));
}

TEST(ValidatePolygonTest, ZeroArea) {
  const std::string msg = InputErrorOf([] {
    ValidatePolygon(Polygon{{{0, 0}, {1, 1}, {2, 2}}}, "wall");
  });
  EXPECT_THAT(msg, HasSubstr("wall"));
  EXPECT_THAT(msg, HasSubstr("has area 0"));
}

TEST(ValidatePolygonTest, SelfIntersectingBowTie) {
  // (0,0)-(2,2) crosses (2,0)-(0,1) at (2/3, 2/3); signed area -1 m^2, so only the crossing check
  // can reject it. (A symmetric bow-tie has area 0 and fails the area check first.)
  const std::string msg = InputErrorOf([] {
    ValidatePolygon(Polygon{{{0, 0}, {2, 2}, {2, 0}, {0, 1}}}, "shelf");
  });
  EXPECT_THAT(msg, HasSubstr("shelf"));
  EXPECT_THAT(msg, HasSubstr("edges 1 and 3 intersect"));
  const std::string symmetric = InputErrorOf([] {
    ValidatePolygon(Polygon{{{0, 0}, {1, 1}, {1, 0}, {0, 1}}}, "bow-tie");
  });
  EXPECT_THAT(symmetric, HasSubstr("bow-tie"));
  EXPECT_THAT(symmetric, HasSubstr("area 0"));
}

TEST(MakeObstacleTest, CachesConvexityAndBounds) {
  const Obstacle pillar = MakeObstacle(Square(-0.5, 1.5, 1.0), 2.5, "pillar");
  EXPECT_TRUE(pillar.convex);
  EXPECT_NEAR(pillar.height, 2.5, kTol);
  EXPECT_NEAR(pillar.bounds.min.x(), -0.5, kTol);
  EXPECT_NEAR(pillar.bounds.min.y(), 1.5, kTol);
  EXPECT_NEAR(pillar.bounds.max.x(), 0.5, kTol);
  EXPECT_NEAR(pillar.bounds.max.y(), 2.5, kTol);
  ASSERT_EQ(pillar.polygon.vertices.size(), 4u);
  const Obstacle shelf = MakeObstacle(LShape(), 1.0, "shelf");
  EXPECT_FALSE(shelf.convex);
}

TEST(MakeObstacleTest, NonPositiveHeightThrows) {
  const std::string zero = InputErrorOf([] { MakeObstacle(Square(0, 0, 1), 0.0, "pillar"); });
  EXPECT_THAT(zero, HasSubstr("pillar height is 0 m"));
  const std::string negative =
      InputErrorOf([] { MakeObstacle(Square(0, 0, 1), -1.5, "obstacle 2"); });
  EXPECT_THAT(negative, HasSubstr("obstacle 2 height is -1.5 m"));
  EXPECT_THROW(MakeObstacle(Square(0, 0, 1), std::numeric_limits<double>::infinity(), "p"),
               InputError);
  // The polygon is validated too.
  EXPECT_THAT(InputErrorOf([] {
                MakeObstacle(Polygon{{{0, 0}}}, 1.0, "obstacle 4");
              }),
              HasSubstr("obstacle 4 has 1 vertices"));
}

TEST(MakeBoxRegionTest, BuildsRectangle) {
  const Region region = MakeBoxRegion(-5, -4, 5, 4);
  EXPECT_TRUE(region.obstacles.empty());
  ASSERT_EQ(region.boundary.vertices.size(), 4u);
  EXPECT_NEAR(SignedArea(region.boundary), 80.0, kTol);
  const Box2 box = BoundingBox(region.boundary);
  EXPECT_NEAR(box.min.x(), -5.0, kTol);
  EXPECT_NEAR(box.max.y(), 4.0, kTol);
}

TEST(MakeBoxRegionTest, InvertedBoundsThrow) {
  const std::string msg = InputErrorOf([] { MakeBoxRegion(5, -4, -5, 4); });
  EXPECT_THAT(msg, HasSubstr("bounds"));
  EXPECT_THAT(msg, HasSubstr("5,-4,-5,4"));
  EXPECT_THAT(InputErrorOf([] { MakeBoxRegion(0, 1, 1, 1); }), HasSubstr("bounds"));
  EXPECT_THROW(MakeBoxRegion(0, 0, std::numeric_limits<double>::quiet_NaN(), 1), InputError);
}

TEST(ValidateRegionTest, ObstacleOutsideBoundaryThrows) {
  Region region = MakeBoxRegion(0, 0, 4, 4);
  region.obstacles.push_back(MakeObstacle(Square(1, 1, 1), 1.0, "a"));
  EXPECT_NO_THROW(ValidateRegion(region));
  region.obstacles.push_back(MakeObstacle(Square(3.5, 1, 1), 1.0, "b"));
  const std::string msg = InputErrorOf([&region] { ValidateRegion(region); });
  EXPECT_THAT(msg, HasSubstr("obstacle 2"));
  EXPECT_THAT(msg, HasSubstr("(4.5, 1) is outside the boundary"));
}

TEST(ValidateRegionTest, ObstacleSpanningNotchOfUShapeThrows) {
  // Every vertex lies in an arm of the U, but the obstacle bridges the notch (outside).
  Region region;
  region.boundary = UShape();
  region.obstacles.push_back(
      MakeObstacle(Polygon{{{0.5, 2.0}, {2.5, 2.0}, {2.5, 2.5}, {0.5, 2.5}}}, 1.0, "bridge"));
  const std::string msg = InputErrorOf([&region] { ValidateRegion(region); });
  EXPECT_THAT(msg, HasSubstr("obstacle 1"));
  EXPECT_THAT(msg, HasSubstr("outside the boundary"));
}

// ---------------------------------------------------------------------------------------------
// Free space and line of sight

// The 10 m x 8 m room of data/placement/obstacles.yaml, reduced to a 1 m pillar centred at (0, 2)
// and an L-shaped shelf.
Region Room() {
  Region region = MakeBoxRegion(-5, -4, 5, 4);
  region.obstacles.push_back(MakeObstacle(Square(-0.5, 1.5, 1.0), 2.5, "obstacle 1"));
  region.obstacles.push_back(MakeObstacle(
      Polygon{{{2, -3}, {4, -3}, {4, -2.5}, {2.5, -2.5}, {2.5, -1}, {2, -1}}}, 1.8, "obstacle 2"));
  return region;
}

TEST(IsFreeTest, ObstaclesAndBoundary) {
  const Region room = Room();
  EXPECT_TRUE(IsFree(room, {0.0, 0.0}));
  EXPECT_TRUE(IsFree(room, {5.0, 0.0}));     // on the wall
  EXPECT_TRUE(IsFree(room, {-5.0, -4.0}));   // on a corner
  EXPECT_FALSE(IsFree(room, {5.01, 0.0}));   // outside
  EXPECT_FALSE(IsFree(room, {0.0, 2.0}));    // in the pillar
  EXPECT_FALSE(IsFree(room, {0.5, 2.0}));    // on the pillar's edge
  EXPECT_FALSE(IsFree(room, {3.0, -2.75}));  // in the shelf's long arm
  EXPECT_TRUE(IsFree(room, {3.0, -2.0}));    // in the shelf's notch (inside its bounding box)
  EXPECT_EQ(ObstacleAt(room, {0.0, 2.0}), 0);
  EXPECT_EQ(ObstacleAt(room, {-0.5, 1.5}), 0);  // pillar vertex
  EXPECT_EQ(ObstacleAt(room, {2.25, -1.5}), 1);
  EXPECT_EQ(ObstacleAt(room, {3.0, -2.0}), -1);
  EXPECT_EQ(ObstacleAt(room, {0.0, 0.0}), -1);
  EXPECT_EQ(ObstacleAt(room, {9.0, 9.0}), -1);  // outside the region: in no obstacle
}

TEST(HasLineOfSightTest, ObstacleBetweenBlocks) {
  const Region room = Room();
  // The frontal view of a target at (0, 0) facing +y from (0, 3.5) passes through the pillar.
  EXPECT_FALSE(HasLineOfSight(room, {0.0, 3.5}, {0.0, 0.0}));
  EXPECT_FALSE(HasLineOfSight(room, {0.0, 0.0}, {0.0, 3.5}));  // symmetric
  // Grazing the pillar's corner (0.5, 1.5) counts as blocked.
  EXPECT_FALSE(HasLineOfSight(room, {0.0, 1.0}, {1.0, 2.0}));
  // Through the shelf's short arm.
  EXPECT_FALSE(HasLineOfSight(room, {1.0, -1.5}, {3.0, -1.5}));
}

TEST(HasLineOfSightTest, PassingBesideDoesNotBlock) {
  const Region room = Room();
  EXPECT_TRUE(HasLineOfSight(room, {0.6, 3.5}, {0.6, 0.0}));    // 0.1 m right of the pillar
  EXPECT_TRUE(HasLineOfSight(room, {-2.0, 2.0}, {-0.6, 2.0}));  // stops 0.1 m short
  EXPECT_TRUE(HasLineOfSight(room, {-4.0, 0.0}, {4.0, 0.0}));   // in front of everything
  // Into the shelf's notch: inside its bounding box, outside the shelf.
  EXPECT_TRUE(HasLineOfSight(room, {3.0, 0.0}, {3.0, -2.0}));
}

TEST(HasLineOfSightTest, UShapedBoundaryWallBlocksBetweenArms) {
  Region u;
  u.boundary = UShape();
  // Between the two arms across the notch: the walls x = 1 and x = 2 block.
  EXPECT_FALSE(HasLineOfSight(u, {0.5, 2.5}, {2.5, 2.5}));
  EXPECT_FALSE(HasLineOfSight(u, {0.5, 2.0}, {2.5, 0.5}));
  // Along the base of the U, below the notch, is clear; so is a view within one arm.
  EXPECT_TRUE(HasLineOfSight(u, {0.5, 0.5}, {2.5, 0.5}));
  EXPECT_TRUE(HasLineOfSight(u, {0.5, 2.5}, {0.5, 0.2}));
  // Diagonally past the reflex corner (1, 1) without entering the notch.
  EXPECT_TRUE(HasLineOfSight(u, {0.5, 1.5}, {1.5, 0.5}));
  // Along the notch's bottom wall y = 1, from arm to arm: on the boundary, not blocked.
  EXPECT_TRUE(HasLineOfSight(u, {0.5, 1.0}, {2.5, 1.0}));
}

TEST(HasLineOfSightTest, UShapedBoundaryEndpointsOnInnerWallsBlock) {
  // Both ends stand on walls (free points), but the segment between lies wholly in the notch.
  Region u;
  u.boundary = UShape();
  ASSERT_TRUE(IsFree(u, {1.0, 2.0}));
  ASSERT_TRUE(IsFree(u, {2.0, 2.0}));
  EXPECT_FALSE(HasLineOfSight(u, {1.0, 2.0}, {2.0, 2.0}));
  EXPECT_FALSE(HasLineOfSight(u, {1.0, 2.0}, {2.5, 2.0}));
}

TEST(HasLineOfSightTest, SegmentLeavingThroughVerticesOnlyBlocks) {
  // A square room with a diamond-shaped pocket (1,2), (2,1), (3,2), (2,3) of outside space,
  // opened to the top by a 0.2 m channel. The line y = 2 enters and leaves the pocket exactly at
  // the vertices (1, 2) and (3, 2), crossing no wall properly, yet (2, 2) is outside.
  Region r;
  r.boundary = Polygon{{{0, 0},
                        {4, 0},
                        {4, 4},
                        {2.1, 4},
                        {2.1, 2.9},
                        {3, 2},
                        {2, 1},
                        {1, 2},
                        {1.9, 2.9},
                        {1.9, 4},
                        {0, 4}}};
  ASSERT_NO_THROW(ValidatePolygon(r.boundary, "boundary"));
  ASSERT_FALSE(Contains(r.boundary, {2.0, 2.0}));
  EXPECT_FALSE(HasLineOfSight(r, {0.5, 2.0}, {3.5, 2.0}));
  // Below the pocket the view is clear.
  EXPECT_TRUE(HasLineOfSight(r, {0.5, 0.5}, {3.5, 0.5}));
}

TEST(HasLineOfSightTest, EndpointsOnBoxBoundaryDoNotBlock) {
  const Region box = MakeBoxRegion(-5, -4, 5, 4);
  EXPECT_TRUE(HasLineOfSight(box, {-5.0, 0.0}, {5.0, 0.0}));    // wall to opposite wall
  EXPECT_TRUE(HasLineOfSight(box, {-5.0, -4.0}, {5.0, 4.0}));   // corner to corner
  EXPECT_TRUE(HasLineOfSight(box, {-5.0, -4.0}, {5.0, -4.0}));  // along a wall
  EXPECT_TRUE(HasLineOfSight(box, {-5.0, 1.0}, {0.0, 0.0}));    // wall to inside
  EXPECT_TRUE(HasLineOfSight(box, {1.0, 1.0}, {1.0, 1.0}));     // a point sees itself
}

TEST(ClearanceTest, PointsAndSegments) {
  const Region region =
      MakeRegion(Polygon{{{-5, -5}, {5, -5}, {5, 5}, {-5, 5}}},
                 {MakeObstacle(Polygon{{{1, -1}, {2, -1}, {2, 1}, {1, 1}}}, 1.0, "box")});
  EXPECT_NEAR(PointClearance(region, {0, 0}), 1.0, 1e-12);
  EXPECT_NEAR(PointClearance(region, {4.5, 0}), 0.5, 1e-12);
  EXPECT_EQ(PointClearance(region, {1.5, 0}), 0.0);          // inside the box
  EXPECT_EQ(PointClearance(region, {6, 0}), 0.0);            // outside the room
  EXPECT_EQ(SegmentClearance(region, {0, 0}, {3, 0}), 0.0);  // crosses the box
  EXPECT_NEAR(SegmentClearance(region, {0, 2}, {3, 2}), 1.0, 1e-12);
}

}  // namespace
}  // namespace vantage
