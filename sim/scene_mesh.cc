#include "scene_mesh.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "vantage/core/error.h"
#include "vantage/model/body_frames.h"

namespace vantage::sim::internal {
namespace {

// Facets of a cylinder's side: at 32 the silhouette of a 0.25 m radius body is off the true
// circle by at most 1.2 mm (under a pixel at 1 m). llvmpipe spends ~1-3 us per triangle, so
// facets are not free.
constexpr int kCylinderSegments = 32;

// Linear RGB colours (0-1) before shading.
struct Rgb {
  double r, g, b;
};
constexpr Rgb kFloorColour{0.80, 0.76, 0.68};
constexpr Rgb kWallColour{0.80, 0.82, 0.88};
constexpr Rgb kObstacleColour{0.66, 0.52, 0.40};
constexpr Rgb kTagColour{1.0, 1.0, 1.0};
constexpr Rgb kBodyPalette[] = {{0.20, 0.35, 0.65},
                                {0.65, 0.25, 0.20},
                                {0.25, 0.55, 0.30},
                                {0.60, 0.48, 0.15},
                                {0.45, 0.25, 0.55}};

// Half-Lambert shading (diffuse term (1 + n.l) / 2) under one light from above and off to the
// side: every face orientation gets its own brightness (0.52-0.88 over vertical faces),
// none goes black, and a flat face is uniform.
double Shade(const Eigen::Vector3d& normal) {
  static const Eigen::Vector3d kLight = Eigen::Vector3d(0.55, 0.3, 0.8).normalized();
  return 0.4 + 0.3 * (1.0 + normal.normalized().dot(kLight));
}

std::uint8_t ToByte(double value) {
  return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(value, 0.0, 1.0)));
}

Vertex MakeVertex(const Eigen::Vector3d& p_W, double s, double t, const Rgb& colour,
                  const Eigen::Vector3d& normal) {
  const double shade = Shade(normal);
  return Vertex{
      static_cast<float>(s),       static_cast<float>(t),       ToByte(colour.r * shade),
      ToByte(colour.g * shade),    ToByte(colour.b * shade),    255,
      static_cast<float>(p_W.x()), static_cast<float>(p_W.y()), static_cast<float>(p_W.z())};
}

// Two triangles a-b-c, a-c-d: counter-clockwise seen from the side a-b-c-d runs
// counter-clockwise.
void AddQuad(const Vertex& a, const Vertex& b, const Vertex& c, const Vertex& d,
             std::vector<Vertex>* out) {
  out->insert(out->end(), {a, b, c, a, c, d});
}

// Vertical quads over each edge of `polygon` from z = 0 to `height`, lit with normals pointing to
// the polygon's inside (`inward`) or outside. Texture s runs along the perimeter, t up.
void AddExtrudedSides(const Polygon& polygon, double height, bool inward, const Rgb& colour,
                      std::vector<Vertex>* out) {
  const auto& v = polygon.vertices;
  const bool ccw = SignedArea(polygon) > 0.0;
  double arc = 0.0;
  for (size_t i = 0; i < v.size(); ++i) {
    const Vector2& a = v[i];
    const Vector2& b = v[(i + 1) % v.size()];
    const Vector2 edge = b - a;
    // The left normal points inside a counter-clockwise polygon.
    Vector2 normal(-edge.y(), edge.x());
    if (ccw != inward) normal = -normal;
    const Eigen::Vector3d n(normal.x(), normal.y(), 0.0);
    const double s0 = arc / kSurfaceTile;
    arc += edge.norm();
    const double s1 = arc / kSurfaceTile;
    const double t1 = height / kSurfaceTile;
    const Vertex a0 = MakeVertex({a.x(), a.y(), 0.0}, s0, 0.0, colour, n);
    const Vertex b0 = MakeVertex({b.x(), b.y(), 0.0}, s1, 0.0, colour, n);
    const Vertex b1 = MakeVertex({b.x(), b.y(), height}, s1, t1, colour, n);
    const Vertex a1 = MakeVertex({a.x(), a.y(), height}, s0, t1, colour, n);
    // Seen from the right of a->b (outside a counter-clockwise polygon), a-b-top runs
    // counter-clockwise; seen from the left, the reverse does.
    const bool seen_from_right = (ccw != inward);
    if (seen_from_right) {
      AddQuad(a0, b0, b1, a1, out);
    } else {
      AddQuad(b0, a0, a1, b1, out);
    }
  }
}

// The polygon triangulated at height z, facing up, texture s, t = x, y over the tile.
void AddHorizontal(const Polygon& polygon, double z, const Rgb& colour, std::vector<Vertex>* out) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  for (const auto& triangle : Triangulate(polygon)) {
    for (int index : triangle) {
      const Vector2& p = polygon.vertices[index];
      out->push_back(
          MakeVertex({p.x(), p.y(), z}, p.x() / kSurfaceTile, p.y() / kSurfaceTile, colour, up));
    }
  }
}

