#include "vantage/placement/placement.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <queue>

#include "vantage/core/error.h"

namespace vantage {

void Validate(const PlacementOptions& options) {
  VANTAGE_THROW_UNLESS(std::isfinite(options.resolution_sigma) && options.resolution_sigma > 0.0,
                       "resolution_sigma is " << options.resolution_sigma);
  VANTAGE_THROW_UNLESS(options.unique_tolerance >= 0.0 && options.unique_tolerance < 1.0,
                       "unique_tolerance is " << options.unique_tolerance);
  VANTAGE_THROW_UNLESS(std::isfinite(options.separation_sigma) && options.separation_sigma > 0.0,
                       "separation_sigma is " << options.separation_sigma);
  VANTAGE_THROW_UNLESS(options.value_floor >= 0.0 && options.value_floor <= 1.0,
                       "value_floor is " << options.value_floor);
  VANTAGE_THROW_UNLESS(options.initial_grid >= 1, "initial_grid is " << options.initial_grid);
  VANTAGE_THROW_UNLESS(options.max_boxes >= 1, "max_boxes is " << options.max_boxes);
}

void ValidatePlacementInput(const std::vector<Pose2>& targets, const EvaluationParams& params,
                            const Region& region, const PlacementOptions& options) {
  Validate(params);
  Validate(options);
  ValidateRegion(region);
  VANTAGE_THROW_UNLESS(!targets.empty(), "the target list is empty");
  for (size_t k = 0; k < targets.size(); ++k) {
    const Pose2& t = targets[k];
    VANTAGE_THROW_UNLESS(
        std::isfinite(t.x) && std::isfinite(t.y) && std::isfinite(t.theta),
        "target " << k + 1 << " is (" << t.x << ", " << t.y << ", " << t.theta << ")");
    VANTAGE_THROW_UNLESS(
        Contains(region.boundary, t.position()),
        "target " << k + 1 << " at (" << t.x << ", " << t.y << ") is outside the region");
    const int obstacle = ObstacleAt(region, t.position());
    VANTAGE_THROW_UNLESS(obstacle < 0, "target " << k + 1 << " at (" << t.x << ", " << t.y
                                                 << ") is inside obstacle " << obstacle + 1);
  }
}

namespace {

// One target with what the bounds need precomputed.
struct PreparedTarget {
  Vector2 p_WG;
  Vector2 u_best;  // unit vector from the target toward the ideal camera bearing phi + alpha
};

struct Problem {
  const std::vector<Pose2>& targets;
  const EvaluationParams& params;
  const Region& region;
  std::vector<PreparedTarget> prepared;
  std::vector<size_t> convex_obstacles;
};

// EvaluateInRegion with the targets' unit vectors precomputed and the cheap factors first: the
// search's hot path.
double Evaluate(const Problem& problem, const Vector2& p) {
  const EvaluationParams& params = problem.params;
  if (!IsFree(problem.region, p)) return 0.0;
  double value = 1.0;
  for (const PreparedTarget& t : problem.prepared) {
    const Vector2 to_target = t.p_WG - p;
    const double distance = to_target.norm();
    if (distance == 0.0) return 0.0;
    const double z = (distance - params.d_opt) / params.sigma;
    value *= std::exp(-0.5 * z * z) * 0.5 * (1.0 - to_target.dot(t.u_best) / distance);
  }
  if (value == 0.0) return 0.0;
  if (params.clearance > 0.0 && PointClearance(problem.region, p) < params.clearance) return 0.0;
  for (const PreparedTarget& t : problem.prepared) {
    if (!HasLineOfSight(problem.region, p, t.p_WG)) return 0.0;
  }
  if (params.fov > 0.0 && problem.targets.size() > 1 &&
      AimAtGroup(p, problem.targets).span > params.fov) {
    return 0.0;
  }
  return value;
}

// Largest E_dist over the box: the distance interval from the target to the box, clamped at d_opt.
double DistBound(const Box2& box, const Vector2& t, double d_opt, double sigma) {
  const Vector2 nearest = t.cwiseMax(box.min).cwiseMin(box.max);
  const double d_min = (nearest - t).norm();
  const Vector2 far(std::max(std::abs(t.x() - box.min.x()), std::abs(t.x() - box.max.x())),
                    std::max(std::abs(t.y() - box.min.y()), std::abs(t.y() - box.max.y())));
  const double d_max = far.norm();
  const double d = std::clamp(d_opt, d_min, d_max);
  const double z = (d - d_opt) / sigma;
  return std::exp(-0.5 * z * z);
}

// Largest E_facing = 1/2 (1 + cos(bearing from target to camera - (phi + alpha))) over the box.
// It is 1 when the ray from the target along u_best meets the box; otherwise the nearest direction
// of the box's cone seen from the target is an extreme ray, which passes through a corner.
double FacingBound(const Box2& box, const PreparedTarget& target) {
  const Vector2& t = target.p_WG;
  if (box.Contains(t)) return 1.0;
  const double reach = (box.max - box.min).norm() + (box.center() - t).norm();
  if (SegmentIntersectsBox(t, t + reach * target.u_best, box)) return 1.0;
  const std::array<Vector2, 4> corners = {box.min, Vector2(box.max.x(), box.min.y()), box.max,
                                          Vector2(box.min.x(), box.max.y())};
  double best_cos = -1.0;
  for (const Vector2& c : corners) {
    const Vector2 d = c - t;
    best_cos = std::max(best_cos, d.dot(target.u_best) / d.norm());
  }
  return 0.5 * (1.0 + best_cos);
}

// A box whose centre is inside cannot be wholly outside; only then are the edges worth testing.
bool BoxOutsidePolygon(const Box2& box, const Polygon& polygon) {
  if (Contains(polygon, box.center())) return false;
  const auto& v = polygon.vertices;
  for (size_t i = 0; i < v.size(); ++i) {
    if (SegmentIntersectsBox(v[i], v[(i + 1) % v.size()], box)) return false;
  }
  return true;
}

bool BoxInsidePolygon(const Box2& box, const Polygon& polygon) {
  if (!Contains(polygon, box.center())) return false;
  const auto& v = polygon.vertices;
  for (size_t i = 0; i < v.size(); ++i) {
    if (SegmentIntersectsBox(v[i], v[(i + 1) % v.size()], box)) return false;
  }
  return true;
}

// The shadow of a convex obstacle seen from a point is convex, so a box whose four corners it
// hides is hidden whole.
bool BoxHidden(const Box2& box, const Vector2& t, const Obstacle& obstacle) {
  const std::array<Vector2, 4> corners = {box.min, Vector2(box.max.x(), box.min.y()), box.max,
                                          Vector2(box.min.x(), box.max.y())};
  for (const Vector2& c : corners) {
    if (!SegmentMeetsPolygon(t, c, obstacle.polygon)) return false;
  }
  return true;
}

// True when no point of the box can hold every target in the field of view. Moving the camera by
// at most h (the half-diagonal) turns the bearing of a target at distance r by at most asin(h / r),
// so the smallest arc holding all bearings shrinks by at most twice the largest such turn.
bool FovExcludesBox(const Problem& problem, const Box2& box) {
  const double fov = problem.params.fov;
  if (fov <= 0.0 || problem.targets.size() < 2) return false;
  const Vector2 c = box.center();
  const double h = 0.5 * (box.max - box.min).norm();
  double largest_turn = 0.0;
  for (const PreparedTarget& target : problem.prepared) {
    const double r = (target.p_WG - c).norm();
    if (r <= h) return false;
    largest_turn = std::max(largest_turn, std::asin(h / r));
  }
  return AimAtGroup(c, problem.targets).span - 2.0 * largest_turn > fov;
}

// An upper bound of E over the box; it is compared with `floor` as it is built so that the costly
// geometric tests run only for boxes that could still matter.
double UpperBound(const Problem& problem, const Box2& box, double floor) {
  double bound = 1.0;
  for (const PreparedTarget& target : problem.prepared) {
    bound *= DistBound(box, target.p_WG, problem.params.d_opt, problem.params.sigma) *
             FacingBound(box, target);
    if (bound < floor) return bound;
  }
  if (BoxOutsidePolygon(box, problem.region.boundary)) return 0.0;
  for (const Obstacle& obstacle : problem.region.obstacles) {
    if (obstacle.bounds.Contains(box.min) && obstacle.bounds.Contains(box.max) &&
        BoxInsidePolygon(box, obstacle.polygon)) {
      return 0.0;
    }
  }
  for (size_t index : problem.convex_obstacles) {
    const Obstacle& obstacle = problem.region.obstacles[index];
    for (const PreparedTarget& target : problem.prepared) {
      if (BoxHidden(box, target.p_WG, obstacle)) return 0.0;
    }
  }
  if (FovExcludesBox(problem, box)) return 0.0;
  return bound;
}

struct Cell {
  Box2 box;
  double upper = 0.0;
  double value = 0.0;  // E at the box centre
};

struct ByUpper {
  bool operator()(const Cell& a, const Cell& b) const { return a.upper < b.upper; }
};

LocalMaximum MakeMaximum(const Problem& problem, const Vector2& p) {
  return {p, AimAtGroup(p, problem.targets).aim, Evaluate(problem, p)};
}

// Groups near-best leaves into maxima: leaves within `separation` of each other join one group.
std::vector<std::vector<size_t>> GroupLeaves(const std::vector<Cell>& leaves, double separation) {
  std::vector<size_t> order(leaves.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return leaves[a].box.center().x() < leaves[b].box.center().x();
  });
  std::vector<size_t> parent(leaves.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (size_t a = 0; a < order.size(); ++a) {
    const Vector2 pa = leaves[order[a]].box.center();
    for (size_t b = a + 1; b < order.size(); ++b) {
      const Vector2 pb = leaves[order[b]].box.center();
      if (pb.x() - pa.x() > separation) break;
      if ((pb - pa).norm() <= separation) parent[find(order[a])] = find(order[b]);
    }
  }
  std::vector<std::vector<size_t>> groups;
  std::vector<int> group_of(leaves.size(), -1);
  for (size_t i = 0; i < leaves.size(); ++i) {
    const size_t root = find(i);
    if (group_of[root] < 0) {
      group_of[root] = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[group_of[root]].push_back(i);
  }
  return groups;
}

// Nelder-Mead maximisation of `value` from `start`; returns the best point and its value.
template <typename Value>
std::pair<Vector2, double> Maximise(const Value& value, const Vector2& start, double initial_step) {
  // Nelder-Mead on -E with the standard coefficients (reflection 1, expansion 2, contraction
  // 1/2, shrink 1/2). Infeasible points evaluate 0, which the simplex steps away from.
  auto f = [&](const Vector2& p) { return -value(p); };
  std::array<Vector2, 3> x = {start, start + Vector2(initial_step, 0.0),
                              start + Vector2(0.0, initial_step)};
  std::array<double, 3> fx = {f(x[0]), f(x[1]), f(x[2])};
  for (int iteration = 0; iteration < 400; ++iteration) {
    std::array<int, 3> o = {0, 1, 2};
    std::sort(o.begin(), o.end(), [&](int a, int b) { return fx[a] < fx[b]; });
    const Vector2 best = x[o[0]];
    const double size = std::max((x[o[1]] - best).norm(), (x[o[2]] - best).norm());
    if (size < 1e-9 || fx[o[2]] - fx[o[0]] < 1e-15 * (1.0 + std::abs(fx[o[0]]))) {
      if (size < 1e-7) break;
    }
    const Vector2 centroid = 0.5 * (x[o[0]] + x[o[1]]);
    const Vector2 worst = x[o[2]];
    const Vector2 reflected = centroid + (centroid - worst);
    const double f_reflected = f(reflected);
    if (f_reflected < fx[o[0]]) {
      const Vector2 expanded = centroid + 2.0 * (centroid - worst);
      const double f_expanded = f(expanded);
      if (f_expanded < f_reflected) {
        x[o[2]] = expanded;
        fx[o[2]] = f_expanded;
      } else {
        x[o[2]] = reflected;
        fx[o[2]] = f_reflected;
      }
      continue;
    }
    if (f_reflected < fx[o[1]]) {
      x[o[2]] = reflected;
      fx[o[2]] = f_reflected;
      continue;
    }
    const bool outside = f_reflected < fx[o[2]];
    const Vector2 contracted =
        outside ? centroid + 0.5 * (reflected - centroid) : centroid + 0.5 * (worst - centroid);
    const double f_contracted = f(contracted);
    if (f_contracted < (outside ? f_reflected : fx[o[2]])) {
      x[o[2]] = contracted;
      fx[o[2]] = f_contracted;
      continue;
    }
    for (int i : {o[1], o[2]}) {
      x[i] = best + 0.5 * (x[i] - best);
      fx[i] = f(x[i]);
    }
  }
  const int best = static_cast<int>(std::min_element(fx.begin(), fx.end()) - fx.begin());
  return {x[best], -fx[best]};
}

LocalMaximum Polish(const Problem& problem, const Vector2& start, double step) {
  const auto [p, value] =
      Maximise([&](const Vector2& q) { return Evaluate(problem, q); }, start, step);
  return {p, AimAtGroup(p, problem.targets).aim, value};
}

}  // namespace

LocalMaximum RefineLocally(const Vector2& start, double initial_step,
                           const std::vector<Pose2>& targets, const EvaluationParams& params,
                           const Region& region) {
  const auto [p, value] =
      Maximise([&](const Vector2& q) { return EvaluateInRegion(q, targets, params, region); },
               start, initial_step);
  return {p, AimAtGroup(p, targets).aim, value};
}

Placement OptimalPlacement(const std::vector<Pose2>& targets, const EvaluationParams& params,
                           const Region& region, const PlacementOptions& options) {
  ValidatePlacementInput(targets, params, region, options);
  Problem problem{targets, params, region, {}, {}};
  for (const Pose2& t : targets) {
    problem.prepared.push_back({t.position(), UnitVector(t.theta + params.view_angle)});
  }
  for (size_t i = 0; i < region.obstacles.size(); ++i) {
    if (region.obstacles[i].convex) problem.convex_obstacles.push_back(i);
  }

  // Candidate starting points: each target's own ideal camera position.
  LocalMaximum incumbent{targets.front().position(), 0.0, -1.0};
  for (const PreparedTarget& t : problem.prepared) {
    const LocalMaximum candidate = MakeMaximum(problem, t.p_WG + params.d_opt * t.u_best);
    if (candidate.value > incumbent.value) incumbent = candidate;
  }
  LocalMaximum seeded = incumbent;
  for (const Vector2& seed : options.seeds) {
    VANTAGE_THROW_UNLESS(seed.allFinite(),
                         "placement seed (" << seed.x() << ", " << seed.y() << ") is not finite");
    const LocalMaximum candidate = MakeMaximum(problem, seed);
    if (candidate.value > seeded.value) seeded = candidate;
  }
  if (targets.size() == 1 && incumbent.value > 0.0) {
    // Eq. (4) in closed form: E_dist = E_facing = 1 only at this point, so it is the unique
    // global maximum whenever a camera can stand there and see the target.
    Placement placement;
    placement.p_WC = incumbent.p_WC;
    placement.aim = incumbent.aim;
    placement.value = incumbent.value;
    placement.maxima = {incumbent};
    placement.closed_form = true;
    return placement;
  }

  // The tolerance is relative to the best value, so that weak optima (a spread-out group, a hidden
  // target) are judged as finely as strong ones.
  auto tolerance_of = [&](double best) { return options.unique_tolerance * best; };
  const double resolution = options.resolution_sigma * params.sigma;
  const Box2 bounds = BoundingBox(region.boundary);
  std::priority_queue<Cell, std::vector<Cell>, ByUpper> queue;
  std::vector<Cell> leaves;
  int examined = 0;
  double best_value = std::max(seeded.value, 0.0);
  Vector2 best_point = seeded.p_WC;

  auto consider = [&](const Box2& box) {
    ++examined;
    const double floor = std::max(best_value - tolerance_of(best_value), options.value_floor);
    const double upper = UpperBound(problem, box, floor);
    if (upper <= 0.0 || upper < floor) return;
    const double value = Evaluate(problem, box.center());
    if (value > best_value) {
      best_value = value;
      best_point = box.center();
    }
    queue.push({box, upper, value});
  };

  const int n = options.initial_grid;
  const Vector2 cell_size(bounds.width() / n, bounds.height() / n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const Vector2 lo = bounds.min + cell_size.cwiseProduct(Vector2(i, j));
      consider({lo, lo + cell_size});
    }
  }
  bool exhausted = false;
  while (!queue.empty()) {
    const Cell cell = queue.top();
    queue.pop();
    if (cell.upper <= 0.0 || cell.upper < best_value - tolerance_of(best_value) ||
        cell.upper < options.value_floor) {
      break;
    }
    if (std::max(cell.box.width(), cell.box.height()) <= resolution) {
      leaves.push_back(cell);
      continue;
    }
    if (examined >= options.max_boxes) {
      exhausted = true;
      leaves.push_back(cell);
      continue;
    }
    const Vector2 c = cell.box.center();
    const Box2& b = cell.box;
    consider({b.min, c});
    consider({Vector2(c.x(), b.min.y()), Vector2(b.max.x(), c.y())});
    consider({Vector2(b.min.x(), c.y()), Vector2(c.x(), b.max.y())});
    consider({c, b.max});
  }

