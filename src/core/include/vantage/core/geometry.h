#pragma once

/// @file
/// Planar geometry of the world frame W (x, y on the floor, z up; angles counter-clockwise from
/// +x, radians): poses, polygons, the region S with its obstacles, and line of sight.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace vantage {

/// A point or vector in the plane (m).
using Vector2 = Eigen::Vector2d;

/// A planar pose in W: position and heading.
/// For a target G, `theta` is its facing direction phi (paper, section IV.A); for a camera C it
/// is the view direction theta_r.
struct Pose2 {
  double x = 0.0;      ///< position along W's x axis (m)
  double y = 0.0;      ///< position along W's y axis (m)
  double theta = 0.0;  ///< heading, counter-clockwise from W's +x (rad)

  /// The position (x, y) (m).
  Vector2 position() const { return {x, y}; }
};

/// Wraps an angle (rad) to (-pi, pi].
double WrapAngle(double angle);

/// The unit vector at `angle` (rad) from +x.
Vector2 UnitVector(double angle);

/// 2-D cross product a.x * b.y - a.y * b.x (m^2).
double Cross(const Vector2& a, const Vector2& b);

/// An axis-aligned box [min.x, max.x] x [min.y, max.y] (m).
struct Box2 {
  Vector2 min{0.0, 0.0};  ///< lower-left corner (m)
  Vector2 max{0.0, 0.0};  ///< upper-right corner (m)

  double width() const { return max.x() - min.x(); }
  double height() const { return max.y() - min.y(); }
  Vector2 center() const { return 0.5 * (min + max); }
  bool Contains(const Vector2& p) const {
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
  }
};

/// A simple polygon in W (m): vertices in order, either orientation, not repeated at the end.
struct Polygon {
  std::vector<Vector2> vertices;  ///< at least 3, finite, no self-intersection (see Validate)
};

/// Throws InputError unless `polygon` has >= 3 finite vertices, a non-zero area and no two
/// non-adjacent edges that intersect. `name` (e.g. "obstacle 2") starts the message.
/// @throws InputError naming `name`, the failed condition and the offending value.
void ValidatePolygon(const Polygon& polygon, const std::string& name);

/// Signed area (m^2): positive when the vertices run counter-clockwise.
double SignedArea(const Polygon& polygon);

/// True when the polygon is convex.
bool IsConvex(const Polygon& polygon);

/// The polygon's bounding box.
Box2 BoundingBox(const Polygon& polygon);

/// True when `p` is inside `polygon` or on its boundary (crossing-number rule).
bool Contains(const Polygon& polygon, const Vector2& p);

/// True when the closed segments [a, b] and [c, d] share a point.
bool SegmentsIntersect(const Vector2& a, const Vector2& b, const Vector2& c, const Vector2& d);

/// True when the segment [a, b] meets the box (boundary or interior).
bool SegmentIntersectsBox(const Vector2& a, const Vector2& b, const Box2& box);

/// True when the segment [a, b] crosses an edge of `polygon` or lies inside it.
bool SegmentMeetsPolygon(const Vector2& a, const Vector2& b, const Polygon& polygon);

/// An obstacle: a polygon that cameras cannot occupy and that blocks line of sight, with its
/// height (m) for rendering. Its convexity and bounding box are cached by MakeObstacle.
struct Obstacle {
  Polygon polygon;      ///< footprint in W (m)
  double height = 1.0;  ///< height above the floor (m); for rendering, not for the 2-D evaluation
  bool convex = false;  ///< cached IsConvex(polygon)
  Box2 bounds;          ///< cached BoundingBox(polygon)
};

/// Validates `polygon` (as ValidatePolygon, naming `name`) and builds an Obstacle.
/// @throws InputError for an invalid polygon or a height <= 0 or not finite.
Obstacle MakeObstacle(Polygon polygon, double height, const std::string& name);

/// The region S of the paper: a bounded polygon (the floor where cameras and targets may be)
/// and the obstacles inside it.
struct Region {
  Polygon boundary;                 ///< outer boundary in W (m); walls block line of sight
  std::vector<Obstacle> obstacles;  ///< cannot be occupied; block line of sight
  /// Cached IsConvex(boundary), set by MakeRegion and MakeBoxRegion: a segment between two points
  /// of a convex region never leaves it, so line of sight skips the walls. false is always safe.
  bool boundary_convex = false;
};

/// A region from its boundary and obstacles, with the convexity cache set.
/// @throws InputError as ValidateRegion.
Region MakeRegion(Polygon boundary, std::vector<Obstacle> obstacles);

/// The rectangular region [xmin, xmax] x [ymin, ymax] (m) with no obstacles.
/// @throws InputError unless xmin < xmax and ymin < ymax, all finite (names "bounds").
Region MakeBoxRegion(double xmin, double ymin, double xmax, double ymax);

/// Validates every polygon of `region` and that every obstacle lies within the boundary.
/// @throws InputError naming the polygon ("boundary", "obstacle N", N from 1).
void ValidateRegion(const Region& region);

/// True when `p` is inside the boundary and outside (not on) every obstacle: a camera may stand
/// there.
bool IsFree(const Region& region, const Vector2& p);

/// Index (from 0) of the first obstacle containing `p`, or -1.
int ObstacleAt(const Region& region, const Vector2& p);

/// True when the segment from `a` to `b` meets no obstacle and crosses no wall of the boundary.
bool HasLineOfSight(const Region& region, const Vector2& a, const Vector2& b);

/// Distance (m) from `p` to the nearest obstacle edge or wall; 0 when `p` is outside the boundary
/// or inside an obstacle.
double PointClearance(const Region& region, const Vector2& p);

/// Distance (m) from the segment [a, b] to the nearest obstacle edge or wall; 0 when the segment
/// crosses one, starts or ends outside the boundary or inside an obstacle.
double SegmentClearance(const Region& region, const Vector2& a, const Vector2& b);

}  // namespace vantage
