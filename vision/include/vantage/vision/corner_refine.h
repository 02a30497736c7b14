#pragma once

/// @file
/// Sub-pixel refinement of a tag's corners from its black border's four edges: along each edge,
/// the edge's position on many short profiles across it (the centroid of the intensity gradient,
/// re-centred until it settles), a robust straight-line fit through those points, and the
/// corners as the intersections of adjacent lines. libapriltag's own refinement (refine_edges)
/// steps 0.25 px along each edge normal at truncated sample positions, which leaves its corners
/// up to 0.34 px off (mean 0.15 px) on exact renders (docs/benchmarks.md); a line fitted through
/// dozens of sub-pixel edge points is not limited by that step, and the corners' error is what
/// limits the facing accuracy of a small tag seen head-on (pose.h).

#include <array>
#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace vantage::vision {

/// Settings of the refinement. Plain copyable value.
struct CornerRefineConfig {
  /// The tag's black border is this many cells wide (tag36h11: 8; the family's width_at_border).
  /// Sets the profile length: profiles stay within one cell of the edge, so the next bit edge
  /// inside and the background beyond the white quiet zone are never seen. >= 3.
  int border_cells = 8;
  /// Tags whose cells, measured across any edge, are smaller than this (px) keep libapriltag's
  /// corners: profiles stay within 0.45 cell of the edge, and below ~0.9 px of half-length a
  /// blurred edge no longer fits (at 1.9 px cells, a 0.2 m tag 4 m away seen 60 degrees off,
  /// refined corners erred by up to 0.36 px, measured). Larger skips more small or oblique
  /// tags. > 0.
  double min_cell_px = 2.0;
  /// Edge profiles with less dark-to-bright contrast than this (grey levels) are dropped (a
  /// shadow, an occluder, a saturated patch). Larger rejects more weak edges. > 0.
  double min_contrast = 15.0;
  /// Refined corners farther than this (px) from libapriltag's are not trusted and the original
  /// corners are kept (a wrong fit from clutter near the tag). > 0.
  double max_shift_px = 1.5;
  /// A tag is aliased (a staircase of whole pixels: a point-sampled render, a thresholded or
  /// oversharpened image) and keeps libapriltag's corners, which were the better of the two on
  /// such images (ViSP point-sampled renders, docs/benchmarks.md), when the pixels next to its
  /// fitted edges are on average closer than this (a fraction of the edge's contrast) to the grey
  /// of the dark or the bright side, or fewer than three scanlines cross its edges with contrast.
  /// Pixels that integrate over their area, or optics that blur, are off by the edge's distance
  /// from a pixel boundary, 0.25 on average (measured: 0.2-0.4 on ViSP area-integrated renders,
  /// 0.06-0.35 on OSMesa's with edges along pixel rows); point samples only by the noise
  /// (measured: 0.01 at noise sigma 2, 0.03 at 6 grey levels of a 220-level contrast, so sigma
  /// above ~10 passes for graded). Higher falls back more often; 0 never does.
  double min_edge_grey = 0.045;
};

/// The refined corners (px, pixel-centre convention, same order as `corners_px`), or nothing
/// when the tag is too small, an edge has too few usable profiles or is aliased
/// (min_edge_grey), or the result moved more than max_shift_px (the caller keeps the
/// original corners). `grey` is the 8-bit image the corners
/// were detected in; `corners_px` are a convex quadrilateral of a dark border on a bright
/// surround (an AprilTag's black border inside its white quiet zone).
std::optional<std::array<Eigen::Vector2d, 4>> RefineTagCorners(
    const cv::Mat& grey, const std::array<Eigen::Vector2d, 4>& corners_px,
    const CornerRefineConfig& config = {});

}  // namespace vantage::vision
