#pragma once

/// @file
/// Optimal camera placement, eq. (4) of the paper: the camera position in the region S that
/// maximises E_total (one target) or E_combined (eq. 5, a list of targets), the camera aimed at
/// the targets. Also the paper's "no single global maximum" test used by the scheduler (IV.B).

#include <vector>

#include "vantage/core/geometry.h"
#include "vantage/placement/evaluation.h"

namespace vantage {

/// Options of the global search. Plain value; the defaults suit d_opt and sigma of any scale,
/// since the lengths are relative to sigma.
struct PlacementOptions {
  /// Search resolution, as a fraction of sigma: boxes this small are not split further. Smaller
  /// resolves nearby maxima and constrained optima more finely, at more evaluations. > 0.
  double resolution_sigma = 1.0 / 16.0;
  /// Tolerance on E, relative to the best value: a second maximum, separated from the best,
  /// whose value is at least best * (1 - unique_tolerance) makes the optimum not unique. Larger
  /// calls more optima ambiguous (and so, in the scheduler, adds cameras sooner). In [0, 1).
  double unique_tolerance = 0.01;
  /// Two near-best points closer than separation_sigma * sigma (m) belong to one maximum.
  /// Larger merges nearby maxima into one. > 0.
  double separation_sigma = 0.5;
  /// Boxes per axis of the first subdivision of the region's bounding box. >= 1.
  int initial_grid = 8;
  /// Values below this are of no interest (a scheduler asking "does this group reach the
  /// threshold?"): boxes whose upper bound is below it are dropped at once, which makes hopeless
  /// groups cheap. When no position reaches it, Placement::below_floor is set and the result is
  /// the best position seen, not a certified optimum. 0 searches everything. In [0, 1].
  double value_floor = 0.0;
  /// Extra candidate camera positions (m, in W) evaluated before the search. A good guess (the
  /// previous optimum moved with its targets) prunes more boxes early; the optimum found does not
  /// depend on the seeds.
  std::vector<Vector2> seeds;
  /// Upper limit on the boxes the search may examine; it stops there with the best found so far
  /// (Placement::exhausted). Bounds the time on degenerate inputs. >= 1.
  int max_boxes = 400000;
};

/// @throws InputError naming the field and its value when an option is out of range.
void Validate(const PlacementOptions& options);

/// A local maximum of the evaluation found by the search.
struct LocalMaximum {
  Vector2 p_WC{0.0, 0.0};  ///< camera position in W (m)
  double aim = 0.0;        ///< view direction centring the targets (rad, in (-pi, pi])
  double value = 0.0;      ///< E at p_WC, in [0, 1]
};

/// The result of eq. (4).
struct Placement {
  Vector2 p_WC{0.0, 0.0};  ///< optimal camera position in W (m)
  double aim = 0.0;        ///< view direction centring the targets, AimAtGroup (rad)
  double value = 0.0;      ///< E_combined (with region, obstacles and FOV term) at p_WC, [0, 1]
  /// False when a second maximum separated from the best reaches best * (1 - unique_tolerance) (the
  /// paper's "no single global maximum"), or when no position sees all targets (value 0).
  bool unique = true;
  /// Every separated maximum within the tolerance of the best, best first (so maxima[0] is
  /// the optimum itself). One entry when unique.
  std::vector<LocalMaximum> maxima;
  bool closed_form = false;  ///< true when the closed form for one target applied
  int boxes_examined = 0;    ///< boxes the branch-and-bound search examined (0: closed form)
  bool exhausted = false;    ///< true when the search stopped at PlacementOptions::max_boxes
  /// True when no position reaches PlacementOptions::value_floor; unique is then false.
  bool below_floor = false;
};

/// Checks the inputs of OptimalPlacement.
/// @throws InputError when targets is empty, a target pose is not finite, a target lies outside
/// the region's boundary or inside an obstacle (naming the target, from 1, and its position), or
/// params, options or region are invalid.
void ValidatePlacementInput(const std::vector<Pose2>& targets, const EvaluationParams& params,
                            const Region& region, const PlacementOptions& options);

/// Eq. (4) for one or more targets over `region`.
///
/// One target: the closed form x_opt = p_WG + d_opt * (cos(phi + alpha), sin(phi + alpha)) with
/// E = 1, when that point is free and sees the target; otherwise the search below.
///
/// Several targets, or a blocked closed form: a branch-and-bound global search. A box's upper
/// bound is the product over targets of the largest E_dist (the distance interval from the target
/// to the box) and the largest E_facing (1 when the ray from the target at phi + alpha meets the
/// box, else the best box corner), 0 for a box wholly outside the boundary, inside an obstacle, in
/// the shadow of a convex obstacle, or (FOV term on) where no point can hold the group within the
/// field of view; its lower bound is E at its centre. Boxes are split best
/// first until they reach the resolution; the near-best leaves are grouped into maxima, and each
/// maximum is polished with a Nelder-Mead simplex.
/// @throws InputError as ValidatePlacementInput.
Placement OptimalPlacement(const std::vector<Pose2>& targets, const EvaluationParams& params,
                           const Region& region, const PlacementOptions& options = {});

/// E sampled on a regular grid of nodes x_i = box.min.x + i * step, y_j = box.min.y + j * step.
struct EvaluationGrid {
  Box2 box;                    ///< sampled area (m); nodes run from box.min to at most box.max
  double step = 0.0;           ///< node spacing (m)
  int nx = 0;                  ///< nodes along x
  int ny = 0;                  ///< nodes along y
  std::vector<double> values;  ///< E at node (i, j) in values[j * nx + i], in [0, 1]

  Vector2 Node(int i, int j) const { return box.min + step * Vector2(i, j); }
};

/// Samples EvaluateInRegion over `box` with spacing `step` (m). The dense-grid baseline of eq. (4).
/// @throws InputError when step is not > 0 or the grid would exceed 10^8 nodes.
EvaluationGrid SampleEvaluation(const std::vector<Pose2>& targets, const EvaluationParams& params,
                                const Region& region, const Box2& box, double step);

/// The node of `grid` with the largest value, as a LocalMaximum (first node on ties).
LocalMaximum GridMaximum(const EvaluationGrid& grid, const std::vector<Pose2>& targets);

/// Polishes a point by a Nelder-Mead simplex (Lagarias et al., SIAM J. Optim. 9(1), 1998) on
/// EvaluateInRegion, starting with simplex edge `initial_step` (m). Returns the best point found.
LocalMaximum RefineLocally(const Vector2& start, double initial_step,
                           const std::vector<Pose2>& targets, const EvaluationParams& params,
                           const Region& region);

}  // namespace vantage
