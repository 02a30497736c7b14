#include "vantage/io/scenario_io.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "vantage/core/error.h"
#include "vantage/io/calibration_io.h"
#include "yaml_reading.h"

namespace vantage {
namespace {

using namespace detail;  // NOLINT: the shared YAML readers

// Physical ranges of the scenario's numbers (docs/limits.md, core/limits.h).
const auto kLength = Within(kMinLength, kMaxLength, "m");
const auto kSpeed = AboveZeroAtMost(kMaxSpeed, "m/s");
const auto kTurnRate = AboveZeroAtMost(kMaxTurnRate, "rad/s");
const auto kFocal = Within(1.0, kMaxFocalLength, "px");
const auto kAngle = Within(-2.0 * M_PI, 2.0 * M_PI, "rad");
std::function<std::string(double)> EnergyRate(const std::string& unit) {
  return Within(0.0, 1e6, unit);
}

// How far an entrance's end may lie from the boundary (m).
constexpr double kOnBoundaryTolerance = 1e-6;

std::optional<Polygon> ReadPolygon(const YAML::Node& node, const std::string& path,
                                   Problems& problems) {
  if (!node.IsSequence()) {
    problems.Add(node, path, "expected a list of [x, y] vertices");
    return std::nullopt;
  }
  Polygon polygon;
  for (size_t i = 0; i < node.size(); ++i) {
    const YAML::Node vertex = node[i];
    const std::string where = Index(path, i);
    try {
      if (!vertex.IsSequence() || vertex.size() != 2) throw YAML::Exception(vertex.Mark(), "");
      polygon.vertices.emplace_back(AsDecimal(vertex[0]), AsDecimal(vertex[1]));
    } catch (const YAML::Exception&) {
      problems.Add(vertex, where, "expected [x, y] in metres, got " + YAML::Dump(vertex));
      return std::nullopt;
    }
    if (polygon.vertices.back().cwiseAbs().maxCoeff() > kMaxCoordinate) {
      problems.Add(
          vertex, where,
          "each value must be within +-" + Format(kMaxCoordinate) + ", got " + YAML::Dump(vertex));
      return std::nullopt;
    }
  }
  try {
    ValidatePolygon(polygon, path);
  } catch (const InputError& e) {
    // The message starts with the path it was given; the problem line names it already.
    std::string what = e.what();
    if (what.rfind(path + " ", 0) == 0) what.erase(0, path.size() + 1);
    problems.Add(node, path, what);
    return std::nullopt;
  }
  return polygon;
}

double DistanceToSegment(const Vector2& p, const Vector2& a, const Vector2& b) {
  const Vector2 ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// The boundary edge (index from 0) nearest to `p`, and its distance (m).
std::pair<size_t, double> NearestEdge(const Polygon& polygon, const Vector2& p) {
  const auto& v = polygon.vertices;
  std::pair<size_t, double> best{0, INFINITY};
  for (size_t i = 0; i < v.size(); ++i) {
    const double d = DistanceToSegment(p, v[i], v[(i + 1) % v.size()]);
    if (d < best.second) best = {i, d};
  }
  return best;
}

// The largest s in [0, 1] such that clear(a, a + s (b - a)) holds, by bisection; `clear` must be
// monotone (a clear segment's prefixes are clear). 1 when the whole segment is clear.
double ClearFraction(const Vector2& a, const Vector2& b,
                     const std::function<bool(const Vector2&, const Vector2&)>& clear) {
  if (clear(a, b)) return 1.0;
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (clear(a, a + mid * (b - a)) ? lo : hi) = mid;
  }
  return lo;
}

// What the later sections need from the earlier ones.
struct Context {
  Scenario& scenario;
  Problems& problems;
  bool region_ok = false;                   // the boundary and every obstacle parsed
  std::vector<size_t> obstacle_yaml_index;  // region.obstacles[k] of each parsed obstacle
  bool duration_ok = true;                  // parameters.duration parsed
};

std::string ObstacleName(const Context& context, int k) {
  return Index("region.obstacles", context.obstacle_yaml_index[k]);
}

// Empty when a robot or target may stand at `p`; otherwise why not.
std::string WhyNotFree(const Context& context, const Vector2& p) {
  const Region& region = context.scenario.region;
  if (!Contains(region.boundary, p)) return Format(p) + " lies outside region.boundary";
  const int k = ObstacleAt(region, p);
  if (k >= 0) return Format(p) + " lies in " + ObstacleName(context, k) + " or on its edge";
  return "";
}

// Whether `node` is a list of at most kMaxEntrances entries; otherwise says which it is not:
// `expected` describes an entry, `entries` names them in the plural.
bool CheckList(const YAML::Node& node, const std::string& path, const std::string& expected,
               const std::string& entries, Problems& problems) {
  if (!node.IsSequence()) {
    problems.Add(node, path, "expected a list of " + expected);
    return false;
  }
  if (node.size() > static_cast<size_t>(kMaxEntrances)) {
    problems.Add(node, path,
                 "has " + std::to_string(node.size()) + " " + entries + ", at most " +
                     std::to_string(kMaxEntrances) + " (docs/limits.md)");
    return false;
  }
  return true;
}

// An entry's optional `name`, or `fallback` when it has none.
std::string ReadName(const YAML::Node& entry, const std::string& path, const std::string& fallback,
                     Problems& problems) {
  if (!entry["name"].IsDefined()) return fallback;
  if (!entry["name"].IsScalar()) {
    problems.Add(entry["name"], Join(path, "name"), "expected a name");
    return fallback;
  }
  return entry["name"].Scalar();
}

void ReadEntrances(const YAML::Node& node, Context& context) {
  Problems& problems = context.problems;
  if (!CheckList(node, "region.entrances", "[[x, y], [x, y]] segments", "entrances", problems)) {
    return;
  }
  const Polygon& boundary = context.scenario.region.boundary;
  for (size_t i = 0; i < node.size(); ++i) {
    const YAML::Node entry = node[i];
    const std::string path = Index("region.entrances", i);
    if (!entry.IsSequence() || entry.size() != 2) {
      problems.Add(entry, path, "expected [[x, y], [x, y]] in metres, got " + YAML::Dump(entry));
      continue;
    }
    const auto a = ReadPoint(entry[0], Index(path, 0), problems);
    const auto b = ReadPoint(entry[1], Index(path, 1), problems);
    if (!a || !b) continue;
    if ((*a - *b).norm() <= kOnBoundaryTolerance) {
      problems.Add(entry, path, "has zero length");
      continue;
    }
    if (boundary.vertices.empty()) {  // the boundary's problem is reported already
      context.scenario.entrances.emplace_back(*a, *b);
      continue;
    }
    const auto [edge_a, distance_a] = NearestEdge(boundary, *a);
    const auto [edge_b, distance_b] = NearestEdge(boundary, *b);
    bool ok = true;
    for (const auto& [end, distance] : {std::pair{0, distance_a}, std::pair{1, distance_b}}) {
      if (distance > kOnBoundaryTolerance) {
        problems.Add(entry[end], Index(path, end),
                     Format(end == 0 ? *a : *b) + " is " + Format(distance) +
                         " m from region.boundary; an entrance lies on it (within 1e-06 m)");
        ok = false;
      }
    }
    if (!ok) continue;
    // Both ends on one edge: the segment runs along the wall (not across the room or a corner).
    const auto& v = boundary.vertices;
    const size_t n = v.size();
    auto on_edge = [&](const Vector2& p, size_t e) {
      return DistanceToSegment(p, v[e], v[(e + 1) % n]) <= kOnBoundaryTolerance;
    };
    if (!on_edge(*b, edge_a) && !on_edge(*a, edge_b)) {
      problems.Add(entry, path,
                   "its ends lie on different edges of region.boundary; an entrance runs along "
                   "one edge");
      continue;
    }
    context.scenario.entrances.emplace_back(*a, *b);
  }
}

void ReadRegion(const YAML::Node& node, Context& context) {
  Scenario& scenario = context.scenario;
  Problems& problems = context.problems;
  if (!CheckKeys(node, "region", {"boundary", "obstacles", "wall_height", "entrances"}, problems)) {
    return;
  }
  // Counted before anything is read: validation and navigation are quadratic and cubic in it.
  size_t vertices =
      node["boundary"].IsDefined() && node["boundary"].IsSequence() ? node["boundary"].size() : 0;
  if (node["obstacles"].IsDefined() && node["obstacles"].IsSequence()) {
    for (const YAML::Node& o : node["obstacles"]) {
      if (o.IsMap() && o["polygon"].IsDefined() && o["polygon"].IsSequence())
        vertices += o["polygon"].size();
    }
  }
  if (vertices > static_cast<size_t>(kMaxRegionVertices)) {
    problems.Add(node, "region",
                 "has " + std::to_string(vertices) + " vertices, at most " +
                     std::to_string(kMaxRegionVertices) + " (docs/limits.md)");
    return;
  }
  bool ok = true;  // the boundary is good and obstacles, if any, are a list
  if (!node["boundary"].IsDefined()) {
    problems.Add(node, "region.boundary", "missing");
    ok = false;
  } else if (auto boundary = ReadPolygon(node["boundary"], "region.boundary", problems)) {
    scenario.region.boundary = *boundary;
    scenario.region.boundary_convex = IsConvex(*boundary);
  } else {
    ok = false;
  }
  ReadNumber(node, "region", "wall_height", scenario.wall_height, problems, kLength);
  const YAML::Node obstacles = node["obstacles"];
  // An absent key gives an invalid node, on which only IsDefined() may be called.
  const bool obstacle_list = obstacles.IsDefined() && obstacles.IsSequence();
  if (obstacles.IsDefined() && !obstacle_list) {
    problems.Add(obstacles, "region.obstacles", "expected a list");
    ok = false;
  }
  for (size_t i = 0; obstacle_list && i < obstacles.size(); ++i) {
    const YAML::Node entry = obstacles[i];
    const std::string path = Index("region.obstacles", i);
    if (!CheckKeys(entry, path, {"polygon", "height"}, problems)) continue;
    double height = 1.0;
    ReadNumber(entry, path, "height", height, problems, kLength);
    if (!entry["polygon"].IsDefined()) {
      problems.Add(entry, path + ".polygon", "missing");
      continue;
    }
    auto polygon = ReadPolygon(entry["polygon"], path + ".polygon", problems);
    if (!polygon) continue;
    bool inside = scenario.region.boundary.vertices.empty();
    if (!inside) {
      inside = true;
      for (const Vector2& p : polygon->vertices) inside &= Contains(scenario.region.boundary, p);
    }
    if (!inside) {
      problems.Add(entry["polygon"], path + ".polygon", "a vertex lies outside region.boundary");
      continue;
    }
    if (!scenario.region.boundary.vertices.empty()) {
      // An edge between two inside vertices can still leave a non-convex boundary.
      Region probe;
      probe.boundary = scenario.region.boundary;
      probe.obstacles.push_back(MakeObstacle(*polygon, height, path));
      try {
        ValidateRegion(probe);
      } catch (const InputError&) {
        problems.Add(entry["polygon"], path + ".polygon", "an edge passes outside region.boundary");
        continue;
      }
    }
    scenario.region.obstacles.push_back(
        MakeObstacle(std::move(*polygon), height, "obstacle " + std::to_string(i + 1)));
    context.obstacle_yaml_index.push_back(i);
  }
  const size_t expected = obstacle_list ? obstacles.size() : 0;
  context.region_ok = ok && scenario.region.obstacles.size() == expected;
  if (node["entrances"].IsDefined()) ReadEntrances(node["entrances"], context);
}

// A calibration file named relative to the scenario file, unless absolute.
std::string ResolveBeside(const std::string& source, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(source).parent_path() / p).string();
}

void ReadCalibration(const YAML::Node& node, Scenario& scenario, Problems& problems) {
  for (const char* key : {"width", "height", "fx", "fy", "cx", "cy"}) {
    if (node[key].IsDefined()) {
      problems.Add(node[key], std::string("camera.") + key,
                   "give either camera.calibration or the intrinsics, not both");
    }
  }
  std::string path;
  try {
    path = node["calibration"].as<std::string>();
  } catch (const YAML::Exception&) {
    problems.Add(node["calibration"], "camera.calibration", "expected a file path");
    return;
  }
  const std::string resolved = ResolveBeside(problems.source(), path);
  try {
    const CameraModel model = LoadCalibration(resolved);
    if (model.distortion_model == DistortionModel::kEquidistant) {
      problems.Add(node["calibration"], "camera.calibration",
                   resolved +
                       " is a fisheye (equidistant) calibration; the renderer draws "
                       "pinhole cameras only");
      return;
    }
    scenario.camera = model.intrinsics;
    scenario.camera_distortion = model.distortion;
  } catch (const InputError& e) {
    problems.Add(node["calibration"], "camera.calibration", e.what());
  }
}

void ReadCamera(const YAML::Node& node, Scenario& scenario, Problems& problems) {
  if (!CheckKeys(node, "camera",
                 {"width", "height", "fx", "fy", "cx", "cy", "frame_rate", "released_frame_rate",
                  "calibration"},
                 problems)) {
    return;
  }
  ReadNumber(node, "camera", "frame_rate", scenario.frame_rate, problems,
             Within(0.01, 1000.0, "Hz"));
  if (ReadNumber(node, "camera", "released_frame_rate", scenario.released_frame_rate, problems,
                 NonNegative) &&
      scenario.released_frame_rate > scenario.frame_rate) {
    problems.Add(node["released_frame_rate"], "camera.released_frame_rate",
                 "must be <= camera.frame_rate = " + Format(scenario.frame_rate) + ", got " +
                     Format(scenario.released_frame_rate));
  }
  if (node["calibration"].IsDefined()) {
    ReadCalibration(node, scenario, problems);
    return;
  }
  CameraIntrinsics camera;
  for (const char* key : {"width", "height", "fx", "fy"}) {
    if (!node[key].IsDefined()) problems.Add(node, std::string("camera.") + key, "missing");
  }
  long long width = 0, height = 0;
  const bool width_ok = ReadInteger(node, "camera", "width", 1, kMaxImageSide, width, problems);
  const bool height_ok = ReadInteger(node, "camera", "height", 1, kMaxImageSide, height, problems);
  camera.width = static_cast<int>(width);
  camera.height = static_cast<int>(height);
  ReadNumber(node, "camera", "fx", camera.fx, problems, kFocal);
  ReadNumber(node, "camera", "fy", camera.fy, problems, kFocal);
  // Without cx, cy the principal point is the image centre (pixel-centre convention).
  camera.cx = 0.5 * (camera.width - 1);
  camera.cy = 0.5 * (camera.height - 1);
  ReadNumber(node, "camera", "cx", camera.cx, problems);
  ReadNumber(node, "camera", "cy", camera.cy, problems);
  if (!width_ok || !height_ok) return;  // reported above
  try {
    ValidateIntrinsics(camera, "camera");
  } catch (const InputError& e) {
    problems.Add(node, "camera", e.what());
    return;
  }
  scenario.camera = camera;
}

void ReadParameters(const YAML::Node& node, Context& context) {
  Problems& problems = context.problems;
  if (!CheckKeys(
          node, "parameters",
          {"d_opt", "sigma", "view_angle", "threshold", "period", "rate", "duration", "seed"},
          problems)) {
    return;
  }
  ScenarioParameters& p = context.scenario.parameters;
  // Ranges: docs/limits.md.
  ReadNumber(node, "parameters", "d_opt", p.evaluation.d_opt, problems, Within(0.05, 100.0, "m"));
  ReadNumber(node, "parameters", "sigma", p.evaluation.sigma, problems, Within(0.01, 100.0, "m"));
  ReadNumber(node, "parameters", "view_angle", p.evaluation.view_angle, problems,
             Within(-2.0 * M_PI, 2.0 * M_PI, "rad"));
  ReadNumber(node, "parameters", "threshold", p.threshold, problems, Within(0.0, 1.0, ""));
  const bool rate_ok =
      ReadNumber(node, "parameters", "rate", p.rate, problems, Within(1.0, 1000.0, "Hz"));
  if (ReadNumber(node, "parameters", "period", p.period, problems,
                 [](double v) {
                   return v > 0.0 && v <= 3600.0 ? std::string()
                                                 : std::string("must be in (0, 3600] s");
                 }) &&
      rate_ok && p.period < 1.0 / p.rate - 1e-12) {
    // A decision period shorter than a step would be taken as one step without saying so.
    problems.Add(node["period"], "parameters.period",
                 "must be >= 1 / parameters.rate = " + Format(1.0 / p.rate) + " s, got " +
                     YAML::Dump(node["period"]));
  }
  if (node["duration"].IsDefined()) {
    context.duration_ok = ReadNumber(node, "parameters", "duration", p.duration, problems,
                                     Within(1e-3, 86400.0, "s"));
    if (context.duration_ok && rate_ok && p.duration * p.rate > kMaxSteps) {
      problems.Add(node["duration"], "parameters.duration",
                   "times parameters.rate is more than " + std::to_string(kMaxSteps) + " steps");
      context.duration_ok = false;
    }
  }
  long long seed = 0;
  if (ReadInteger(node, "parameters", "seed", 0, UINT32_MAX, seed, problems)) {
    p.seed = static_cast<std::uint32_t>(seed);
  }
}

void ReadDegradations(const YAML::Node& node, Scenario& scenario, Problems& problems) {
  const std::string path = "degradations";
  if (!CheckKeys(node, path, {"noise_sigma", "defocus_sigma_px", "exposure_time", "gain"},
                 problems)) {
    return;
  }
  Degradations& d = scenario.degradations;
  ReadNumber(node, path, "noise_sigma", d.noise_sigma, problems, Within(0.0, 255.0, "grey levels"));
  ReadNumber(node, path, "defocus_sigma_px", d.defocus_sigma_px, problems, Within(0.0, 50.0, "px"));
  const double frame_period = 1.0 / scenario.frame_rate;
  ReadNumber(node, path, "exposure_time", d.exposure_time, problems, [frame_period](double v) {
    if (v < 0.0) return std::string("must be >= 0");
    if (v > frame_period) {
      return "must be <= 1 / camera.frame_rate = " + Format(frame_period) + " s";
    }
    return std::string();
  });
  ReadNumber(node, path, "gain", d.gain, problems, [](double v) {
    return v > 0.0 && v <= 100.0 ? std::string() : std::string("must be in (0, 100]");
  });
}

void ReadOdometry(const YAML::Node& node, OdometryNoise& o, Problems& problems) {
  const std::string path = "localization.odometry";
  if (!CheckKeys(node, path,
                 {"translation_sigma", "heading_sigma_per_metre", "heading_sigma_per_radian",
                  "scale_bias", "heading_bias"},
                 problems)) {
    return;
  }
  ReadNumber(node, path, "translation_sigma", o.translation_sigma, problems, NonNegative);
  ReadNumber(node, path, "heading_sigma_per_metre", o.heading_sigma_per_metre, problems,
             NonNegative);
  ReadNumber(node, path, "heading_sigma_per_radian", o.heading_sigma_per_radian, problems,
             NonNegative);
  ReadNumber(node, path, "scale_bias", o.scale_bias, problems, [](double v) {
    return std::abs(v) < 1.0 ? std::string() : std::string("must be in (-1, 1)");
  });
  ReadNumber(node, path, "heading_bias", o.heading_bias, problems);
}

void ReadRanging(const YAML::Node& node, RangingConfig& r, Problems& problems) {
  const std::string path = "localization.ranging";
  if (!CheckKeys(node, path, {"sigma", "pings", "max_range", "speed_of_sound", "slot_margin"},
                 problems)) {
    return;
  }
  ReadNumber(node, path, "sigma", r.sigma, problems, NonNegative);
  long long pings = 0;
  if (ReadInteger(node, path, "pings", 1, 1000, pings, problems)) r.pings = static_cast<int>(pings);
  ReadNumber(node, path, "max_range", r.max_range, problems, Positive);
  ReadNumber(node, path, "speed_of_sound", r.speed_of_sound, problems, Positive);
  ReadNumber(node, path, "slot_margin", r.slot_margin, problems, NonNegative);
}

// An entry's required `position`, a point where nothing stands (inside the region, clear of
// obstacles, once the region is known); nothing when it is missing or not free.
std::optional<Vector2> ReadFreePlace(const YAML::Node& entry, const std::string& path,
                                     Context& context) {
  Problems& problems = context.problems;
  if (!Require(entry, path, "position", problems)) return std::nullopt;
  const auto p = ReadPoint(entry["position"], Join(path, "position"), problems);
  if (!p) return std::nullopt;
  const std::string why = context.region_ok ? WhyNotFree(context, *p) : "";
  if (!why.empty()) {
    problems.Add(entry["position"], Join(path, "position"), why);
    return std::nullopt;
  }
  return p;
}

void ReadBeacons(const YAML::Node& node, LocalizationSpec& l, Context& context) {
  Problems& problems = context.problems;
  if (!CheckList(node, "localization.beacons", "{name, position: [x, y]}", "beacons", problems)) {
    return;
  }
  for (size_t b = 0; b < node.size(); ++b) {
    const YAML::Node entry = node[b];
    const std::string path = Index("localization.beacons", b);
    if (!CheckKeys(entry, path, {"name", "position"}, problems)) continue;
    BeaconSpec beacon;
    beacon.name = ReadName(entry, path, "beacon " + std::to_string(b + 1), problems);
    const auto p = ReadFreePlace(entry, path, context);
    if (!p) continue;
    beacon.p_WU = *p;
    l.beacons.push_back(beacon);
  }
}

void ReadWallTags(const YAML::Node& node, LocalizationSpec& l, Context& context) {
  Problems& problems = context.problems;
  if (!CheckList(node, "localization.wall_tags",
                 "{family, id, size, position: [x, y], height, facing}", "tags", problems)) {
    return;
  }
  std::map<std::pair<std::string, int>, std::string> owners;
  for (size_t t = 0; t < context.scenario.targets.size(); ++t) {
    const TargetSpec& target = context.scenario.targets[t];
    for (const TagSpec& tag : target.body.tags) {
      owners.emplace(std::pair{target.body.family, tag.id}, "target " + std::to_string(target.id));
    }
  }
  std::vector<std::string> families;
  for (const TagFamilyInfo& f : kTagFamilies) families.push_back(f.name);
  for (size_t k = 0; k < node.size(); ++k) {
    const YAML::Node entry = node[k];
    const std::string path = Index("localization.wall_tags", k);
    if (!CheckKeys(entry, path, {"name", "family", "id", "size", "position", "height", "facing"},
                   problems)) {
      continue;
    }
    WallTagSpec tag;
    tag.name = ReadName(entry, path, "wall tag " + std::to_string(k + 1), problems);
    bool ok = true;
    if (entry["family"].IsDefined()) {
      const auto family = ReadChoice(entry, path, "family", families, problems);
      ok = family.has_value();
      if (family) tag.family = *family;
    }
    const TagFamilyInfo* family = FindTagFamily(tag.family);
    long long id = 0;
    ok = Require(entry, path, "id", problems) &&
         ReadInteger(entry, path, "id", 0, family ? family->codes - 1 : INT_MAX, id, problems) &&
         ok;
    if (ok) {
      tag.id = static_cast<int>(id);
      const auto owner = owners.emplace(std::pair{tag.family, tag.id}, path);
      if (!owner.second) {
        problems.Add(entry["id"], Join(path, "id"),
                     tag.family + " id " + std::to_string(id) + " is already used by " +
                         owner.first->second);
        ok = false;
      }
    }
    if (entry["size"].IsDefined())
      ok = ReadNumber(entry, path, "size", tag.size, problems, kLength) && ok;
    if (entry["height"].IsDefined()) {
      ok = ReadNumber(entry, path, "height", tag.center_height, problems, kLength) && ok;
    }
    ok = Require(entry, path, "facing", problems) &&
         ReadNumber(entry, path, "facing", tag.facing, problems, kAngle) && ok;
    const auto p = ReadFreePlace(entry, path, context);
    if (!p) continue;
    tag.p_W = *p;
    if (ok) l.wall_tags.push_back(tag);
  }
}

void ReadBeaconRobots(const YAML::Node& ids, LocalizationSpec& l, Context& context) {
  Problems& problems = context.problems;
  if (!ids.IsSequence()) {
    problems.Add(ids, "localization.beacon_robots", "expected a list of robot ids");
    return;
  }
  for (size_t k = 0; k < ids.size(); ++k) {
    const std::string path = Index("localization.beacon_robots", k);
    long long id = 0;
    try {
      id = AsInteger(ids[k]);
    } catch (const YAML::Exception&) {
      problems.Add(ids[k], path, "expected a robot id, got '" + YAML::Dump(ids[k]) + "'");
      continue;
    }
    const std::vector<RobotSpec>& robots = context.scenario.robots;
    const bool known =
        std::any_of(robots.begin(), robots.end(), [id](const RobotSpec& r) { return r.id == id; });
    const bool twice = std::count(l.beacon_robots.begin(), l.beacon_robots.end(), id) > 0;
    if (!known || twice) {
      problems.Add(
          ids[k], path,
          "robot " + std::to_string(id) + (known ? " is listed twice" : " is not in robots"));
      continue;
    }
    l.beacon_robots.push_back(static_cast<int>(id));
  }
}

void ReadLocalization(const YAML::Node& node, Context& context) {
  Problems& problems = context.problems;
  const std::string path = "localization";
  if (!CheckKeys(
          node, path,
          {"period", "odometry", "ranging", "beacons", "beacon_robots", "heading", "wall_tags"},
          problems)) {
    return;
  }
  LocalizationSpec& l = context.scenario.localization;
  l.enabled = true;
  const bool period_ok =
      !node["period"].IsDefined() ||
      ReadNumber(node, path, "period", l.period, problems, Within(1e-3, 3600.0, "s"));
  if (node["odometry"].IsDefined()) ReadOdometry(node["odometry"], l.odometry, problems);
  if (node["ranging"].IsDefined()) ReadRanging(node["ranging"], l.ranging, problems);
  if (node["beacons"].IsDefined()) ReadBeacons(node["beacons"], l, context);
  if (node["beacon_robots"].IsDefined()) ReadBeaconRobots(node["beacon_robots"], l, context);
  if (node["wall_tags"].IsDefined()) ReadWallTags(node["wall_tags"], l, context);
  if (node["heading"].IsDefined()) {
    if (const auto heading = ReadChoice(node, path, "heading", {"odometry", "track"}, problems))
      l.heading_from_track = *heading == "track";
  }
  const int pinging = static_cast<int>(l.beacons.size() + l.beacon_robots.size());
  const double duration = PingScheduleDuration(pinging, l.ranging);
  if (period_ok && duration > l.period) {
    problems.Add(node["ranging"].IsDefined() ? node["ranging"] : node, Join(path, "ranging"),
                 "the ping schedule (" + std::to_string(pinging) + " beacons x " +
                     std::to_string(l.ranging.pings) + " pings x " + Format(PingSlot(l.ranging)) +
                     " s slots = " + Format(duration) + " s) is longer than localization.period, " +
                     Format(l.period) + " s");
  }
}

void ReadBody(const YAML::Node& node, const std::string& path, TargetBody& body,
              Problems& problems) {
  if (!CheckKeys(node, path, {"shape", "length", "width", "height"}, problems)) return;
  if (auto shape = ReadChoice(node, path, "shape", {"box", "cylinder"}, problems)) {
    body.shape = *shape == "box" ? BodyShape::kBox : BodyShape::kCylinder;
  }
  ReadNumber(node, path, "length", body.length, problems, kLength);
  ReadNumber(node, path, "width", body.width, problems, kLength);
  ReadNumber(node, path, "height", body.height, problems, kLength);
  if (body.shape == BodyShape::kCylinder && node["length"].IsDefined()) {
    problems.Add(node["length"], Join(path, "length"),
                 "not used by a cylinder (its diameter is width)");
  }
}

const char* FaceName(Face face) {
  switch (face) {
    case Face::kFront:
      return "front";
    case Face::kBack:
      return "back";
    case Face::kLeft:
      return "left";
    case Face::kRight:
      return "right";
  }
  return "?";
}

// Which tag ids are taken, per family, and by which key.
using TagOwners = std::map<std::pair<std::string, int>, std::string>;

void ReadTags(const YAML::Node& node, const std::string& path, TargetBody& body, TagOwners& owners,
              Problems& problems) {
  if (!CheckKeys(node, path, {"family", "size", "height", "front", "back", "left", "right"},
                 problems)) {
    return;
  }
  const TagFamilyInfo* family = FindTagFamily(body.family);
  if (node["family"].IsDefined()) {
    std::vector<std::string> names;
    for (const TagFamilyInfo& f : kTagFamilies) names.push_back(f.name);
    const auto name = ReadChoice(node, path, "family", names, problems);
    family = name ? FindTagFamily(*name) : nullptr;
    if (name) body.family = *name;
  }
  double size = 0.2;
  double center_height = 1.2;
  const bool size_ok =
      !node["size"].IsDefined() || ReadNumber(node, path, "size", size, problems, kLength);
  const bool height_ok = !node["height"].IsDefined() ||
                         ReadNumber(node, path, "height", center_height, problems, kLength);
  Require(node, path, "front", problems);
  body.tags.clear();
  std::vector<Face> faces;  // the faces given a tag, valid id or not
  for (Face face : {Face::kFront, Face::kBack, Face::kLeft, Face::kRight}) {
    const std::string key = FaceName(face);
    if (node[key].IsDefined()) faces.push_back(face);
    long long id = 0;
    if (!ReadInteger(node, path, key, 0, INT_MAX, id, problems)) continue;
    if (family && id >= family->codes) {
      problems.Add(node[key], Join(path, key),
                   "must be <= " + std::to_string(family->codes - 1) + " (" + family->name +
                       " has " + std::to_string(family->codes) + " tags), got " +
                       std::to_string(id));
      continue;
    }
    const auto owner =
        owners.emplace(std::pair{body.family, static_cast<int>(id)}, Join(path, key));
    if (!owner.second) {
      problems.Add(
          node[key], Join(path, key),
          body.family + " id " + std::to_string(id) + " is already used by " + owner.first->second);
      continue;
    }
    TagSpec tag;
    tag.id = static_cast<int>(id);
    tag.face = face;
    tag.size = size;
    tag.center_height = center_height;
    body.tags.push_back(tag);
  }
  if (!family || !size_ok || !height_ok) return;
  // The printed tag, white border included, must fit on its face and within the body's height.
  const double extent = size * family->total_width / family->width_at_border;
  const std::string printed = "a " + Format(size) + " m " + body.family + " tag is " +
                              Format(extent) + " m wide with its white border";
  const YAML::Node size_node = node["size"].IsDefined() ? node["size"] : node;
  for (Face face : faces) {
    const bool across_width =
        body.shape == BodyShape::kCylinder || face == Face::kFront || face == Face::kBack;
    const double face_width = across_width ? body.width : body.length;
    if (extent > face_width + 1e-12) {
      problems.Add(
          size_node, Join(path, "size"),
          printed + ", wider than the " + Format(face_width) + " m " + FaceName(face) + " face");
    }
  }
  const double bottom = center_height - 0.5 * extent;
  const double top = center_height + 0.5 * extent;
  if (!faces.empty() && (bottom < -1e-12 || top > body.height + 1e-12)) {
    problems.Add(node["height"].IsDefined() ? node["height"] : node, Join(path, "height"),
                 printed + ", so centred at " + Format(center_height) + " m it spans " +
                     Format(bottom) + " to " + Format(top) + " m, outside the body (0 to " +
                     Format(body.height) + " m)");
  }
}

// Why a target walking straight from `start` to `end` over [t0, t1] (s) cannot: the first obstacle
// it meets, or the place where it leaves the boundary other than through an entrance; empty when
// it can. `t1` < 0 leaves the times out of the message.
std::string WhyPathBlocked(const Context& context, const Vector2& start, const Vector2& end,
                           double t0, double t1, const std::string& before) {
  const Scenario& scenario = context.scenario;
  if ((end - start).norm() <= 0.0) return "";
  double s_obstacle = 1.0;
  int hit = -1;
  for (size_t k = 0; k < scenario.region.obstacles.size(); ++k) {
    const Polygon& polygon = scenario.region.obstacles[k].polygon;
    const double s = ClearFraction(start, end, [&](const Vector2& a, const Vector2& b) {
      return !SegmentMeetsPolygon(a, b, polygon);
    });
    if (s < 1.0 && (hit < 0 || s < s_obstacle)) {
      s_obstacle = s;
      hit = static_cast<int>(k);
    }
  }
  Region walls;
  walls.boundary = scenario.region.boundary;
  walls.boundary_convex = scenario.region.boundary_convex;
  const double s_wall = ClearFraction(start, end, [&](const Vector2& a, const Vector2& b) {
    return Contains(walls.boundary, b) && HasLineOfSight(walls, a, b);
  });
  auto at = [&](double s) {
    const std::string place = Format(start + s * (end - start));
    return t1 < 0.0 ? "at " + place : "at t = " + Format(t0 + s * (t1 - t0)) + " s, " + place;
  };
  if (hit >= 0 && s_obstacle <= s_wall) {
    return "the target meets " + ObstacleName(context, hit) + " " + at(s_obstacle) + before;
  }
  if (s_wall >= 1.0) return "";
  const Vector2 exit = start + s_wall * (end - start);
  for (const auto& [a, b] : scenario.entrances) {
    if (DistanceToSegment(exit, a, b) <= kOnBoundaryTolerance) return "";  // it leaves by a door
  }
  return "the target leaves region.boundary " + at(s_wall) + ", not through an entrance" + before;
}

// Checks that a constant-velocity target stays clear of obstacles from its entry to the end of
// the scenario and leaves the region only through an entrance.
void CheckStraightPath(const YAML::Node& node, const std::string& path,
                       const TrajectorySpec& trajectory, const Context& context) {
  const double duration = context.scenario.parameters.duration;
  const double moving = duration - trajectory.enter_time;
  if (moving <= 0.0) return;
  const std::string why =
      WhyPathBlocked(context, trajectory.start, trajectory.start + moving * trajectory.velocity,
                     trajectory.enter_time, duration,
                     " (before parameters.duration = " + Format(duration) + " s)");
  if (!why.empty()) context.problems.Add(node, path, why);
}

// The trajectory's type, when it is given and known; its keys are checked against the type's
// (or, without a type, against every model's).
std::optional<std::string> ReadTrajectoryType(const YAML::Node& node, const std::string& path,
                                              Problems& problems) {
  const std::map<std::string, std::set<std::string>> keys = {
      {"constant_velocity", {"type", "start", "enter_time", "velocity"}},
      {"waypoints", {"type", "start", "enter_time", "points", "speed", "speeds"}},
      {"random", {"type", "start", "enter_time", "speed", "heading", "manoeuvre_index"}},
  };
  std::optional<std::string> type;
  if (Require(node, path, "type", problems)) {
    type = ReadChoice(node, path, "type", {"constant_velocity", "waypoints", "random"}, problems);
  }
  std::set<std::string> allowed;
  if (type) {
    allowed = keys.at(*type);
  } else {  // report only keys no model knows
    for (const auto& entry : keys) allowed.insert(entry.second.begin(), entry.second.end());
  }
  CheckKeys(node, path, allowed, problems);
  return type;
}

// A trajectory mapping being read: its node, its key path, and whether its start was read and
// is free (paths are checked against the region only from a free start).
struct TrajectoryNode {
  const YAML::Node& node;
  const std::string& path;
  bool start_free = false;
};

// Reads `start` into the trajectory; true when it was read and a target may stand there.
bool ReadTrajectoryStart(const YAML::Node& node, const std::string& path,
                         TrajectorySpec& trajectory, Context& context) {
  Problems& problems = context.problems;
  if (!Require(node, path, "start", problems)) return false;
  const auto start = ReadPoint(node["start"], Join(path, "start"), problems);
  if (!start) return false;
  trajectory.start = *start;
  const std::string why = context.region_ok ? WhyNotFree(context, *start) : "";
  if (!why.empty()) problems.Add(node["start"], Join(path, "start"), why);
  return context.region_ok && why.empty();
}

void ReadConstantVelocity(const TrajectoryNode& in, TrajectorySpec& trajectory, Context& context) {
  Problems& problems = context.problems;
  trajectory.kind = TrajectoryKind::kConstantVelocity;
  if (!Require(in.node, in.path, "velocity", problems)) return;
  const auto velocity = ReadPoint(in.node["velocity"], Join(in.path, "velocity"), problems,
                                  "[vx, vy] in m/s", kMaxSpeed);
  if (!velocity) return;
  trajectory.velocity = *velocity;
  if (in.start_free && context.duration_ok) {
    CheckStraightPath(in.node["velocity"], Join(in.path, "velocity"), trajectory, context);
  }
}

// `points`: each free, and (from a free start, when all were read) every leg clear and of
// non-zero length.
void ReadWaypointPoints(const TrajectoryNode& in, TrajectorySpec& trajectory, Context& context) {
  Problems& problems = context.problems;
  const YAML::Node points = in.node["points"];
  const std::string points_path = Join(in.path, "points");
  if (!points.IsSequence() || points.size() == 0) {
    problems.Add(points, points_path, "expected a non-empty list of [x, y] points");
    return;
  }
  if (points.size() > static_cast<size_t>(kMaxWaypoints)) {
    problems.Add(points, points_path,
                 "has " + std::to_string(points.size()) + " points, at most " +
                     std::to_string(kMaxWaypoints) + " (docs/limits.md)");
    return;
  }
  bool all_read = true;
  for (size_t k = 0; k < points.size(); ++k) {
    const auto p = ReadPoint(points[k], Index(points_path, k), problems);
    if (!p) {
      all_read = false;
      continue;
    }
    trajectory.waypoints.push_back(*p);
    const std::string why = context.region_ok ? WhyNotFree(context, *p) : "";
    // The last point may lie outside the boundary: the last leg then leaves through an entrance
    // (checked with the legs).
    const bool exits = k + 1 == points.size() && !Contains(context.scenario.region.boundary, *p);
    if (!why.empty() && !exits) {
      problems.Add(points[k], Index(points_path, k), why);
      all_read = false;
    }
  }
  // Every leg must be clear; a leg of zero length has no direction.
  for (size_t k = 0; all_read && in.start_free && k < trajectory.waypoints.size(); ++k) {
    const Vector2 from = k == 0 ? trajectory.start : trajectory.waypoints[k - 1];
    const Vector2& to = trajectory.waypoints[k];
    if ((to - from).norm() <= 0.0) {
      problems.Add(points[k], Index(points_path, k),
                   Format(to) + " repeats the previous point (a leg of zero length)");
    } else if (!Contains(context.scenario.region.boundary, to)) {
      const std::string why = WhyPathBlocked(context, from, to, 0.0, -1.0, "");
      if (!why.empty()) {
        problems.Add(points[k], Index(points_path, k), "the last leg: " + why);
      }
    } else if (!HasLineOfSight(context.scenario.region, from, to)) {
      problems.Add(points[k], Index(points_path, k),
                   "the leg from " + Format(from) + " to " + Format(to) +
                       " meets an obstacle or leaves the region");
    }
  }
}

// `speeds`: one positive speed per leg.
void ReadWaypointSpeedList(const TrajectoryNode& in, TrajectorySpec& trajectory,
                           Problems& problems) {
  const YAML::Node speeds = in.node["speeds"];
  const std::string speeds_path = Join(in.path, "speeds");
  if (!speeds.IsSequence()) {
    problems.Add(speeds, speeds_path, "expected a list of speeds (m/s), one per leg");
    return;
  }
  for (size_t k = 0; k < speeds.size(); ++k) {
    double v = 0.0;
    try {
      v = AsDecimal(speeds[k]);
    } catch (const YAML::Exception&) {
      problems.Add(speeds[k], Index(speeds_path, k),
                   "expected a number, got '" + YAML::Dump(speeds[k]) + "'");
      continue;
    }
    if (!std::isfinite(v) || v <= 0.0) {
      problems.Add(speeds[k], Index(speeds_path, k),
                   "must be finite and > 0, got " + YAML::Dump(speeds[k]));
      continue;
    }
    trajectory.speeds.push_back(v);
  }
  const YAML::Node points = in.node["points"];
  if (points.IsDefined() && points.IsSequence() && speeds.size() != points.size()) {
    problems.Add(speeds, speeds_path,
                 "has " + std::to_string(speeds.size()) + " speeds for " +
                     std::to_string(points.size()) + " legs (one per leg, or use speed)");
  }
}

// `speed` or `speeds`, exactly one of them.
void ReadWaypointSpeeds(const TrajectoryNode& in, TrajectorySpec& trajectory, Problems& problems) {
  const bool has_speed = in.node["speed"].IsDefined();
  const bool has_speeds = in.node["speeds"].IsDefined();
  if (has_speed && has_speeds) {
    problems.Add(in.node["speeds"], Join(in.path, "speeds"), "give speed or speeds, not both");
  } else if (!has_speed && !has_speeds) {
    problems.Add(in.node, Join(in.path, "speed"), "missing (give speed, or speeds: one per leg)");
  } else if (has_speed) {
    double speed = 0.0;
    if (ReadNumber(in.node, in.path, "speed", speed, problems, kSpeed)) {
      trajectory.speeds = {speed};
    }
  } else {
    ReadWaypointSpeedList(in, trajectory, problems);
  }
}

void ReadWaypoints(const TrajectoryNode& in, TrajectorySpec& trajectory, Context& context) {
  trajectory.kind = TrajectoryKind::kWaypoints;
  if (Require(in.node, in.path, "points", context.problems)) {
    ReadWaypointPoints(in, trajectory, context);
  }
  ReadWaypointSpeeds(in, trajectory, context.problems);
}

void ReadRandomWalk(const TrajectoryNode& in, TrajectorySpec& trajectory, Problems& problems) {
  trajectory.kind = TrajectoryKind::kRandom;
  if (Require(in.node, in.path, "speed", problems)) {
    ReadNumber(in.node, in.path, "speed", trajectory.speed, problems, kSpeed);
  }
  ReadNumber(in.node, in.path, "heading", trajectory.heading, problems, kAngle);
  ReadNumber(in.node, in.path, "manoeuvre_index", trajectory.manoeuvre_index, problems,
             Within(0.0, kMaxTurnRate, "rad/s^0.5"));
}

void ReadTrajectory(const YAML::Node& node, const std::string& path, TrajectorySpec& trajectory,
                    Context& context) {
  if (!node.IsMap()) {
    context.problems.Add(node, path, "expected a mapping");
    return;
  }
  const std::optional<std::string> type = ReadTrajectoryType(node, path, context.problems);
  const TrajectoryNode in{node, path, ReadTrajectoryStart(node, path, trajectory, context)};
  ReadNumber(node, path, "enter_time", trajectory.enter_time, context.problems,
             Within(0.0, 86400.0, "s"));
  if (!type) return;
  if (*type == "constant_velocity") {
    ReadConstantVelocity(in, trajectory, context);
  } else if (*type == "waypoints") {
    ReadWaypoints(in, trajectory, context);
  } else {
    ReadRandomWalk(in, trajectory, context.problems);
  }
}

void ReadTargets(const YAML::Node& node, Context& context) {
  Problems& problems = context.problems;
  if (!node.IsSequence()) {
    problems.Add(node, "targets", "expected a list");
    return;
  }
  if (node.size() > static_cast<size_t>(kMaxTargets)) {
    problems.Add(node, "targets",
                 "has " + std::to_string(node.size()) + " entries, at most " +
                     std::to_string(kMaxTargets) + " (docs/limits.md)");
    return;
  }
  std::map<int, std::string> ids;
  TagOwners tag_owners;
  for (size_t i = 0; i < node.size(); ++i) {
    const YAML::Node entry = node[i];
    const std::string path = Index("targets", i);
    if (!CheckKeys(entry, path, {"id", "body", "tags", "trajectory", "facing"}, problems)) {
      continue;
    }
    TargetSpec target;
    if (Require(entry, path, "id", problems) && ReadId(entry, path, "id", target.id, problems)) {
      const auto owner = ids.emplace(target.id, path);
      if (!owner.second) {
        problems.Add(entry["id"], Join(path, "id"),
                     "duplicate target id " + std::to_string(target.id) + " (also " +
                         owner.first->second + ")");
      }
    }
    if (entry["body"].IsDefined())
      ReadBody(entry["body"], Join(path, "body"), target.body, problems);
    if (Require(entry, path, "tags", problems)) {
      ReadTags(entry["tags"], Join(path, "tags"), target.body, tag_owners, problems);
    }
    if (Require(entry, path, "trajectory", problems)) {
      ReadTrajectory(entry["trajectory"], Join(path, "trajectory"), target.trajectory, context);
    }
    double facing = 0.0;
    if (ReadNumber(entry, path, "facing", facing, problems, kAngle))
      target.trajectory.facing = facing;
    context.scenario.targets.push_back(std::move(target));
  }
}

void ReadPan(const YAML::Node& node, const std::string& path, RobotSpec& robot,
             Problems& problems) {
  if (!CheckKeys(node, path, {"start", "min", "max", "max_rate"}, problems)) return;
  ReadNumber(node, path, "min", robot.pan_min, problems, kAngle);
  ReadNumber(node, path, "max", robot.pan_max, problems, kAngle);
  ReadNumber(node, path, "max_rate", robot.pan_max_rate, problems, kTurnRate);
  if (robot.pan_max <= robot.pan_min) {
    problems.Add(node["max"].IsDefined() ? node["max"] : node, Join(path, "max"),
                 "must be > pan.min = " + Format(robot.pan_min) + ", got " + Format(robot.pan_max));
    return;
  }
  const double lo = robot.pan_min;
  const double hi = robot.pan_max;
  ReadNumber(node, path, "start", robot.pan_start, problems, [lo, hi](double v) {
    return v >= lo && v <= hi
               ? std::string()
               : "must be in [pan.min, pan.max] = [" + Format(lo) + ", " + Format(hi) + "]";
  });
  if (!node["start"].IsDefined() && (robot.pan_start < lo || robot.pan_start > hi)) {
    problems.Add(node, Join(path, "start"),
                 "the default 0 is outside [pan.min, pan.max] = [" + Format(lo) + ", " +
                     Format(hi) + "]; give start");
  }
}

void ReadBattery(const YAML::Node& node, const std::string& path, RobotSpec& robot,
                 Problems& problems) {
  if (!CheckKeys(node, path,
                 {"capacity", "charge", "per_metre", "per_radian", "idle_power", "camera_power"},
                 problems)) {
    return;
  }
  EnergyModel& energy = robot.energy;
  ReadNumber(node, path, "capacity", energy.capacity, problems, AboveZeroAtMost(1e9, "J"));
  ReadNumber(node, path, "per_metre", energy.per_metre, problems, EnergyRate("J/m"));
  ReadNumber(node, path, "per_radian", energy.per_radian, problems, EnergyRate("J/rad"));
  ReadNumber(node, path, "idle_power", energy.idle_power, problems, EnergyRate("W"));
  ReadNumber(node, path, "camera_power", energy.camera_power, problems, EnergyRate("W"));
  const double capacity = energy.capacity;
  ReadNumber(node, path, "charge", robot.charge, problems, [capacity](double v) {
    return v >= 0.0 && v <= capacity
               ? std::string()
               : "must be in [0, battery.capacity] = [0, " + Format(capacity) + "]";
  });
}

void ReadRobots(const YAML::Node& node, Context& context) {
  Problems& problems = context.problems;
  if (!node.IsSequence()) {
    problems.Add(node, "robots", "expected a list");
    return;
  }
  if (node.size() > static_cast<size_t>(kMaxRobots)) {
    problems.Add(node, "robots",
                 "has " + std::to_string(node.size()) + " entries, at most " +
                     std::to_string(kMaxRobots) + " (docs/limits.md)");
    return;
  }
  std::map<int, std::string> ids;
  for (size_t i = 0; i < node.size(); ++i) {
    const YAML::Node entry = node[i];
    const std::string path = Index("robots", i);
    if (!CheckKeys(entry, path,
                   {"id", "start", "kinematics", "max_speed", "max_acceleration", "max_turn_rate",
                    "mount_height", "pan", "battery"},
                   problems)) {
      continue;
    }
    RobotSpec robot;
    if (Require(entry, path, "id", problems) && ReadId(entry, path, "id", robot.id, problems)) {
      const auto owner = ids.emplace(robot.id, path);
      if (!owner.second) {
        problems.Add(entry["id"], Join(path, "id"),
                     "duplicate robot id " + std::to_string(robot.id) + " (also " +
                         owner.first->second + ")");
      }
    }
    if (Require(entry, path, "start", problems)) {
      if (auto start = ReadTuple(entry["start"], Join(path, "start"), 3,
                                 "[x, y, theta] (m, m, rad)", problems)) {
        robot.start = {(*start)[0], (*start)[1], (*start)[2]};
        if (robot.start.position().cwiseAbs().maxCoeff() > kMaxCoordinate ||
            std::abs(robot.start.theta) > 2.0 * M_PI) {
          problems.Add(entry["start"], Join(path, "start"),
                       "x and y must be within +-" + Format(kMaxCoordinate) +
                           " m and theta within +-2 pi rad, got " + YAML::Dump(entry["start"]));
        } else if (context.region_ok) {
          const std::string why = WhyNotFree(context, robot.start.position());
          if (!why.empty()) problems.Add(entry["start"], Join(path, "start"), why);
        }
      }
    }
    if (auto kinematics =
            ReadChoice(entry, path, "kinematics", {"holonomic", "unicycle"}, problems)) {
      robot.kinematics =
          *kinematics == "holonomic" ? Kinematics::kHolonomic : Kinematics::kUnicycle;
    }
    ReadNumber(entry, path, "max_speed", robot.max_speed, problems, kSpeed);
    ReadNumber(entry, path, "max_acceleration", robot.max_acceleration, problems,
               AboveZeroAtMost(kMaxAcceleration, "m/s^2"));
    ReadNumber(entry, path, "max_turn_rate", robot.max_turn_rate, problems, kTurnRate);
    ReadNumber(entry, path, "mount_height", robot.mount_height, problems, kLength);
    if (entry["pan"].IsDefined()) ReadPan(entry["pan"], Join(path, "pan"), robot, problems);
    if (entry["battery"].IsDefined()) {
      ReadBattery(entry["battery"], Join(path, "battery"), robot, problems);
    }
    context.scenario.robots.push_back(std::move(robot));
  }
}

}  // namespace

