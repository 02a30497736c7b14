#include "vantage/core/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "vantage/core/error.h"

namespace vantage {

double WrapAngle(double angle) {
  // remainder() maps to [-pi, pi]; fold -pi onto pi so the range is half-open.
  const double wrapped = std::remainder(angle, 2.0 * M_PI);
  return wrapped <= -M_PI ? wrapped + 2.0 * M_PI : wrapped;
}

Vector2 UnitVector(double angle) { return {std::cos(angle), std::sin(angle)}; }

double Cross(const Vector2& a, const Vector2& b) { return a.x() * b.y() - a.y() * b.x(); }

double SignedArea(const Polygon& polygon) {
  const auto& v = polygon.vertices;
  double twice_area = 0.0;
  for (size_t i = 0; i < v.size(); ++i) twice_area += Cross(v[i], v[(i + 1) % v.size()]);
  return 0.5 * twice_area;
}

bool IsConvex(const Polygon& polygon) {
  const auto& v = polygon.vertices;
  const size_t n = v.size();
  if (n < 3) return false;
  int sign = 0;
  for (size_t i = 0; i < n; ++i) {
    const double turn = Cross(v[(i + 1) % n] - v[i], v[(i + 2) % n] - v[(i + 1) % n]);
    if (turn == 0.0) continue;
    const int s = turn > 0.0 ? 1 : -1;
    if (sign != 0 && s != sign) return false;
    sign = s;
  }
  return sign != 0;
}

Box2 BoundingBox(const Polygon& polygon) {
  Box2 box{polygon.vertices.front(), polygon.vertices.front()};
  for (const Vector2& p : polygon.vertices) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

namespace {

// Orientation of c relative to the directed line a->b: +1 left, -1 right, 0 collinear.
int Orientation(const Vector2& a, const Vector2& b, const Vector2& c) {
  const double cross = Cross(b - a, c - a);
  return (cross > 0.0) - (cross < 0.0);
}

bool OnSegment(const Vector2& a, const Vector2& b, const Vector2& p) {
  return p.x() >= std::min(a.x(), b.x()) && p.x() <= std::max(a.x(), b.x()) &&
         p.y() >= std::min(a.y(), b.y()) && p.y() <= std::max(a.y(), b.y());
}

bool OnPolygonBoundary(const Polygon& polygon, const Vector2& p) {
  const auto& v = polygon.vertices;
  for (size_t i = 0; i < v.size(); ++i) {
    const Vector2& a = v[i];
    const Vector2& b = v[(i + 1) % v.size()];
    if (Orientation(a, b, p) == 0 && OnSegment(a, b, p)) return true;
  }
  return false;
}

// True when `p` is inside `polygon` or within `tolerance` (m) of its boundary; the tolerance
// absorbs the rounding of points computed on an edge.
bool ContainsWithTolerance(const Polygon& polygon, const Vector2& p, double tolerance) {
  if (Contains(polygon, p)) return true;
  const auto& v = polygon.vertices;
  for (size_t i = 0; i < v.size(); ++i) {
    const Vector2& a = v[i];
    const Vector2 ab = v[(i + 1) % v.size()] - a;
    const double length2 = ab.squaredNorm();
    const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
    if ((a + t * ab - p).norm() <= tolerance) return true;
  }
  return false;
}

// True when the closed segment [a, b] stays inside the boundary or on it: it crosses no wall
// properly and, where it touches the boundary (at a vertex, or with an end on a wall), every piece
// between the contacts lies inside. Touching does not block: both ends on a box region's walls see
// each other, but ends on the two inner walls of a U see each other only across the outside.
bool StaysWithinBoundary(const Polygon& boundary, const Vector2& a, const Vector2& b) {
  const auto& v = boundary.vertices;
  const Vector2 ab = b - a;
  const double length2 = ab.squaredNorm();
  bool touches = false;
  for (size_t i = 0; i < v.size(); ++i) {
    const Vector2& c = v[i];
    const Vector2& d = v[(i + 1) % v.size()];
    const int o1 = Orientation(a, b, c);
    const int o2 = Orientation(a, b, d);
    const int o3 = Orientation(c, d, a);
    const int o4 = Orientation(c, d, b);
    if (o1 * o2 < 0 && o3 * o4 < 0) return false;
    touches = touches || (o1 == 0 && OnSegment(a, b, c)) || (o3 == 0 && OnSegment(c, d, a)) ||
              (o4 == 0 && OnSegment(c, d, b));
  }
  if (!touches || length2 == 0.0) return true;  // no contact: wholly inside (ends are inside)
  // The segment may leave and re-enter only where it touches: test the middle of every piece
  // between consecutive contacts (segment parameters in [0, 1]).
  std::vector<double> contacts = {0.0, 1.0};
  for (const Vector2& c : v) {
    if (Orientation(a, b, c) == 0 && OnSegment(a, b, c)) {
      contacts.push_back((c - a).dot(ab) / length2);
    }
  }
  std::sort(contacts.begin(), contacts.end());
  const double tolerance = 1e-9 * (1.0 + a.cwiseAbs().maxCoeff() + b.cwiseAbs().maxCoeff());
  for (size_t k = 0; k + 1 < contacts.size(); ++k) {
    if (contacts[k + 1] - contacts[k] <= 1e-12) continue;
    const Vector2 middle = a + 0.5 * (contacts[k] + contacts[k + 1]) * ab;
    if (!ContainsWithTolerance(boundary, middle, tolerance)) return false;
  }
  return true;
}

}  // namespace

bool SegmentsIntersect(const Vector2& a, const Vector2& b, const Vector2& c, const Vector2& d) {
  const int o1 = Orientation(a, b, c);
  const int o2 = Orientation(a, b, d);
  const int o3 = Orientation(c, d, a);
  const int o4 = Orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && OnSegment(a, b, c)) || (o2 == 0 && OnSegment(a, b, d)) ||
         (o3 == 0 && OnSegment(c, d, a)) || (o4 == 0 && OnSegment(c, d, b));
}

bool SegmentIntersectsBox(const Vector2& a, const Vector2& b, const Box2& box) {
  // Liang-Barsky clipping of the segment against the box.
  double t0 = 0.0;
  double t1 = 1.0;
  const Vector2 d = b - a;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x() - box.min.x(), box.max.x() - a.x(), a.y() - box.min.y(),
                       box.max.y() - a.y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  return true;
}

bool Contains(const Polygon& polygon, const Vector2& p) {
  const auto& v = polygon.vertices;
  bool inside = false;
  for (size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    if ((v[i].y() > p.y()) != (v[j].y() > p.y())) {
      const double x_cross =
          v[j].x() + (p.y() - v[j].y()) * (v[i].x() - v[j].x()) / (v[i].y() - v[j].y());
      if (p.x() < x_cross) inside = !inside;
    }
  }
  return inside || OnPolygonBoundary(polygon, p);
}

bool SegmentMeetsPolygon(const Vector2& a, const Vector2& b, const Polygon& polygon) {
  const auto& v = polygon.vertices;
  for (size_t i = 0; i < v.size(); ++i) {
    if (SegmentsIntersect(a, b, v[i], v[(i + 1) % v.size()])) return true;
  }
  // No edge crossed: the segment is wholly inside or wholly outside.
  return Contains(polygon, a);
}

void ValidatePolygon(const Polygon& polygon, const std::string& name) {
  const auto& v = polygon.vertices;
  VANTAGE_THROW_UNLESS(v.size() >= 3, name << " has " << v.size() << " vertices");
  for (size_t i = 0; i < v.size(); ++i) {
    VANTAGE_THROW_UNLESS(v[i].allFinite(), name << " vertex " << i + 1 << " is (" << v[i].x()
                                                << ", " << v[i].y() << ")");
  }
  const double area = SignedArea(polygon);
  VANTAGE_THROW_UNLESS(std::abs(area) > 1e-12, name << " has area " << area << " m^2");
  const size_t n = v.size();
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      const bool crossing = SegmentsIntersect(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]);
      VANTAGE_THROW_UNLESS(!crossing,
                           name << " edges " << i + 1 << " and " << j + 1 << " intersect");
    }
  }
}

