#include "vantage/src/scenario.h"

#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "vantage/src/error.h"

namespace vantage {
namespace {

// Collects every problem with its line so a user fixes a file in one pass.
class Problems {
 public:
  explicit Problems(std::string source) : source_(std::move(source)) {}

  void Add(const YAML::Node& node, const std::string& key, const std::string& what) {
    std::ostringstream line;
    line << source_;
    if (node.IsDefined() && node.Mark().line >= 0) line << ":" << node.Mark().line + 1;
    line << ": " << (key.empty() ? "(document)" : key) << ": " << what;
    lines_.push_back(line.str());
  }

  void ThrowIfAny() const {
    if (lines_.empty()) return;
    std::ostringstream message;
    message << lines_.size() << (lines_.size() == 1 ? " problem" : " problems") << " in "
            << source_;
    for (const std::string& line : lines_) message << "\n  " << line;
    throw InputError(message.str());
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::vector<std::string> lines_;
};

// Reports keys of `map` not in `allowed`; returns false when `map` is not a map.
bool CheckKeys(const YAML::Node& map, const std::string& path, const std::set<std::string>& allowed,
               Problems& problems) {
  if (!map.IsMap()) {
    problems.Add(map, path, "expected a mapping");
    return false;
  }
  std::set<std::string> seen;
  for (const auto& entry : map) {
    std::string key;
    try {
      key = entry.first.as<std::string>();
    } catch (const YAML::Exception&) {  // a list or mapping used as a key
      problems.Add(entry.first, path,
                   "expected a plain key, got '" + YAML::Dump(entry.first) + "'");
      continue;
    }
    // yaml-cpp keeps duplicate keys and lookups see only the first: reject them.
    if (!seen.insert(key).second) {
      problems.Add(entry.first, path.empty() ? key : path + "." + key, "duplicate key");
      continue;
    }
    if (!allowed.count(key)) {
      std::string known;
      for (const std::string& k : allowed) known += (known.empty() ? "" : ", ") + k;
      problems.Add(entry.first, path.empty() ? key : path + "." + key,
                   "unknown key (known: " + known + ")");
    }
  }
  return true;
}

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// Reads map[key] as a finite double into `out` when present; `check` names a range problem.
void ReadNumber(const YAML::Node& map, const std::string& path, const std::string& key, double& out,
                Problems& problems, const std::function<std::string(double)>& check = nullptr) {
  const YAML::Node node = map[key];
  if (!node.IsDefined()) return;
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    problems.Add(node, Join(path, key), "expected a number, got '" + YAML::Dump(node) + "'");
    return;
  }
  if (!std::isfinite(value)) {
    problems.Add(node, Join(path, key), "must be finite, got " + YAML::Dump(node));
    return;
  }
  if (check) {
    const std::string problem = check(value);
    if (!problem.empty()) {
      problems.Add(node, Join(path, key), problem + ", got " + YAML::Dump(node));
      return;
    }
  }
  out = value;
}

void ReadInt(const YAML::Node& map, const std::string& path, const std::string& key, int& out,
             Problems& problems) {
  const YAML::Node node = map[key];
  if (!node.IsDefined()) return;
  try {
    out = node.as<int>();
  } catch (const YAML::Exception&) {
    problems.Add(node, Join(path, key), "expected an integer, got '" + YAML::Dump(node) + "'");
    return;
  }
  if (out <= 0) problems.Add(node, Join(path, key), "must be > 0, got " + YAML::Dump(node));
}

std::string Positive(double v) { return v > 0.0 ? "" : "must be > 0"; }

std::optional<Polygon> ReadPolygon(const YAML::Node& node, const std::string& path,
                                   Problems& problems) {
  if (!node.IsSequence()) {
    problems.Add(node, path, "expected a list of [x, y] vertices");
    return std::nullopt;
  }
  Polygon polygon;
  for (size_t i = 0; i < node.size(); ++i) {
    const YAML::Node vertex = node[i];
    const std::string where = path + "[" + std::to_string(i) + "]";
    try {
      if (!vertex.IsSequence() || vertex.size() != 2) throw YAML::Exception(vertex.Mark(), "");
      polygon.vertices.emplace_back(vertex[0].as<double>(), vertex[1].as<double>());
    } catch (const YAML::Exception&) {
      problems.Add(vertex, where, "expected [x, y] in metres, got " + YAML::Dump(vertex));
      return std::nullopt;
    }
  }
  try {
    ValidatePolygon(polygon, path);
  } catch (const InputError& e) {
    problems.Add(node, path, e.what());
    return std::nullopt;
  }
  return polygon;
}

void ReadRegion(const YAML::Node& node, Scenario& scenario, Problems& problems) {
  if (!CheckKeys(node, "region", {"boundary", "obstacles"}, problems)) return;
  if (!node["boundary"].IsDefined()) {
    problems.Add(node, "region.boundary", "missing");
  } else if (auto boundary = ReadPolygon(node["boundary"], "region.boundary", problems)) {
    scenario.region.boundary = *boundary;
    scenario.region.boundary_convex = IsConvex(*boundary);
  }
  const YAML::Node obstacles = node["obstacles"];
  if (!obstacles.IsDefined()) return;
  if (!obstacles.IsSequence()) {
    problems.Add(obstacles, "region.obstacles", "expected a list");
    return;
  }
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const YAML::Node entry = obstacles[i];
    const std::string path = "region.obstacles[" + std::to_string(i) + "]";
    if (!CheckKeys(entry, path, {"polygon", "height"}, problems)) continue;
    double height = 1.0;
    ReadNumber(entry, path, "height", height, problems, Positive);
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
  }
}

void ReadCamera(const YAML::Node& node, Scenario& scenario, Problems& problems) {
  if (!CheckKeys(node, "camera", {"width", "height", "fx", "fy", "cx", "cy"}, problems)) return;
  CameraIntrinsics camera;
  for (const char* key : {"width", "height", "fx", "fy"}) {
    if (!node[key].IsDefined()) problems.Add(node, std::string("camera.") + key, "missing");
  }
  ReadInt(node, "camera", "width", camera.width, problems);
  ReadInt(node, "camera", "height", camera.height, problems);
  ReadNumber(node, "camera", "fx", camera.fx, problems, Positive);
  ReadNumber(node, "camera", "fy", camera.fy, problems, Positive);
  // Without cx, cy the principal point is the image centre (pixel-centre convention).
  camera.cx = 0.5 * (camera.width - 1);
  camera.cy = 0.5 * (camera.height - 1);
  ReadNumber(node, "camera", "cx", camera.cx, problems);
  ReadNumber(node, "camera", "cy", camera.cy, problems);
  try {
    ValidateIntrinsics(camera, "camera");
  } catch (const InputError& e) {
    problems.Add(node, "camera", e.what());
    return;
  }
  scenario.camera = camera;
}

void ReadParameters(const YAML::Node& node, Scenario& scenario, Problems& problems) {
  if (!CheckKeys(node, "parameters", {"d_opt", "sigma", "view_angle", "threshold"}, problems)) {
    return;
  }
  ScenarioParameters& p = scenario.parameters;
  ReadNumber(node, "parameters", "d_opt", p.evaluation.d_opt, problems, Positive);
  ReadNumber(node, "parameters", "sigma", p.evaluation.sigma, problems, Positive);
  ReadNumber(node, "parameters", "view_angle", p.evaluation.view_angle, problems);
  ReadNumber(node, "parameters", "threshold", p.threshold, problems,
             [](double v) { return v >= 0.0 && v <= 1.0 ? "" : "must be in [0, 1]"; });
}

}  // namespace

Scenario ParseScenario(const std::string& yaml_text, const std::string& source) {
  Problems problems(source);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source + ":" + std::to_string(e.mark.line + 1) +
                     ": YAML syntax error: " + e.msg);
  }
  Scenario scenario;
  scenario.source = source;
  if (!CheckKeys(root, "", {"region", "camera", "parameters"}, problems)) {
    problems.ThrowIfAny();
  }
  if (root["region"].IsDefined()) {
    ReadRegion(root["region"], scenario, problems);
  } else {
    problems.Add(root, "region", "missing");
  }
  if (root["camera"].IsDefined()) ReadCamera(root["camera"], scenario, problems);
  if (root["parameters"].IsDefined()) ReadParameters(root["parameters"], scenario, problems);
  problems.ThrowIfAny();
  return scenario;
}

Scenario LoadScenario(const std::string& path) {
  std::ifstream file(path);
  VANTAGE_THROW_UNLESS(file.good(), "scenario file '" << path << "' cannot be read");
  std::ostringstream text;
  text << file.rdbuf();
  return ParseScenario(text.str(), path);
}

}  // namespace vantage