Scenario ParseScenario(const std::string& yaml_text, const std::string& source) {
  Problems problems(source);
  const YAML::Node root = LoadYaml(yaml_text, source);
  Scenario scenario;
  scenario.source = source;
  if (!CheckKeys(
          root, "",
          {"region", "camera", "parameters", "degradations", "targets", "robots", "localization"},
          problems)) {
    problems.ThrowIfAny();
  }
  Context context{scenario, problems, false, {}, true};
  if (root["region"].IsDefined()) {
    ReadRegion(root["region"], context);
  } else {
    problems.Add(root, "region", "missing");
  }
  if (root["camera"].IsDefined()) ReadCamera(root["camera"], scenario, problems);
  if (root["parameters"].IsDefined()) ReadParameters(root["parameters"], context);
  if (root["degradations"].IsDefined()) {
    ReadDegradations(root["degradations"], scenario, problems);
  }
  if (root["targets"].IsDefined()) ReadTargets(root["targets"], context);
  if (root["robots"].IsDefined()) ReadRobots(root["robots"], context);
  if (root["localization"].IsDefined()) {
    ReadLocalization(root["localization"], context);
  }
  problems.ThrowIfAny();
  // The model's own checks, which a file that passed the reader's always passes.
  ValidateScenario(scenario);
  return scenario;
}

Scenario LoadScenario(const std::string& path) {
  return ParseScenario(ReadInputFile(path, "scenario"), path);
}

}  // namespace vantage