Obstacle MakeObstacle(Polygon polygon, double height, const std::string& name) {
  ValidatePolygon(polygon, name);
  VANTAGE_THROW_UNLESS(std::isfinite(height) && height > 0.0,
                       name << " height is " << height << " m");
  Obstacle obstacle;
  obstacle.convex = IsConvex(polygon);
  obstacle.bounds = BoundingBox(polygon);
  obstacle.polygon = std::move(polygon);
  obstacle.height = height;
  return obstacle;
}

Region MakeBoxRegion(double xmin, double ymin, double xmax, double ymax) {
  VANTAGE_THROW_UNLESS(std::isfinite(xmin) && std::isfinite(ymin) && std::isfinite(xmax) &&
                           std::isfinite(ymax) && xmin < xmax && ymin < ymax,
                       "bounds are " << xmin << "," << ymin << "," << xmax << "," << ymax
                                     << " (xmin,ymin,xmax,ymax)");
  Region region;
  region.boundary.vertices = {{xmin, ymin}, {xmax, ymin}, {xmax, ymax}, {xmin, ymax}};
  region.boundary_convex = true;
  return region;
}

Region MakeRegion(Polygon boundary, std::vector<Obstacle> obstacles) {
  Region region;
  region.boundary_convex = IsConvex(boundary);
  region.boundary = std::move(boundary);
  region.obstacles = std::move(obstacles);
  ValidateRegion(region);
  return region;
}