  Placement placement;
  placement.boxes_examined = examined;
  placement.exhausted = exhausted;
  if (best_value <= 0.0 || best_value < options.value_floor) {
    // No free position sees every target, or none reaches the floor: report the best seen.
    const LocalMaximum seen = MakeMaximum(problem, best_point);
    placement.p_WC = seen.p_WC;
    placement.aim = seen.aim;
    placement.value = std::max(seen.value, 0.0);
    placement.unique = false;
    placement.below_floor = best_value < options.value_floor;
    if (seen.value > 0.0) placement.maxima = {seen};
    return placement;
  }

  std::vector<Cell> near_best;
  for (const Cell& leaf : leaves) {
    if (leaf.value >= best_value - tolerance_of(best_value)) near_best.push_back(leaf);
  }
  if (near_best.empty())
    near_best.push_back({Box2{best_point, best_point}, best_value, best_value});
  // Polish the best leaf of each group, and the best centre seen (it may belong to a box that was
  // split before it became a leaf); then merge those that converged together.
  std::vector<LocalMaximum> polished;
  const double separation = options.separation_sigma * params.sigma;
  for (const auto& group : GroupLeaves(near_best, separation)) {
    const size_t top = *std::max_element(group.begin(), group.end(), [&](size_t a, size_t b) {
      return near_best[a].value < near_best[b].value;
    });
    polished.push_back(Polish(problem, near_best[top].box.center(), resolution));
  }
  polished.push_back(Polish(problem, best_point, resolution));
  std::sort(polished.begin(), polished.end(),
            [](const LocalMaximum& a, const LocalMaximum& b) { return a.value > b.value; });
  const double best = polished.front().value;
  std::vector<LocalMaximum> maxima;
  for (const LocalMaximum& m : polished) {
    if (m.value < best - tolerance_of(best)) break;
    const bool near_kept = std::any_of(maxima.begin(), maxima.end(), [&](const LocalMaximum& k) {
      return (k.p_WC - m.p_WC).norm() <= separation;
    });
    if (!near_kept) maxima.push_back(m);
  }
  placement.p_WC = maxima.front().p_WC;
  placement.aim = maxima.front().aim;
  placement.value = maxima.front().value;
  placement.unique = maxima.size() == 1;
  placement.maxima = std::move(maxima);
  return placement;
}

EvaluationGrid SampleEvaluation(const std::vector<Pose2>& targets, const EvaluationParams& params,
                                const Region& region, const Box2& box, double step) {
  VANTAGE_THROW_UNLESS(std::isfinite(step) && step > 0.0, "grid step is " << step << " m");
  VANTAGE_THROW_UNLESS(box.width() >= 0.0 && box.height() >= 0.0,
                       "grid box is " << box.width() << " x " << box.height() << " m");
  const double nx = std::floor(box.width() / step + 1e-9) + 1.0;
  const double ny = std::floor(box.height() / step + 1e-9) + 1.0;
  VANTAGE_THROW_UNLESS(nx * ny <= 1e8, "grid of " << nx << " x " << ny << " nodes is too large");
  EvaluationGrid grid;
  grid.box = box;
  grid.step = step;
  grid.nx = static_cast<int>(nx);
  grid.ny = static_cast<int>(ny);
  grid.values.resize(static_cast<size_t>(grid.nx) * grid.ny);
  for (int j = 0; j < grid.ny; ++j) {
    for (int i = 0; i < grid.nx; ++i) {
      grid.values[static_cast<size_t>(j) * grid.nx + i] =
          EvaluateInRegion(grid.Node(i, j), targets, params, region);
    }
  }
  return grid;
}

LocalMaximum GridMaximum(const EvaluationGrid& grid, const std::vector<Pose2>& targets) {
  VANTAGE_DEMAND(!grid.values.empty());
  const size_t index = static_cast<size_t>(
      std::max_element(grid.values.begin(), grid.values.end()) - grid.values.begin());
  const Vector2 p = grid.Node(static_cast<int>(index % grid.nx), static_cast<int>(index / grid.nx));
  return {p, AimAtGroup(p, targets).aim, grid.values[index]};
}

}  // namespace vantage
