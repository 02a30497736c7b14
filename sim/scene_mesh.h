#pragma once

/// @file
/// Internal to vantage_sim: a RenderScene as triangles with texture coordinates and lit colours,
/// ready for glInterleavedArrays(GL_T2F_C4UB_V3F). No GL here, so it is testable on its own.

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "vantage/sim/render_scene.h"

namespace vantage::sim::internal {

/// One vertex, laid out as GL_T2F_C4UB_V3F: texture coordinates, RGBA colour, position in W (m).
struct Vertex {
  float s, t;
  std::uint8_t r, g, b, a;
  float x, y, z;
};
static_assert(sizeof(Vertex) == 24, "GL_T2F_C4UB_V3F expects 24-byte vertices");

/// The quad of one tag (two triangles), textured with its pattern: s, t in [0, 1] span the whole
/// pattern including the quiet zone.
struct TagQuad {
  std::string family;  ///< libapriltag family name
  int id = 0;          ///< tag id
  std::array<Vertex, 6> vertices;
};

/// Triangle lists of a scene, in the order the renderer draws them (nearest things first, so the
/// depth test rejects most hidden floor and wall fragments before they are shaded). Every
/// triangle runs counter-clockwise seen from the side it faces (outside a body, tag or obstacle,
/// the inside of the walls, above the floor), so back faces can be culled.
struct SceneMesh {
  std::vector<Vertex> bodies;    ///< target bodies, untextured
  std::vector<TagQuad> tags;     ///< one quad per tag
  std::vector<Vertex> surfaces;  ///< obstacles, walls, floor; s, t in kSurfaceTile units
};

/// Length (m) of one unit of the surface coordinates (s, t) of floors, walls and obstacles: the
/// renderer's surface pattern repeats every unit.
inline constexpr double kSurfaceTile = 2.0;

/// The cell counts of a tag pattern (see TagPattern).
struct TagGeometry {
  int total_width = 0;      ///< cells across the whole pattern
  int width_at_border = 0;  ///< cells across the black border
};

/// Returns the geometry of tag `id` of `family`, or throws InputError when there is no such tag.
using TagGeometryFunction = std::function<TagGeometry(const std::string& family, int id)>;

/// The triangles of the scene; `tag_geometry` sizes each tag's quad. Lighting is one fixed
/// directional light plus ambient, evaluated per vertex here (flat faces get one colour, so a tag
/// is uniformly lit).
/// @throws InputError for a body or tag size that is not positive, an unknown tag (from
/// `tag_geometry`) or a polygon that cannot be triangulated.
SceneMesh BuildSceneMesh(const RenderScene& scene, const TagGeometryFunction& tag_geometry);

/// Triangulates a simple polygon (either orientation) by ear clipping: index triples into its
/// vertices, counter-clockwise. n - 2 triangles.
/// @throws InputError when it finds no ear (the polygon is not simple).
std::vector<std::array<int, 3>> Triangulate(const Polygon& polygon);

}  // namespace vantage::sim::internal