void ValidateRegion(const Region& region) {
  ValidatePolygon(region.boundary, "boundary");
  for (size_t i = 0; i < region.obstacles.size(); ++i) {
    const std::string name = "obstacle " + std::to_string(i + 1);
    const Obstacle& obstacle = region.obstacles[i];
    ValidatePolygon(obstacle.polygon, name);
    const auto& v = obstacle.polygon.vertices;
    for (const Vector2& p : v) {
      VANTAGE_THROW_UNLESS(Contains(region.boundary, p), name << " vertex (" << p.x() << ", "
                                                              << p.y()
                                                              << ") is outside the boundary");
    }
    // With a non-convex boundary an edge between two inside vertices can still leave it.
    for (size_t k = 0; k < v.size(); ++k) {
      VANTAGE_THROW_UNLESS(StaysWithinBoundary(region.boundary, v[k], v[(k + 1) % v.size()]),
                           name << " edge " << k + 1 << " passes outside the boundary");
    }
  }
}

int ObstacleAt(const Region& region, const Vector2& p) {
  for (size_t i = 0; i < region.obstacles.size(); ++i) {
    const Obstacle& obstacle = region.obstacles[i];
    if (obstacle.bounds.Contains(p) && Contains(obstacle.polygon, p)) return static_cast<int>(i);
  }
  return -1;
}

bool IsFree(const Region& region, const Vector2& p) {
  return Contains(region.boundary, p) && ObstacleAt(region, p) < 0;
}

bool HasLineOfSight(const Region& region, const Vector2& a, const Vector2& b) {
  for (const Obstacle& obstacle : region.obstacles) {
    if (!SegmentIntersectsBox(a, b, obstacle.bounds)) continue;
    if (SegmentMeetsPolygon(a, b, obstacle.polygon)) return false;
  }
  // A wall of the boundary blocks the view when the segment leaves the region; touching the
  // boundary (both ends on an edge of a box region, say) does not.
  return region.boundary_convex || StaysWithinBoundary(region.boundary, a, b);
}

namespace {

double PointSegmentDistance(const Vector2& p, const Vector2& a, const Vector2& b) {
  const Vector2 ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Distance between two closed segments: 0 when they meet, otherwise the smallest of the four
// endpoint-to-segment distances.
double SegmentSegmentDistance(const Vector2& a, const Vector2& b, const Vector2& c,
                              const Vector2& d) {
  if (SegmentsIntersect(a, b, c, d)) return 0.0;
  return std::min({PointSegmentDistance(a, c, d), PointSegmentDistance(b, c, d),
                   PointSegmentDistance(c, a, b), PointSegmentDistance(d, a, b)});
}

template <typename F>
void ForEachEdge(const Region& region, F&& f) {
  auto polygon_edges = [&f](const Polygon& polygon) {
    const size_t n = polygon.vertices.size();
    for (size_t i = 0; i < n; ++i) f(polygon.vertices[i], polygon.vertices[(i + 1) % n]);
  };
  polygon_edges(region.boundary);
  for (const Obstacle& obstacle : region.obstacles) polygon_edges(obstacle.polygon);
}

}  // namespace

double PointClearance(const Region& region, const Vector2& p) {
  if (!IsFree(region, p)) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  ForEachEdge(region, [&](const Vector2& a, const Vector2& b) {
    d = std::min(d, PointSegmentDistance(p, a, b));
  });
  return d;
}

double SegmentClearance(const Region& region, const Vector2& a, const Vector2& b) {
  if (!IsFree(region, a) || !IsFree(region, b)) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  ForEachEdge(region, [&](const Vector2& c, const Vector2& e) {
    d = std::min(d, SegmentSegmentDistance(a, b, c, e));
  });
  return d;
}

}  // namespace vantage
