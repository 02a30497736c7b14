#pragma once

/// @file
/// A robot's proximity sensor: a planar range scanner at the base with a people detector, as
/// mobile robots carry for collision avoidance (e.g. a 2D lidar with a leg or body tracker). It
/// reports the bodies around the robot whatever its camera looks at, so navigation can keep out
/// of a target the camera has not found or has lost. The detector is modelled, not the scan:
/// every present target within range and in line of sight (walls and obstacles block it) is
/// reported as a disc about its footprint centre, with seeded Gaussian errors on its position and
/// velocity. It does not know which target it saw.
///
/// Frames: everything planar in W (m, m/s).

#include <cstdint>
#include <vector>

#include "vantage/core/geometry.h"
#include "vantage/model/scenario.h"
#include "vantage/sim/world.h"

namespace vantage::sim {

/// Parameters of the proximity sensor. Plain value; check with Validate().
struct ProximityConfig {
  /// Detection range (m) from the robot's centre to a body's centre. >= 0; 0 turns the sensor
  /// off. Longer sees walkers early enough to step aside (a robot needs about 2 s at 1 m/s^2 to
  /// clear a walker's path); real people detectors on 2D lidars reach 5-10 m.
  double range = 3.0;
  /// Standard deviation (m) of the reported position, per axis. >= 0. Larger: a wider berth is
  /// needed for the same safety.
  double position_sigma = 0.03;
  /// Standard deviation (m/s) of the reported velocity, per axis. >= 0.
  double velocity_sigma = 0.05;
};

/// @throws InputError naming the field and its value when a field is out of range.
void Validate(const ProximityConfig& config);

/// One body the sensor reports.
struct ProximityDetection {
  Vector2 p_W{0.0, 0.0};  ///< footprint centre in W (m)
  Vector2 v_W{0.0, 0.0};  ///< velocity in W (m/s)
  double radius = 0.0;    ///< radius of the footprint's enclosing disc (FootprintRadius, m)
};

/// What robot `robot` (index in scenario order) senses in `truth`, the errors drawn from `seed`
/// (the same seed gives the same errors). Detections in scenario order of the targets.
/// @throws InputError when the truth is not of this scenario or `robot` is out of range, or as
/// Validate.
std::vector<ProximityDetection> SenseProximity(const Scenario& scenario, const GroundTruth& truth,
                                               size_t robot, const ProximityConfig& config,
                                               std::uint64_t seed);

}  // namespace vantage::sim