void AddBox(const Eigen::Isometry3d& X_WG, const TargetBody& body, const Rgb& colour,
            std::vector<Vertex>* out) {
  const double hx = 0.5 * body.length;
  const double hy = 0.5 * body.width;
  const double h = body.height;
  // Corners in G: bottom ring 0-3 counter-clockwise from (-x, -y), top ring 4-7 above them.
  std::array<Eigen::Vector3d, 8> p;
  const double xs[4] = {-hx, hx, hx, -hx};
  const double ys[4] = {-hy, -hy, hy, hy};
  for (int i = 0; i < 4; ++i) {
    p[i] = X_WG * Eigen::Vector3d(xs[i], ys[i], 0.0);
    p[i + 4] = X_WG * Eigen::Vector3d(xs[i], ys[i], h);
  }
  const Eigen::Matrix3d& R = X_WG.linear();
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    // Side i runs from corner i to corner j; its outward normal is the right normal of that edge.
    const Eigen::Vector3d edge_G(xs[j] - xs[i], ys[j] - ys[i], 0.0);
    const Eigen::Vector3d n = R * Eigen::Vector3d(edge_G.y(), -edge_G.x(), 0.0);
    AddQuad(MakeVertex(p[i], 0, 0, colour, n), MakeVertex(p[j], 0, 0, colour, n),
            MakeVertex(p[j + 4], 0, 0, colour, n), MakeVertex(p[i + 4], 0, 0, colour, n), out);
  }
  const Eigen::Vector3d up = R.col(2);
  AddQuad(MakeVertex(p[4], 0, 0, colour, up), MakeVertex(p[5], 0, 0, colour, up),
          MakeVertex(p[6], 0, 0, colour, up), MakeVertex(p[7], 0, 0, colour, up), out);
}

void AddCylinder(const Eigen::Isometry3d& X_WG, const TargetBody& body, const Rgb& colour,
                 std::vector<Vertex>* out) {
  const double r = 0.5 * body.width;
  const double h = body.height;
  const Eigen::Matrix3d& R = X_WG.linear();
  const Eigen::Vector3d up = R.col(2);
  const Eigen::Vector3d top_centre = X_WG * Eigen::Vector3d(0.0, 0.0, h);
  for (int i = 0; i < kCylinderSegments; ++i) {
    const double a0 = 2.0 * M_PI * i / kCylinderSegments;
    const double a1 = 2.0 * M_PI * (i + 1) / kCylinderSegments;
    const Eigen::Vector3d d0(std::cos(a0), std::sin(a0), 0.0);
    const Eigen::Vector3d d1(std::cos(a1), std::sin(a1), 0.0);
    // Radial vertex normals shade the facets as one smooth surface.
    const Eigen::Vector3d n0 = R * d0;
    const Eigen::Vector3d n1 = R * d1;
    const Eigen::Vector3d b0 = X_WG * Eigen::Vector3d(r * d0);
    const Eigen::Vector3d b1 = X_WG * Eigen::Vector3d(r * d1);
    const Eigen::Vector3d t0 = X_WG * Eigen::Vector3d(r * d0 + h * Eigen::Vector3d::UnitZ());
    const Eigen::Vector3d t1 = X_WG * Eigen::Vector3d(r * d1 + h * Eigen::Vector3d::UnitZ());
    AddQuad(MakeVertex(b0, 0, 0, colour, n0), MakeVertex(b1, 0, 0, colour, n1),
            MakeVertex(t1, 0, 0, colour, n1), MakeVertex(t0, 0, 0, colour, n0), out);
    out->insert(out->end(), {MakeVertex(top_centre, 0, 0, colour, up),
                             MakeVertex(t0, 0, 0, colour, up), MakeVertex(t1, 0, 0, colour, up)});
  }
}

TagQuad MakeTagQuad(const RenderTarget& target, const TagSpec& tag, int total_width,
                    int width_at_border) {
  const Eigen::Isometry3d X_WT = target.X_WG * TagPoseInTarget(target.body, tag);
  const double half = 0.5 * tag.size * total_width / width_at_border;
  const Eigen::Vector3d outward = -X_WT.linear().col(2);
  // Tag-frame x and y grow with the pattern's columns and rows, so s, t follow x_T, y_T.
  auto corner = [&](double sx, double sy) {
    return MakeVertex(X_WT * Eigen::Vector3d(sx * half, sy * half, 0.0), 0.5 * (sx + 1.0),
                      0.5 * (sy + 1.0), kTagColour, outward);
  };
  TagQuad quad;
  quad.family = target.body.family;
  quad.id = tag.id;
  const Vertex top_left = corner(-1, -1), top_right = corner(1, -1);
  const Vertex bottom_right = corner(1, 1), bottom_left = corner(-1, 1);
  // Counter-clockwise as the viewer facing the tag sees it (x_T right, y_T down).
  quad.vertices = {top_left, bottom_left, bottom_right, top_left, bottom_right, top_right};
  return quad;
}

}  // namespace

