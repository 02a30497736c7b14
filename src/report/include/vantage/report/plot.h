#pragma once

/// @file
/// Figures drawn with PLplot (Cairo PNG driver): the evaluation heatmap of the paper's Figs. 2
/// and 3, top-down maps, and line charts (time series, sweeps).

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vantage/core/geometry.h"
#include "vantage/placement/placement.h"
#include "vantage/report/top_down.h"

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

/// A top-down map figure: the scene (region, obstacles, targets with facing arrows, robots with
/// their fields of view, paths; its title, or "Top-down map") with axes in metres. Plain value.
struct MapFigure {
  TopDownScene scene;      ///< what is drawn; estimates, observed targets and time are not
  double fov_range = 0.0;  ///< wedge length (m); 0 picks 15% of the map's extent
  int width_px = 1000;     ///< PNG width (px)
  int height_px = 800;     ///< PNG height (px)
};

/// Writes the map as a PNG (temporary file, then rename).
/// @throws InputError when the region has fewer than 3 boundary vertices, the size is out of
/// range, or the file cannot be written (naming the path).
void WriteMapPng(const MapFigure& figure, const std::string& path);

/// One data series of a line panel.
struct PlotSeries {
  std::string label;            ///< legend text; empty keeps it out of the legend
  std::vector<Vector2> points;  ///< (x, y) in the panel's data units, drawn in order
  int colour = 0;               ///< index into a fixed qualitative, colour-blind-safe palette of 8
                                ///< (Okabe-Ito: blue, vermillion, bluish green, reddish purple,
                                ///< orange, sky blue, black, yellow); wraps, negatives too
  bool line = true;             ///< connect consecutive points
  bool markers = false;         ///< draw a marker (filled dot) at each point
  bool dashed = false;          ///< dashed line
};

/// A reference line across a panel (a threshold, an event time).
struct PlotMark {
  double value = 0.0;  ///< y of a horizontal line, or x of a vertical one (data units)
  std::string label;   ///< drawn beside the line; may be empty
};

/// One panel: axes, series, reference lines. Plain value.
struct LinePanel {
  std::string title;               ///< panel title above its axes; may be empty
  std::string x_label;             ///< x axis label, with its unit (e.g. "t [s]"); may be empty
  std::string y_label;             ///< y axis label, with its unit; may be empty
  std::vector<PlotSeries> series;  ///< drawn in order, later ones on top
  std::vector<PlotMark> horizontal_lines;  ///< e.g. the evaluation threshold (dashed, label at
                                           ///< the right end)
  std::vector<PlotMark> vertical_marks;    ///< e.g. handoff times (dashed grey, label at the top)
  /// Axis ranges (data units, min < max). Unset: the span of the series' points and the marks on
  /// that axis, with a 5 % margin each side; an axis with no data at all gets [0, 1] ([1, 10] for
  /// a logarithmic y), one whose data are all equal a range around that value.
  std::optional<std::pair<double, double>> x_range, y_range;
  bool log_y = false;  ///< logarithmic y axis (every y, y_range and horizontal line must be > 0)
};

/// Panels in a grid (row by row) on one page. Plain value.
struct LineFigure {
  std::string title;              ///< page title above the panels; may be empty
  std::vector<LinePanel> panels;  ///< at least one
  int columns = 1;                ///< panels per row (>= 1); rows follow from the panel count
  int width_px = 1000;            ///< PNG width (px), in [1, 16384]
  int height_px = 800;            ///< PNG height (px), in [1, 16384]
};

/// Writes the figure as a PNG (temporary file, then rename, like the others): each panel with a
/// light grid, its series in their palette colours, its reference lines, and a legend of the
/// labelled series in the inside corner that covers the fewest data (upper right on ties), on a
/// translucent white box. Text is literal ('#' is no PLplot escape). Thread-safe like the others.
/// @throws InputError for no panels, columns < 1, a size out of range, a non-finite point or
/// mark, a range with min >= max (or not finite), log_y with a y <= 0 (a point, the y range or a
/// horizontal line), a missing pngcairo device, or when the file cannot be written (naming the
/// path).
void WriteLineFigurePng(const LineFigure& figure, const std::string& path);

}  // namespace vantage
