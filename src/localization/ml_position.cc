#include "vantage/localization/ml_position.h"

#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "vantage/core/error.h"

namespace vantage::localization {

namespace {

// 2^-40 of a step is far below any useful tolerance: a direction that does not lower the cost
// by then only meets rounding, so the run is at its optimum to the cost's precision.
constexpr int kMaxHalvings = 40;

bool IsFinite(const Vector2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

void ValidatePrior(const PositionPrior& prior) {
  VANTAGE_THROW_UNLESS(IsFinite(prior.p_W),
                       "prior p_W is (" << prior.p_W.x() << ", " << prior.p_W.y() << ") m");
  VANTAGE_THROW_UNLESS(std::isfinite(prior.sigma_x) && prior.sigma_x > 0.0,
                       "prior sigma_x is " << prior.sigma_x << " m (> 0)");
  VANTAGE_THROW_UNLESS(std::isfinite(prior.sigma_y) && prior.sigma_y > 0.0,
                       "prior sigma_y is " << prior.sigma_y << " m (> 0)");
}

void ValidateRanges(const std::vector<RangeMeasurement>& ranges) {
  const size_t m = ranges.size();
  for (size_t i = 0; i < m; ++i) {
    const RangeMeasurement& r = ranges[i];
    VANTAGE_THROW_UNLESS(IsFinite(r.p_WU), "range " << i + 1 << " of " << m << " has p_WU ("
                                                    << r.p_WU.x() << ", " << r.p_WU.y() << ") m");
    VANTAGE_THROW_UNLESS(
        std::isfinite(r.range) && r.range >= 0.0,
        "range " << i + 1 << " of " << m << " has range " << r.range << " m (finite, >= 0)");
    VANTAGE_THROW_UNLESS(r.samples >= 1, "range " << i + 1 << " of " << m << " has samples "
                                                  << r.samples << " (>= 1)");
  }
}

void ValidateInput(const PositionPrior& prior, const std::vector<RangeMeasurement>& ranges,
                   const MlConfig& config) {
  Validate(config);
  ValidatePrior(prior);
  ValidateRanges(ranges);
}

// The standard deviation of rb(i), the mean of k independent pings.
double MeanRangeSigma(const RangeMeasurement& r, const MlConfig& config) {
  return config.sigma_b / std::sqrt(static_cast<double>(r.samples));
}

// The cost with the inputs already checked: the hot path of the line search.
double Cost(const Vector2& p_W, const PositionPrior& prior,
            const std::vector<RangeMeasurement>& ranges, const MlConfig& config) {
  const double ex = (p_W.x() - prior.p_W.x()) / prior.sigma_x;
  const double ey = (p_W.y() - prior.p_W.y()) / prior.sigma_y;
  double sum = ex * ex + ey * ey;
  for (const RangeMeasurement& r : ranges) {
    const double e = ((p_W - r.p_WU).norm() - r.range) / MeanRangeSigma(r, config);
    sum += e * e;
  }
  return 0.5 * sum;
}

// J^T J and J^T e of the whitened residuals e at p_W. The prior's rows make J^T J positive
// definite everywhere, so the Gauss-Newton system always has a unique solution.
struct NormalEquations {
  Eigen::Matrix2d information;
  Vector2 gradient;
};

NormalEquations Linearize(const Vector2& p_W, const PositionPrior& prior,
                          const std::vector<RangeMeasurement>& ranges, const MlConfig& config) {
  const double wx = 1.0 / prior.sigma_x;
  const double wy = 1.0 / prior.sigma_y;
  NormalEquations n;
  n.information << wx * wx, 0.0, 0.0, wy * wy;
  n.gradient = Vector2((p_W.x() - prior.p_W.x()) * wx * wx, (p_W.y() - prior.p_W.y()) * wy * wy);
  for (const RangeMeasurement& r : ranges) {
    const Vector2 p_UR_W = p_W - r.p_WU;
    const double distance = p_UR_W.norm();
    // The range has no derivative at the beacon itself; a zero row there lets the other terms
    // move the point off it, after which the ring pulls again.
    if (distance == 0.0) continue;
    const double w = 1.0 / MeanRangeSigma(r, config);
    const Vector2 row = (w / distance) * p_UR_W;
    n.information += row * row.transpose();
    n.gradient += (w * (distance - r.range)) * row;
  }
  return n;
}

struct Run {
  Vector2 p_W;
  double cost = 0.0;
  int iterations = 0;
  bool converged = false;
};

Run GaussNewton(const Vector2& start, const PositionPrior& prior,
                const std::vector<RangeMeasurement>& ranges, const MlConfig& config) {
  Run run{start, Cost(start, prior, ranges, config), 0, false};
  while (run.iterations < config.max_iterations) {
    ++run.iterations;
    const NormalEquations n = Linearize(run.p_W, prior, ranges, config);
    const Vector2 step = -n.information.llt().solve(n.gradient);
    // Gauss-Newton leaves out the rings' curvature, so a full step can overshoot a curved
    // valley: halve it until the cost falls. Only a strict fall counts, since near the optimum
    // the cost's rounding hides the remaining step, and a step that rounds to no change must end
    // the run rather than repeat.
    bool moved = false;
    double scale = 1.0;
    for (int h = 0; h <= kMaxHalvings && !moved; ++h, scale *= 0.5) {
      const Vector2 candidate = run.p_W + scale * step;
      const double cost = Cost(candidate, prior, ranges, config);
      if (cost < run.cost) {
        run.p_W = candidate;
        run.cost = cost;
        moved = true;
      }
    }
    if (!moved || step.norm() < config.tolerance) {
      run.converged = true;
      break;
    }
  }
  return run;
}

// Where two range circles meet; circles that noise keeps apart or nested give the midpoint of
// their closest approach, which lies on the line through the two beacons.
void AddCircleCrossings(const RangeMeasurement& a, const RangeMeasurement& b,
                        std::vector<Vector2>& starts) {
  const Vector2 p_U1U2_W = b.p_WU - a.p_WU;
  const double d = p_U1U2_W.norm();
  if (d == 0.0) return;
  const Vector2 u = p_U1U2_W / d;
  // Distance along u from A to the chord through both crossings (the radical line).
  const double along = (a.range * a.range - b.range * b.range + d * d) / (2.0 * d);
  const double half_chord_squared = a.range * a.range - along * along;
  if (half_chord_squared >= 0.0) {
    const Vector2 offset = std::sqrt(half_chord_squared) * Vector2(-u.y(), u.x());
    starts.push_back(a.p_WU + along * u + offset);
    starts.push_back(a.p_WU + along * u - offset);
    return;
  }
  // On the line, circle A is at +-r_a from A and circle B at d +- r_b: the closest pair.
  double best_gap = std::numeric_limits<double>::infinity();
  double best_along = 0.0;
  for (const double on_a : {a.range, -a.range}) {
    for (const double on_b : {d + b.range, d - b.range}) {
      if (std::abs(on_a - on_b) < best_gap) {
        best_gap = std::abs(on_a - on_b);
        best_along = 0.5 * (on_a + on_b);
      }
    }
  }
  starts.push_back(a.p_WU + best_along * u);
}

std::vector<Vector2> Starts(const PositionPrior& prior,
                            const std::vector<RangeMeasurement>& ranges) {
  // A prior on the beacon is equally near all of the ring; the likeliest of it lies along the
  // prior's loosest axis (the other axis is a saddle Gauss-Newton cannot leave).
  const Vector2 loosest = prior.sigma_x >= prior.sigma_y ? Vector2(1.0, 0.0) : Vector2(0.0, 1.0);
  std::vector<Vector2> starts = {prior.p_W};
  for (const RangeMeasurement& r : ranges) {
    const Vector2 p_UD_W = prior.p_W - r.p_WU;
    const double distance = p_UD_W.norm();
    starts.push_back(r.p_WU + r.range * (distance > 0.0 ? Vector2(p_UD_W / distance) : loosest));
  }
  for (size_t i = 0; i < ranges.size(); ++i) {
    for (size_t j = i + 1; j < ranges.size(); ++j) AddCircleCrossings(ranges[i], ranges[j], starts);
  }
  return starts;
}

}  // namespace

void Validate(const MlConfig& config) {
  VANTAGE_THROW_UNLESS(std::isfinite(config.sigma_b) && config.sigma_b > 0.0,
                       "sigma_b is " << config.sigma_b << " m (> 0)");
  VANTAGE_THROW_UNLESS(config.max_iterations >= 1,
                       "max_iterations is " << config.max_iterations << " (>= 1)");
  VANTAGE_THROW_UNLESS(std::isfinite(config.tolerance) && config.tolerance > 0.0,
                       "tolerance is " << config.tolerance << " m (> 0)");
}

double NegativeLogLikelihood(const Vector2& p_W, const PositionPrior& prior,
                             const std::vector<RangeMeasurement>& ranges, const MlConfig& config) {
  ValidateInput(prior, ranges, config);
  VANTAGE_THROW_UNLESS(IsFinite(p_W), "p_W is (" << p_W.x() << ", " << p_W.y() << ") m");
  return Cost(p_W, prior, ranges, config);
}

PositionEstimate MaximumLikelihoodPosition(const PositionPrior& prior,
                                           const std::vector<RangeMeasurement>& ranges,
                                           const MlConfig& config) {
  ValidateInput(prior, ranges, config);
  PositionEstimate estimate;
  if (ranges.empty()) {
    estimate.p_W = prior.p_W;
    estimate.covariance =
        Eigen::Vector2d(prior.sigma_x * prior.sigma_x, prior.sigma_y * prior.sigma_y).asDiagonal();
    estimate.converged = true;
    return estimate;
  }
  const std::vector<Vector2> starts = Starts(prior, ranges);
  Run best = GaussNewton(starts.front(), prior, ranges, config);
  for (size_t i = 1; i < starts.size(); ++i) {
    const Run run = GaussNewton(starts[i], prior, ranges, config);
    if (run.cost < best.cost) best = run;
  }
  estimate.p_W = best.p_W;
  const Eigen::Matrix2d covariance =
      Linearize(best.p_W, prior, ranges, config).information.inverse();
  // Exactly symmetric, whatever the rounding of the inverse.
  estimate.covariance = 0.5 * (covariance + covariance.transpose());
  estimate.cost = best.cost;
  estimate.iterations = best.iterations;
  estimate.converged = best.converged;
  return estimate;
}

}  // namespace vantage::localization