std::vector<std::array<int, 3>> Triangulate(const Polygon& polygon) {
  const auto& v = polygon.vertices;
  VANTAGE_THROW_UNLESS(v.size() >= 3,
                       "cannot triangulate a polygon of " << v.size() << " vertices");
  std::vector<int> ring(v.size());
  std::iota(ring.begin(), ring.end(), 0);
  if (SignedArea(polygon) < 0.0) std::reverse(ring.begin(), ring.end());

  std::vector<std::array<int, 3>> triangles;
  triangles.reserve(v.size() - 2);
  while (ring.size() > 3) {
    const size_t n = ring.size();
    bool clipped = false;
    for (size_t i = 0; i < n && !clipped; ++i) {
      const int ia = ring[(i + n - 1) % n], ib = ring[i], ic = ring[(i + 1) % n];
      const Vector2 &a = v[ia], &b = v[ib], &c = v[ic];
      const double turn = Cross(b - a, c - b);
      if (turn == 0.0) {
        // A collinear vertex adds no area: drop it without a triangle.
        ring.erase(ring.begin() + static_cast<long>(i));
        clipped = true;
        break;
      }
      if (turn < 0.0) continue;  // reflex
      bool empty = true;
      for (int k : ring) {
        if (k == ia || k == ib || k == ic) continue;
        const Vector2& p = v[k];
        if (p == a || p == b || p == c) continue;
        if (Cross(b - a, p - a) >= 0.0 && Cross(c - b, p - b) >= 0.0 &&
            Cross(a - c, p - c) >= 0.0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      triangles.push_back({ia, ib, ic});
      ring.erase(ring.begin() + static_cast<long>(i));
      clipped = true;
    }
    VANTAGE_THROW_UNLESS(clipped, "cannot triangulate the polygon: it is not simple");
  }
  if (Cross(v[ring[1]] - v[ring[0]], v[ring[2]] - v[ring[1]]) != 0.0) {
    triangles.push_back({ring[0], ring[1], ring[2]});
  }
  return triangles;
}

SceneMesh BuildSceneMesh(const RenderScene& scene, const TagGeometryFunction& tag_geometry) {
  VANTAGE_THROW_UNLESS(std::isfinite(scene.wall_height) && scene.wall_height >= 0.0,
                       "scene wall_height is " << scene.wall_height);
  SceneMesh mesh;
  for (const RenderTarget& target : scene.targets) {
    const TargetBody& body = target.body;
    VANTAGE_THROW_UNLESS(body.length > 0.0 && body.width > 0.0 && body.height > 0.0,
                         "target " << target.id << " body is " << body.length << " x " << body.width
                                   << " x " << body.height << " m");
    const size_t palette = sizeof(kBodyPalette) / sizeof(kBodyPalette[0]);
    const Rgb& colour = kBodyPalette[static_cast<size_t>(std::abs(target.id)) % palette];
    if (body.shape == BodyShape::kBox) {
      AddBox(target.X_WG, body, colour, &mesh.bodies);
    } else {
      AddCylinder(target.X_WG, body, colour, &mesh.bodies);
    }
    for (const TagSpec& tag : body.tags) {
      VANTAGE_THROW_UNLESS(std::isfinite(tag.size) && tag.size > 0.0,
                           "target " << target.id << " tag " << tag.id << " size is " << tag.size);
      const TagGeometry geometry = tag_geometry(body.family, tag.id);
      VANTAGE_DEMAND(geometry.total_width > 0 && geometry.width_at_border > 0);
      mesh.tags.push_back(MakeTagQuad(target, tag, geometry.total_width, geometry.width_at_border));
    }
  }
  for (const Obstacle& obstacle : scene.region.obstacles) {
    AddExtrudedSides(obstacle.polygon, obstacle.height, /*inward=*/false, kObstacleColour,
                     &mesh.surfaces);
    AddHorizontal(obstacle.polygon, obstacle.height, kObstacleColour, &mesh.surfaces);
  }
  if (scene.wall_height > 0.0) {
    AddExtrudedSides(scene.region.boundary, scene.wall_height, /*inward=*/true, kWallColour,
                     &mesh.surfaces);
  }
  AddHorizontal(scene.region.boundary, 0.0, kFloorColour, &mesh.surfaces);
  return mesh;
}

}  // namespace vantage::sim::internal
