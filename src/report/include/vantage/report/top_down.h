#pragma once

/// @file
/// What a top-down view of the world frame W shows, written once for both of its drawers: the
/// PLplot map figures (WriteMapPng in plot.h: axes in metres, for reports) and the OpenCV video
/// canvas (DrawTopDown in simulation_video.h: fast enough for every video frame). Each draws what
/// its medium needs of the same scene.

#include <optional>
#include <string>
#include <vector>

#include "vantage/core/geometry.h"

namespace vantage {

/// A camera robot seen from above.
struct TopDownRobot {
  int id = 0;                   ///< robot id, labelled "R<id>"
  Vector2 position{0.0, 0.0};   ///< camera position in W (m)
  double view_direction = 0.0;  ///< camera view direction in W, counter-clockwise from +x (rad)
  double fov = 0.0;             ///< horizontal field of view (rad); <= 0 draws no wedge
  bool active = true;           ///< false: a released robot, grey, with no wedge and no lines
  std::vector<int> target_ids;  ///< the targets it observes (the video draws dashed lines)
};

/// A target seen from above.
struct TopDownTarget {
  int id = 0;                     ///< target id, labelled "T<id>"
  Pose2 pose;                     ///< true position (m) and facing phi (rad) in W
  std::optional<Pose2> estimate;  ///< the vision estimate in W, when there is one (video)
};

/// A path drawn from above.
struct TopDownPath {
  /// Colour and marks: targets red, robots blue (the video marks the start with a hollow
  /// square, as the paper's Figs. 4 and 6), the single-camera optimum green, and where a robot
  /// believed it was (its own localization) a thin dashed, lighter blue beside its true path.
  enum class Kind { kTarget, kRobot, kOptimum, kBelief };
  Kind kind = Kind::kTarget;    ///< what moved along it
  std::vector<Vector2> points;  ///< in W (m), oldest first
};

/// A localization landmark seen from above: an ultrasonic beacon (a small triangle) or a wall
/// tag (a bar along its plate, a tick toward where it faces).
struct TopDownLandmark {
  enum class Kind { kRangeBeacon, kWallTag };
  Kind kind = Kind::kRangeBeacon;  ///< what it is
  Vector2 position{0.0, 0.0};      ///< in W (m)
  double facing = 0.0;             ///< kWallTag: its outward normal in W (rad)
};

/// A top-down scene at one instant, or over a run (paths, targets sampled in time). Plain value.
struct TopDownScene {
  Region region;                       ///< boundary (at least 3 vertices) and obstacles in W (m)
  std::vector<TopDownRobot> robots;    ///< drawn in this order
  std::vector<TopDownTarget> targets;  ///< drawn in this order; an id may repeat over time
  std::vector<TopDownPath> paths;      ///< drawn in this order, under robots and targets
  std::vector<TopDownLandmark> landmarks;  ///< drawn over the region, under the paths
  std::string title;                       ///< e.g. the scenario and the policy; empty for none
  std::optional<double> time;              ///< simulated time (s), printed by the video
};

}  // namespace vantage
