#include "vantage/schedule/transit_density.h"

#include <algorithm>
#include <cmath>

#include "vantage/core/error.h"

namespace vantage {
namespace {

// The cell holding p, or -1 outside the grid.
int CellOf(const TransitDensity& d, const Vector2& p) {
  const int i = static_cast<int>(std::floor((p.x() - d.origin.x()) / d.cell));
  const int j = static_cast<int>(std::floor((p.y() - d.origin.y()) / d.cell));
  if (i < 0 || j < 0 || i >= d.nx || j >= d.ny) return -1;
  return j * d.nx + i;
}

Vector2 CentreOf(const TransitDensity& d, int k) {
  return d.origin + d.cell * Vector2(k % d.nx + 0.5, k / d.nx + 0.5);
}

// A robot can wait at p: free, and free half a metre around (its disc and a margin).
bool CanWait(const Region& region, const Vector2& p) {
  constexpr double kClearance = 0.45;
  if (!IsFree(region, p)) return false;
  for (const Vector2& d : {Vector2(kClearance, 0.0), Vector2(-kClearance, 0.0),
                           Vector2(0.0, kClearance), Vector2(0.0, -kClearance)}) {
    if (!IsFree(region, p + d)) return false;
  }
  return true;
}

bool Covers(const Region& region, const EvaluationParams& params, const Vector2& p,
            const Vector2& c) {
  const double d = (p - c).norm();
  return d >= 0.5 * params.d_opt && d <= params.d_opt + 2.0 * params.sigma &&
         HasLineOfSight(region, p, c);
}

}  // namespace

void Validate(const TransitDensityConfig& c) {
  VANTAGE_THROW_UNLESS(std::isfinite(c.cell) && c.cell > 0.0, "density cell is " << c.cell << " m");
  VANTAGE_THROW_UNLESS(std::isfinite(c.half_life) && c.half_life > 0.0,
                       "density half_life is " << c.half_life << " s");
  VANTAGE_THROW_UNLESS(std::isfinite(c.entrance_prior) && c.entrance_prior >= 0.0,
                       "density entrance_prior is " << c.entrance_prior);
}

TransitDensity MakeTransitDensity(const Region& region,
                                  const std::vector<std::pair<Vector2, Vector2>>& entrances,
                                  const TransitDensityConfig& config) {
  Validate(config);
  const Box2 box = BoundingBox(region.boundary);
  TransitDensity d;
  d.origin = box.min;
  d.cell = config.cell;
  d.nx = std::max(1, static_cast<int>(std::ceil(box.width() / config.cell)));
  d.ny = std::max(1, static_cast<int>(std::ceil(box.height() / config.cell)));
  d.weight.assign(static_cast<size_t>(d.nx) * d.ny, 0.0);
  for (const auto& [a, b] : entrances) {
    // The prior spread along the door, sampled twice per cell; a door on the far edge of the box
    // is pulled half a cell inside so its cells exist.
    const int samples = std::max(1, static_cast<int>(std::ceil(2.0 * (b - a).norm() / d.cell)));
    for (int s = 0; s < samples; ++s) {
      Vector2 p = a + (s + 0.5) / samples * (b - a);
      p = p.cwiseMax(box.min + Vector2::Constant(0.5 * d.cell))
              .cwiseMin(box.max - Vector2::Constant(0.5 * d.cell));
      const int k = CellOf(d, p);
      if (k >= 0) d.weight[k] += config.entrance_prior / samples;
    }
  }
  return d;
}

TransitDensity UpdateTransitDensity(TransitDensity density, const std::vector<Vector2>& positions,
                                    double dt, const TransitDensityConfig& config) {
  Validate(config);
  VANTAGE_THROW_UNLESS(std::isfinite(dt) && dt > 0.0, "density update dt is " << dt << " s");
  const double fade = std::exp2(-dt / config.half_life);
  for (double& w : density.weight) w *= fade;
  for (const Vector2& p : positions) {
    const int k = p.allFinite() ? CellOf(density, p) : -1;
    if (k >= 0) density.weight[k] += dt;
  }
  return density;
}

std::vector<int> CellsInSight(const TransitDensity& density, const Region& region,
                              const Vector2& p_W, double range) {
  std::vector<int> cells;
  for (size_t k = 0; k < density.weight.size(); ++k) {
    if (density.weight[k] <= 0.0) continue;
    const Vector2 c = CentreOf(density, static_cast<int>(k));
    if ((c - p_W).norm() <= range && HasLineOfSight(region, p_W, c)) {
      cells.push_back(static_cast<int>(k));
    }
  }
  return cells;
}

double CoveredDensity(const TransitDensity& density, const Region& region,
                      const EvaluationParams& params, const Vector2& p_W) {
  double sum = 0.0;
  for (size_t k = 0; k < density.weight.size(); ++k) {
    if (density.weight[k] <= 0.0) continue;
    if (Covers(region, params, p_W, CentreOf(density, static_cast<int>(k)))) {
      sum += density.weight[k];
    }
  }
  return sum;
}

std::vector<Vector2> StandbyPoints(const TransitDensity& density, const Region& region,
                                   const EvaluationParams& params, int count,
                                   const std::vector<Vector2>& covered) {
  std::vector<double> left = density.weight;
  const double peak = left.empty() ? 0.0 : *std::max_element(left.begin(), left.end());
  std::vector<int> cells;  // the cells worth covering
  for (size_t k = 0; k < left.size(); ++k) {
    if (left[k] > 1e-3 * peak && left[k] > 0.0) cells.push_back(static_cast<int>(k));
  }
  for (int k : cells) {
    for (const Vector2& p : covered) {
      if (Covers(region, params, p, CentreOf(density, k))) left[k] = 0.0;
    }
  }
  double total = 0.0;
  for (int k : cells) total += left[k];
  std::vector<Vector2> points;
  for (int n = 0; n < count && total > 0.0; ++n) {
    double best = 0.0;
    int best_k = -1;
    for (size_t k = 0; k < left.size(); ++k) {
      const Vector2 p = CentreOf(density, static_cast<int>(k));
      if (!CanWait(region, p)) continue;
      double gain = 0.0;
      for (int c : cells) {
        if (left[c] > 0.0 && Covers(region, params, p, CentreOf(density, c))) gain += left[c];
      }
      if (gain > best) {
        best = gain;
        best_k = static_cast<int>(k);
      }
    }
    if (best_k < 0 || best < 0.05 * total) break;
    const Vector2 p = CentreOf(density, best_k);
    points.push_back(p);
    for (int c : cells) {
      if (Covers(region, params, p, CentreOf(density, c))) left[c] = 0.0;
    }
  }
  return points;
}

}  // namespace vantage
