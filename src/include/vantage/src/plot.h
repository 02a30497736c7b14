#pragma once

/// @file
/// Figures drawn with PLplot (Cairo PNG driver): the evaluation heatmap of the paper's Figs. 2
/// and 3.

#include <optional>
#include <string>
#include <vector>

#include "vantage/src/geometry.h"
#include "vantage/src/placement.h"

namespace vantage {

/// What a heatmap figure shows. Plain value.
struct HeatmapFigure {
  EvaluationGrid grid;               ///< E over the plane (W, m); drawn as a colour map
  std::vector<Pose2> targets;        ///< drawn as dots with an arrow along the facing phi
  Region region;                     ///< boundary outline and filled obstacles
  std::optional<Placement> optimum;  ///< the optimum (marked with its aim); other maxima too
  std::string title;                 ///< figure title (literal); empty: one naming eq. 3 or eq. 5
  int width_px = 1000;               ///< PNG width (px)
  int height_px = 800;               ///< PNG height (px)
};

/// Writes the figure as a PNG: colour scale E in [0, 1] (viridis, fixed) with a labelled colour
/// bar, axes in metres with equal scale, the region's boundary, obstacles filled grey, targets
/// as red dots with facing arrows, the optimum as a white star with its aim and a label
/// "max E = ... at (x, y)", other maxima (not unique) as smaller stars.
/// The file is written to `path` + ".tmp<pid>" and renamed, so an interrupted run leaves no
/// partial PNG. Draws on a PLplot stream of its own (the caller's current stream is restored);
/// calls from several threads are serialised, since PLplot's state is global.
/// @throws InputError when the grid is empty or inconsistent (values.size() != nx * ny, step not
/// > 0), the size is not in [1, 16384] px, the pngcairo device is missing, or the file cannot be
/// written (naming the path).
void WriteHeatmapPng(const HeatmapFigure& figure, const std::string& path);

/// A camera robot on a map.
struct MapRobot {
  int id = 0;                   ///< robot id, drawn as "R<id>"
  Vector2 position{0.0, 0.0};   ///< camera position in W (m)
  double view_direction = 0.0;  ///< camera view direction in W (rad)
  double fov = 0.0;             ///< horizontal field of view (rad); 0 draws no wedge
  bool active = true;           ///< false draws a released robot in grey, without a wedge
};

/// A target on a map.
struct MapTarget {
  int id = 0;  ///< target id, drawn as "T<id>"
  Pose2 pose;  ///< position (m) and facing phi (rad) in W
};

/// A path drawn on a map.
struct MapPath {
  enum class Kind { kTarget, kRobot, kOptimum };
  Kind kind = Kind::kTarget;    ///< colour: targets red, robots blue, optimum green
  std::vector<Vector2> points;  ///< in W (m)
};

/// A top-down map: region, obstacles, targets with facing arrows, robots with their fields of
/// view, optional paths. Plain value.
struct MapFigure {
  Region region;                   ///< boundary (at least 3 vertices) and obstacles
  std::vector<MapTarget> targets;  ///< dots with an arrow along the facing
  std::vector<MapRobot> robots;    ///< squares with a field-of-view wedge
  std::vector<MapPath> paths;      ///< polylines
  double fov_range = 0.0;          ///< wedge length (m); 0 picks 15% of the map's extent
  std::string title;               ///< figure title; empty for "Top-down map"
  int width_px = 1000;             ///< PNG width (px)
  int height_px = 800;             ///< PNG height (px)
};

/// Writes the map as a PNG (temporary file, then rename).
/// @throws InputError when the region has fewer than 3 boundary vertices, the size is out of
/// range, or the file cannot be written (naming the path).
void WriteMapPng(const MapFigure& figure, const std::string& path);

}  // namespace vantage
