#include "vantage/servo/navigation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "vantage/core/error.h"

namespace vantage::servo {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Position after one step at forward speed v and turn rate omega from `pose` (the exact arc the
// simulator follows).
Vector2 ArcEnd(const Pose2& pose, double v, double omega, double dt) {
  const double turn = omega * dt;
  if (std::abs(turn) < 1e-9) return pose.position() + v * dt * UnitVector(pose.theta + 0.5 * turn);
  const double radius = v / omega;
  return {pose.x + radius * (std::sin(pose.theta + turn) - std::sin(pose.theta)),
          pose.y - radius * (std::cos(pose.theta + turn) - std::cos(pose.theta))};
}

// The motion a candidate commits to: one step from p0 to p1 at velocity v1 (a straight segment,
// widened by `bulge` for an arc), then braking straight along `direction` over `brake` metres.
struct Motion {
  Vector2 p0, p1;
  Vector2 v1;          // velocity over the first step (m/s)
  Vector2 direction;   // unit braking direction (zero when at rest)
  double speed = 0.0;  // |v1| (m/s)
  double brake = 0.0;  // braking distance after the step (m)
  double bulge = 0.0;  // how far the true first-step path may stray from the chord (m)
};

// Position along the motion at time t (s) from now, braking at `a` (m/s^2).
Vector2 MotionAt(const Motion& m, double t, double a, double dt) {
  if (t <= dt) return m.p0 + (m.p1 - m.p0) * (t / dt);
  const double tau = std::min(t - dt, m.speed / a);
  return m.p1 + m.direction * (m.speed * tau - 0.5 * a * tau * tau);
}

struct Assessment {
  bool admissible = false;
  bool walls_ok = false;   // clear of the walls and obstacles (the discs aside)
  double clearance = 0.0;  // static clearance of the whole motion (m)
  double penalty = 0.0;    // margin penalty (m^2)
};

Assessment Assess(const Region& region, const std::vector<DiscObstacle>& others,
                  const NavigationConfig& config, double a, double dt, const Motion& m,
                  double clearance_now, const std::vector<double>& distance_now) {
  Assessment result;
  const Vector2 end = m.p1 + m.direction * m.brake;
  const double c =
      std::min(SegmentClearance(region, m.p0, m.p1) - m.bulge, SegmentClearance(region, m.p1, end));
  result.clearance = c;
  const double r = config.robot_radius;
  // A robot already inside its radius (placed there) may move, but never closer.
  const double required = std::min(r, clearance_now - 1e-9);
  if (!(c >= required) || c <= 0.0) return result;
  result.walls_ok = true;
  const double deficit = std::max(0.0, r + config.clearance_margin - c);
  result.penalty = deficit * deficit;

  // Other robots: sample the motion every step until it is at rest. Another robot is within
  // 0.5 a t (t + dt) of its constant-velocity prediction at time t; between samples two discs
  // close in by at most (relative speed) * dt / 2.
  const double horizon = dt + m.speed / a;
  const int samples = static_cast<int>(std::ceil(horizon / dt)) + 1;
  // The smallest distance (m) beyond the requirement of disc i, following the motion braked
  // (`keep_going` false) or held at v1; -infinity when it comes too close.
  const auto worst_of = [&](size_t i, bool keep_going) {
    const DiscObstacle& o = others[i];
    const double sum = r + o.radius;
    const bool overlapping = distance_now[i] < sum;  // placed so: only never closer
    double worst = kInf;
    for (int k = 0; k <= samples; ++k) {
      const double t = std::min(horizon, k * dt);
      const Vector2 q = keep_going ? Vector2(m.p0 + m.v1 * t) : MotionAt(m, t, a, dt);
      const double d = (q - (o.position + t * o.velocity)).norm();
      if (overlapping) {
        if (d < distance_now[i] - 1e-9) return -kInf;
        continue;
      }
      const double slack = 0.5 * (m.speed + o.velocity.norm() + o.max_acceleration * t) * dt;
      const double need = sum + slack + 0.5 * o.max_acceleration * t * (t + dt);
      if (d < need) return -kInf;
      worst = std::min(worst, d - need);
    }
    return worst;
  };
  for (size_t i = 0; i < others.size(); ++i) {
    double worst = worst_of(i, false);
    // Braking is no escape from a walker who keeps their course: the robot may keep going past
    // them instead (the walls are checked on the braked path, which the next step keeps).
    if (!others[i].gives_way) worst = std::max(worst, worst_of(i, true));
    if (worst == -kInf) return result;
    const double gap = std::max(0.0, config.clearance_margin - worst);
    result.penalty += gap * gap;
  }
  result.admissible = true;
  return result;
}

// How far (m) motion `m` comes inside what the discs require at its worst, over the first
// `horizon` seconds (the robot at rest once it has braked): Assess's requirement, over one
// horizon for every candidate so that a slow one is not favoured for being looked at briefly,
// and for a disc already too close as well, so that the least violation opens the gap. Kept
// apart for the discs that give way (robots) and those that do not (walkers).
struct Violations {
  double robots = 0.0;
  double walkers = 0.0;
};

Violations Violation(const std::vector<DiscObstacle>& others, const NavigationConfig& config,
                     double a, double dt, const Motion& m, double horizon) {
  const int samples = static_cast<int>(std::ceil(horizon / dt)) + 1;
  Violations violation;
  for (size_t i = 0; i < others.size(); ++i) {
    const DiscObstacle& o = others[i];
    const double sum = config.robot_radius + o.radius;
    // Against a robot, contact on its present course: its reachable set grows alike for every
    // candidate and would hide which of them runs into it.
    const double spread = o.gives_way ? 0.0 : o.max_acceleration;
    double& worst = o.gives_way ? violation.robots : violation.walkers;
    for (int k = 0; k <= samples; ++k) {
      const double t = std::min(horizon, k * dt);
      const double d = (MotionAt(m, t, a, dt) - (o.position + t * o.velocity)).norm();
      const double slack = 0.5 * (m.speed + o.velocity.norm() + spread * t) * dt;
      worst = std::max(worst, sum + slack + 0.5 * spread * t * (t + dt) - d);
    }
  }
  return violation;
}

// The fallback when no motion is admissible: of the motions clear of the walls, the one that
// comes least into contact with the other robots on their present course, then violates the
// walkers' reachable sets least (nearest the preferred velocity among near-equals). A robot that a
// walker (who does not give way) is closing in on then backs away from it instead of braking to a
// stop in its path, but not into another robot: a walker's disc carries a berth beyond its body
// (its margin), a robot's is its body, and a robot squeezed between walkers and a robot would
// otherwise trade the walkers' berth for contact with the robot.
struct Fallback {
  // Violations within this (m) are equal, and the preferred velocity decides between them: it
  // comes from a longer look ahead (Evade) than this filter's.
  static constexpr double kTie = 0.01;
  // Against robots the candidates of one step differ by millimetres (their velocities by
  // max_acceleration * dt): a centimetre would tie them all.
  static constexpr double kRobotTie = 1e-4;
  Violations violation{kInf, kInf};
  double error = kInf;
  size_t index = 0;
  void Offer(const Violations& candidate_violation, double candidate_error, size_t candidate) {
    const auto better = [&] {
      if (candidate_violation.robots < violation.robots - kRobotTie) return true;
      if (candidate_violation.robots > violation.robots + kRobotTie) return false;
      if (candidate_violation.walkers < violation.walkers - kTie) return true;
      if (candidate_violation.walkers > violation.walkers + kTie) return false;
      return candidate_error < error;
    };
    if (better()) {
      violation = candidate_violation;
      error = candidate_error;
      index = candidate;
    }
  }
};

void CheckFinite(const Vector2& v, const char* name) {
  VANTAGE_THROW_UNLESS(v.allFinite(), name << " is not finite: (" << v.x() << ", " << v.y() << ")");
}

void CheckCommon(const std::vector<DiscObstacle>& others, const NavigationConfig& config,
                 double dt) {
  Validate(config);
  VANTAGE_THROW_UNLESS(std::isfinite(dt) && dt > 0.0, "navigation dt is " << dt << " s");
  for (size_t i = 0; i < others.size(); ++i) {
    VANTAGE_THROW_UNLESS(
        others[i].position.allFinite() && others[i].velocity.allFinite() &&
            std::isfinite(others[i].radius) && others[i].radius > 0.0,
        "other robot " << i << " is not a finite disc (radius " << others[i].radius << " m)");
    VANTAGE_THROW_UNLESS(
        std::isfinite(others[i].max_acceleration) && others[i].max_acceleration >= 0.0,
        "other robot " << i << " max_acceleration is " << others[i].max_acceleration << " m/s^2");
  }
}

// Current centre distances to the other robots: when a robot is already closer than allowed
// (placed there), moves that do not close in further stay admissible.
std::vector<double> DistancesNow(const std::vector<DiscObstacle>& others, const Vector2& p) {
  std::vector<double> d;
  d.reserve(others.size());
  for (const DiscObstacle& o : others) d.push_back((o.position - p).norm());
  return d;
}

}  // namespace

void Validate(const NavigationConfig& config) {
  VANTAGE_THROW_UNLESS(std::isfinite(config.robot_radius) && config.robot_radius > 0.0,
                       "navigation robot_radius is " << config.robot_radius << " m");
  VANTAGE_THROW_UNLESS(std::isfinite(config.clearance_margin) && config.clearance_margin >= 0.0,
                       "navigation clearance_margin is " << config.clearance_margin << " m");
  VANTAGE_THROW_UNLESS(std::isfinite(config.margin_weight) && config.margin_weight >= 0.0,
                       "navigation margin_weight is " << config.margin_weight);
  VANTAGE_THROW_UNLESS(config.samples >= 4 && config.samples <= 64,
                       "navigation samples is " << config.samples);
  VANTAGE_THROW_UNLESS(std::isfinite(config.goal_tolerance) && config.goal_tolerance > 0.0,
                       "navigation goal_tolerance is " << config.goal_tolerance << " m");
}

std::vector<Vector2> PlanPath(const Region& region, const Vector2& start, const Vector2& goal,
                              double clearance) {
  const double c_start = PointClearance(region, start);
  const double c_goal = PointClearance(region, goal);
  if (c_start <= 1e-6 || c_goal <= 1e-6) return {};
  // A start or goal closer than `clearance` to an obstacle is still usable: segments touching it
  // need only its own clearance.
  auto clear = [&region, clearance](const Vector2& a, double ca, const Vector2& b, double cb) {
    const double need = 0.999 * std::min({clearance, ca, cb});
    return SegmentClearance(region, a, b) >= need;
  };
  if (clear(start, c_start, goal, c_goal)) return {goal};

  // Nodes: 0 start, 1 goal, then every polygon vertex pushed out along its bisector far enough
  // that both adjacent edges' lines are 1.05 clearance away.
  std::vector<Vector2> nodes{start, goal};
  std::vector<double> node_clearance{c_start, c_goal};
  auto add_vertices = [&](const Polygon& polygon, bool is_boundary) {
    const size_t n = polygon.vertices.size();
    const double orientation =
        (SignedArea(polygon) > 0.0 ? 1.0 : -1.0) * (is_boundary ? -1.0 : 1.0);
    for (size_t i = 0; i < n; ++i) {
      const Vector2& prev = polygon.vertices[(i + n - 1) % n];
      const Vector2& v = polygon.vertices[i];
      const Vector2& next = polygon.vertices[(i + 1) % n];
      const Vector2 d1 = (v - prev).normalized();
      const Vector2 d2 = (next - v).normalized();
      const Vector2 n1 = orientation * Vector2(d1.y(), -d1.x());
      const Vector2 n2 = orientation * Vector2(d2.y(), -d2.x());
      Vector2 m = n1 + n2;
      if (m.norm() < 1e-9) m = n1;
      m.normalize();
      const double offset = 1.05 * clearance / std::max(m.dot(n1), 0.2);
      const Vector2 node = v + offset * m;
      const double c = PointClearance(region, node);
      if (c >= 0.999 * clearance) {
        nodes.push_back(node);
        node_clearance.push_back(c);
      }
    }
  };
  add_vertices(region.boundary, true);
  for (const Obstacle& obstacle : region.obstacles) add_vertices(obstacle.polygon, false);

  // Dijkstra over the visibility graph, edges tested lazily.
  const size_t n = nodes.size();
  std::vector<double> cost(n, kInf);
  std::vector<int> parent(n, -1);
  std::vector<bool> done(n, false);
  cost[0] = 0.0;
  for (;;) {
    int u = -1;
    for (size_t i = 0; i < n; ++i) {
      if (!done[i] && cost[i] < kInf && (u < 0 || cost[i] < cost[u])) u = static_cast<int>(i);
    }
    if (u < 0 || u == 1) break;
    done[u] = true;
    for (size_t w = 1; w < n; ++w) {
      if (done[w]) continue;
      const double candidate = cost[u] + (nodes[w] - nodes[u]).norm();
      if (candidate >= cost[w]) continue;
      if (!clear(nodes[u], node_clearance[u], nodes[w], node_clearance[w])) continue;
      cost[w] = candidate;
      parent[w] = u;
    }
  }
  if (parent[1] < 0) return {};
  std::vector<Vector2> path;
  for (int i = 1; i != 0; i = parent[i]) path.push_back(nodes[i]);
  std::reverse(path.begin(), path.end());
  return path;
}

SafeCommand SafeHolonomic(const Region& region, const std::vector<DiscObstacle>& others,
                          const NavigationConfig& config, const RobotSpec& spec,
                          const Vector2& position, const Vector2& velocity_W,
                          const Vector2& preferred_W, double dt) {
  CheckCommon(others, config, dt);
  CheckFinite(position, "navigation position");
  CheckFinite(velocity_W, "navigation velocity_W");
  CheckFinite(preferred_W, "navigation preferred velocity");
  const double a = spec.max_acceleration;
  const double window = a * dt;
  auto limit = [&spec](Vector2 v) {
    if (v.norm() > spec.max_speed) v *= spec.max_speed / v.norm();
    return v;
  };
  auto reachable = [&](const Vector2& v) {
    Vector2 dv = v - velocity_W;
    if (dv.norm() > window) dv *= window / dv.norm();
    return limit(velocity_W + dv);
  };

  std::vector<Vector2> candidates{reachable(preferred_W), reachable(Vector2::Zero()),
                                  limit(velocity_W)};
  const int rings = 3;
  for (int ring = 1; ring <= rings; ++ring) {
    for (int k = 0; k < config.samples; ++k) {
      const double angle = 2.0 * M_PI * k / config.samples;
      candidates.push_back(limit(velocity_W + (window * ring / rings) * UnitVector(angle)));
    }
  }

  const double clearance_now = PointClearance(region, position);
  const std::vector<double> distance_now = DistancesNow(others, position);
  const auto motion = [&](const Vector2& v) {
    Motion m;
    m.p0 = position;
    m.p1 = position + v * dt;
    m.v1 = v;
    m.speed = v.norm();
    m.direction = m.speed > 1e-12 ? Vector2(v / m.speed) : Vector2::Zero();
    m.brake = m.speed * m.speed / (2.0 * a) + 1e-4;
    return m;
  };
  SafeCommand best;
  double best_cost = kInf;
  std::vector<size_t> clear_of_walls;
  std::vector<double> wall_clearance(candidates.size(), clearance_now);
  for (size_t i = 0; i < candidates.size(); ++i) {
    const Vector2& v = candidates[i];
    // The penalty only adds: a candidate whose velocity error alone loses needs no check.
    if ((v - preferred_W).squaredNorm() >= best_cost) continue;
    const Motion m = motion(v);
    const Assessment assessment =
        Assess(region, others, config, a, dt, m, clearance_now, distance_now);
    wall_clearance[i] = assessment.clearance;
    if (assessment.walls_ok && !assessment.admissible) clear_of_walls.push_back(i);
    if (!assessment.admissible) continue;
    const double cost = (v - preferred_W).squaredNorm() + config.margin_weight * assessment.penalty;
    if (cost < best_cost) {
      best_cost = cost;
      best.velocity_W = v;
      best.clearance = assessment.clearance;
      best.modified = i != 0;
    }
  }
  if (best_cost == kInf && !clear_of_walls.empty()) {
    Fallback fallback;
    const double horizon = dt + spec.max_speed / a;
    for (size_t i : clear_of_walls) {
      fallback.Offer(Violation(others, config, a, dt, motion(candidates[i]), horizon),
                     (candidates[i] - preferred_W).squaredNorm(), i);
    }
    best.velocity_W = candidates[fallback.index];
    best.braking = true;
    best.modified = true;
    best.clearance = wall_clearance[fallback.index];
  } else if (best_cost == kInf) {
    // Nothing clear of the walls: brake along the path checked on the previous step.
    best.velocity_W = reachable(Vector2::Zero());
    best.braking = true;
    best.modified = true;
    best.clearance = clearance_now;
  }
  return best;
}

SafeCommand SafeUnicycle(const Region& region, const std::vector<DiscObstacle>& others,
                         const NavigationConfig& config, const RobotSpec& spec, const Pose2& pose,
                         double forward_speed, double preferred_speed, double preferred_turn_rate,
                         double dt) {
  CheckCommon(others, config, dt);
  CheckFinite(pose.position(), "navigation position");
  VANTAGE_THROW_UNLESS(std::isfinite(pose.theta) && std::isfinite(forward_speed) &&
                           std::isfinite(preferred_speed) && std::isfinite(preferred_turn_rate),
                       "navigation unicycle input is not finite: heading "
                           << pose.theta << ", forward_speed " << forward_speed
                           << ", preferred speed " << preferred_speed << ", preferred turn rate "
                           << preferred_turn_rate);
  const double a = spec.max_acceleration;
  const double window = a * dt;
  const double w_max = spec.max_turn_rate;
  auto reachable = [&](double v) {
    return std::clamp(forward_speed + std::clamp(v - forward_speed, -window, window),
                      -spec.max_speed, spec.max_speed);
  };
  std::vector<double> speeds{reachable(preferred_speed), reachable(0.0)};
  for (int j = -2; j <= 2; ++j) speeds.push_back(reachable(forward_speed + window * j / 2.0));
  std::vector<double> turns{std::clamp(preferred_turn_rate, -w_max, w_max), 0.0};
  const int half = config.samples / 2;
  for (int k = 1; k <= half; ++k) {
    turns.push_back(w_max * k / half);
    turns.push_back(-w_max * k / half);
  }

  const double clearance_now = PointClearance(region, pose.position());
  const std::vector<double> distance_now = DistancesNow(others, pose.position());
  SafeCommand best;
  double best_cost = kInf;
  // Turn-rate errors cost as much as speed errors 0.2 times their size (m/s per rad/s).
  constexpr double kTurnWeight = 0.04;
  const auto motion = [&](double v, double w) {
    Motion m;
    m.p0 = pose.position();
    m.p1 = ArcEnd(pose, v, w, dt);
    m.speed = std::abs(v);
    const double heading = pose.theta + w * dt;
    m.v1 = v * UnitVector(heading);
    m.direction =
        m.speed > 1e-12 ? Vector2((v > 0.0 ? 1.0 : -1.0) * UnitVector(heading)) : Vector2::Zero();
    m.brake = m.speed * m.speed / (2.0 * a) + 1e-4;
    m.bulge = m.speed * dt * std::abs(w * dt) / 8.0;  // sagitta of the step's arc
    return m;
  };
  struct Candidate {
    double v, w, error, clearance;
  };
  std::vector<Candidate> clear_of_walls;
  for (size_t i = 0; i < speeds.size(); ++i) {
    for (size_t j = 0; j < turns.size(); ++j) {
      const double v = speeds[i];
      const double w = turns[j];
      const double error = (v - preferred_speed) * (v - preferred_speed) +
                           kTurnWeight * (w - preferred_turn_rate) * (w - preferred_turn_rate);
      if (error >= best_cost) continue;  // the penalty only adds
      const Motion m = motion(v, w);
      const Assessment assessment =
          Assess(region, others, config, a, dt, m, clearance_now, distance_now);
      if (assessment.walls_ok && !assessment.admissible)
        clear_of_walls.push_back({v, w, error, assessment.clearance});
      if (!assessment.admissible) continue;
      const double cost = error + config.margin_weight * assessment.penalty;
      if (cost < best_cost) {
        best_cost = cost;
        best.forward_speed = v;
        best.turn_rate = w;
        best.velocity_W = m.v1;
        best.clearance = assessment.clearance;
        best.modified = !(i == 0 && j == 0);
      }
    }
  }
  if (best_cost == kInf && !clear_of_walls.empty()) {
    Fallback fallback;
    const double horizon = dt + spec.max_speed / a;
    for (size_t k = 0; k < clear_of_walls.size(); ++k) {
      const Candidate& c = clear_of_walls[k];
      fallback.Offer(Violation(others, config, a, dt, motion(c.v, c.w), horizon), c.error, k);
    }
    const Candidate& c = clear_of_walls[fallback.index];
    best.forward_speed = c.v;
    best.turn_rate = c.w;
    best.velocity_W = c.v * UnitVector(pose.theta + c.w * dt);
    best.braking = true;
    best.modified = true;
    best.clearance = c.clearance;
  } else if (best_cost == kInf) {
    best.forward_speed = reachable(0.0);
    best.turn_rate = 0.0;
    best.velocity_W = best.forward_speed * UnitVector(pose.theta);
    best.braking = true;
    best.modified = true;
    best.clearance = clearance_now;
  }
  return best;
}

}  // namespace vantage::servo
