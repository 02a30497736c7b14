#pragma once

/// @file
/// Where targets go: a density of transited paths learned during a run, and the standby points
/// where robots without targets wait for targets to come. The paper's further work (section VI):
/// "learning about the most transited paths in the region, so that the sensors would gravitate
/// towards high-target-density areas".
///
/// The density is a grid of cells over the region's bounding box; every estimate adds the time
/// it was seen to its cell, old visits fade with a half-life, and the entrances start with a
/// prior (targets come in there). Plain values and pure functions.

#include <utility>
#include <vector>

#include "vantage/core/geometry.h"
#include "vantage/placement/evaluation.h"

namespace vantage {

/// How the density learns. Plain value; check with Validate().
struct TransitDensityConfig {
  /// Cell size (m). > 0. Smaller resolves paths more finely; the standby search costs grow with
  /// the square of the cell count.
  double cell = 1.0;
  /// Time (s) over which a visit's weight halves. > 0. Longer remembers old paths, shorter
  /// follows the present crowd.
  double half_life = 60.0;
  /// Weight (target-seconds) each entrance starts with, spread over the cells it crosses. >= 0;
  /// 0 learns from what is seen only.
  double entrance_prior = 2.0;
};

/// @throws InputError naming the field and its value when a field is out of range.
void Validate(const TransitDensityConfig& config);

/// A learned density of target visits. Plain value.
struct TransitDensity {
  Vector2 origin{0.0, 0.0};    ///< corner of cell (0, 0) in W (m)
  double cell = 1.0;           ///< cell size (m)
  int nx = 0;                  ///< cells along x
  int ny = 0;                  ///< cells along y
  std::vector<double> weight;  ///< target-seconds per cell, weight[j * nx + i], >= 0
};

/// An empty density over the region's bounding box, with the entrances' prior.
/// @throws InputError for an invalid config.
TransitDensity MakeTransitDensity(const Region& region,
                                  const std::vector<std::pair<Vector2, Vector2>>& entrances,
                                  const TransitDensityConfig& config);

/// The density after `dt` seconds (> 0) in which targets were estimated at `positions` (m, in W;
/// those outside the grid are ignored): every weight fades by 2^(-dt / half_life), then each
/// position adds dt to its cell.
/// @throws InputError for dt <= 0 or not finite, or an invalid config.
TransitDensity UpdateTransitDensity(TransitDensity density, const std::vector<Vector2>& positions,
                                    double dt, const TransitDensityConfig& config);

/// Where `count` waiting robots should stand (m, in W): greedily, the free points of a grid of the
/// density's cells that cover the most density not yet covered, a point covering a cell it sees
/// from between d_opt / 2 and d_opt + 2 sigma away. `covered` are positions already watching (the
/// observing cameras' goals); their cells count as covered. Fewer points when the rest would
/// cover less than a twentieth of the density. Deterministic.
std::vector<Vector2> StandbyPoints(const TransitDensity& density, const Region& region,
                                   const EvaluationParams& params, int count,
                                   const std::vector<Vector2>& covered);

/// The cells holding some density whose centres a camera at p_W (m, in W) sees within `range`
/// (m), in line of sight: what a released camera sweeping its pan could notice. Ascending.
std::vector<int> CellsInSight(const TransitDensity& density, const Region& region,
                              const Vector2& p_W, double range);

/// The density a robot at p_W (m, in W) would cover, as StandbyPoints counts it.
double CoveredDensity(const TransitDensity& density, const Region& region,
                      const EvaluationParams& params, const Vector2& p_W);

}  // namespace vantage
