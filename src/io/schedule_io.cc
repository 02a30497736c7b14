#include "vantage/io/schedule_io.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "key_path.h"
#include "read_file.h"
#include "vantage/core/error.h"
#include "vantage/core/geometry.h"
#include "vantage/core/limits.h"
#include "vantage/core/numbers.h"
#include "vantage/schedule/scheduler.h"

namespace vantage {
namespace {

using Json = nlohmann::json;
// The output keeps the documented key order, which is easier to read than nlohmann's sorted one.
using OrderedJson = nlohmann::ordered_json;

// ---- JSON paths and field errors. Every message starts with the JSON path of the field, so a
// user finds the problem without counting list entries by hand.

using detail::Index;
using detail::Join;

[[noreturn]] void Fail(const std::string& path, const std::string& problem) {
  throw InputError((path.empty() ? "(document)" : path) + ": " + problem);
}

// A value as it appears in a message: scalars as JSON text (strings quoted, cut when long),
// containers by kind only, since their text can be arbitrarily long.
std::string Describe(const Json& value) {
  if (value.is_object()) return "an object";
  if (value.is_array()) return "an array";
  std::string text = value.dump(-1, ' ', /*ensure_ascii=*/true);
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

// `coordinate`: a length or angle, bounded by kMaxCoordinate.
double AsNumber(const Json& value, const std::string& path, bool coordinate = false) {
  if (!value.is_number()) Fail(path, "expected a number, got " + Describe(value));
  const double number = value.get<double>();
  if (!std::isfinite(number)) Fail(path, "must be finite, got " + Describe(value));
  if (coordinate && std::abs(number) > kMaxCoordinate) {
    Fail(path, "must be within +-1e6, got " + Describe(value));
  }
  return number;
}

int AsInteger(const Json& value, const std::string& path) {
  if (!value.is_number_integer()) Fail(path, "expected an integer, got " + Describe(value));
  // nlohmann keeps non-negative integers unsigned; both kinds must fit an int id.
  const bool fits =
      value.is_number_unsigned()
          ? value.get<std::uint64_t>() <= static_cast<std::uint64_t>(INT_MAX)
          : value.get<std::int64_t>() >= INT_MIN && value.get<std::int64_t>() <= INT_MAX;
  if (!fits) {
    Fail(path, "must be an integer in [" + std::to_string(INT_MIN) + ", " +
                   std::to_string(INT_MAX) + "], got " + Describe(value));
  }
  return static_cast<int>(value.get<std::int64_t>());
}

const Json& AsList(const Json& value, const std::string& path) {
  if (!value.is_array()) Fail(path, "expected a list, got " + Describe(value));
  return value;
}

// A list of at most `max` entries (docs/limits.md), checked before any entry is read.
const Json& AsList(const Json& value, const std::string& path, size_t max) {
  AsList(value, path);
  if (value.size() > max) {
    Fail(path, "has " + std::to_string(value.size()) + " entries, at most " + std::to_string(max) +
                   " (docs/limits.md)");
  }
  return value;
}

// An object of the state: its JSON path and the keys it may have. Checks on construction that
// it is an object without unknown keys, as the YAML scenario loader does, so a misspelt optional
// key is reported instead of silently taking its default.
class Fields {
 public:
  Fields(const Json& value, std::string path, std::initializer_list<const char*> known)
      : value_(value), path_(std::move(path)) {
    if (!value.is_object()) Fail(path_, "expected an object, got " + Describe(value));
    const std::set<std::string> names(known.begin(), known.end());
    for (auto it = value.begin(); it != value.end(); ++it) {
      if (names.count(it.key())) continue;
      std::string list;
      for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
      Fail(Path(it.key()), "unknown key (known: " + list + ")");
    }
  }

  std::string Path(const std::string& key) const { return Join(path_, key); }

  const Json* Find(const char* key) const {
    const auto it = value_.find(key);
    return it == value_.end() ? nullptr : &*it;
  }

  const Json& Get(const char* key) const {
    const Json* value = Find(key);
    if (!value) Fail(Path(key), "missing");
    return *value;
  }

  // Required fields. A coordinate is a length or angle, bounded by kMaxCoordinate.
  int Integer(const char* key) const { return AsInteger(Get(key), Path(key)); }
  double Coordinate(const char* key) const { return AsNumber(Get(key), Path(key), true); }

  // Optional fields: `out` keeps its default when the key is absent.
  void Number(const char* key, double& out) const {
    if (const Json* value = Find(key)) out = AsNumber(*value, Path(key));
  }
  void Coordinate(const char* key, double& out) const {
    if (const Json* value = Find(key)) out = AsNumber(*value, Path(key), true);
  }
  void Integer(const char* key, int& out) const {
    if (const Json* value = Find(key)) out = AsInteger(*value, Path(key));
  }

 private:
  const Json& value_;
  std::string path_;
};

// ---- Reading and parsing the text

std::string ReadText(const std::string& path) {
  std::ostringstream text;
  if (path == "-") {
    text << std::cin.rdbuf();
    return text.str();
  }
  return detail::ReadInputFile(path, "state");
}

// A SAX pass over the document that reports, with its JSON path, what the DOM parse would
// resolve silently: a repeated key (nlohmann keeps the last value) or a number too large for a
// double. Linear in the document (nlohmann's DOM parse with a callback is quadratic in the length
// of an array of objects).
class PathTracker {
 public:
  using number_integer_t = Json::number_integer_t;
  using number_unsigned_t = Json::number_unsigned_t;
  using number_float_t = Json::number_float_t;
  using string_t = Json::string_t;
  using binary_t = Json::binary_t;

  bool null() { return Value(); }
  bool boolean(bool) { return Value(); }
  bool number_integer(number_integer_t) { return Value(); }
  bool number_unsigned(number_unsigned_t) { return Value(); }
  bool number_float(number_float_t value, const string_t&) {
    if (!std::isfinite(value)) Fail(Path(), "number out of range (too large for a double)");
    return Value();
  }
  bool string(string_t&) { return Value(); }
  bool binary(binary_t&) { return Value(); }
  bool start_object(std::size_t) {
    frames_.push_back({true, {}, {}, 0});
    return true;
  }
  bool key(string_t& key) {
    frames_.back().key = key;
    if (!frames_.back().keys.insert(key).second) Fail(Path(), "repeated key");
    return true;
  }
  bool end_object() { return End(); }
  bool start_array(std::size_t) {
    frames_.push_back({false, {}, {}, 0});
    return true;
  }
  bool end_array() { return End(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
    // nlohmann reports a float that overflows (1e400) as an out_of_range parse error.
    if (dynamic_cast<const Json::out_of_range*>(&e) != nullptr)
      Fail(Path(), "number out of range (too large for a double)");
    throw InputError(SyntaxMessage(e));
  }

  // The path of the value being parsed.
  std::string Path() const {
    std::string path;
    for (const Frame& frame : frames_) {
      path = frame.object ? Join(path, frame.key) : Index(path, frame.index);
    }
    return path;
  }

 private:
  struct Frame {
    bool object = false;
    std::set<std::string> keys;  // keys seen so far (objects)
    std::string key;             // the current key (objects)
    size_t index = 0;            // the current element (arrays)
  };

  static std::string SyntaxMessage(const nlohmann::detail::exception& e);

  bool Value() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
    return true;
  }
  bool End() {
    frames_.pop_back();
    return Value();
  }

  std::vector<Frame> frames_;
};

// nlohmann's message reads "[json.exception.parse_error.101] parse error at line 1, column 5:
// syntax error ..."; keep the line and column and the description, drop the exception id.
std::string SyntaxDetail(const std::string& what) {
  const size_t at = what.find(" at line ");
  const size_t colon = what.find(": ", at == std::string::npos ? 0 : at);
  if (at == std::string::npos || colon == std::string::npos) return what;
  return "(" + what.substr(at + 4, colon - at - 4) + "): " + what.substr(colon + 2);
}

std::string PathTracker::SyntaxMessage(const nlohmann::detail::exception& e) {
  const auto* parse = dynamic_cast<const Json::parse_error*>(&e);
  return "JSON syntax error" + (parse ? " at byte " + std::to_string(parse->byte) : std::string()) +
         " " + SyntaxDetail(e.what());
}

Json ParseJson(const std::string& text) {
  PathTracker tracker;
  Json::sax_parse(text, &tracker);  // throws InputError for what it finds
  try {
    return Json::parse(text);
  } catch (const Json::exception& e) {  // the SAX pass saw the same document: not expected
    throw InputError("JSON: " + std::string(e.what()));
  }
}

// ---- The state

// The state as the file gives it, before the default region is filled in.
struct FileState {
  SchedulerConfig config;
  std::optional<Region> region;  // none: the default box
  std::vector<RobotState> robots;
  std::vector<TargetEstimate> targets;
  SchedulerMemory memory;
};

Policy ReadPolicy(const Json& value, const std::string& path) {
  const std::string expected = std::string("expected \"") + PolicyName(Policy::kPaper) +
                               "\" or \"" + PolicyName(Policy::kBalanced) + "\", got ";
  if (!value.is_string()) Fail(path, expected + Describe(value));
  try {
    return ParsePolicy(value.get<std::string>());
  } catch (const InputError&) {
    Fail(path, expected + Describe(value));
  }
}

SchedulerConfig ReadConfig(const Json* value) {
  SchedulerConfig c;
  if (value) {
    const Fields f(
        *value, "parameters",
        {"battery_weight", "clearance", "d_opt", "exact_partition_limit", "fov", "handoff_margin",
         "handover_floor", "handover_time", "hold_margin", "hold_time", "max_prediction",
         "max_unserved", "period", "plan_horizon", "policy", "sigma", "threshold", "view_angle"});
    if (const Json* policy = f.Find("policy")) c.policy = ReadPolicy(*policy, f.Path("policy"));
    f.Coordinate("d_opt", c.evaluation.d_opt);
    f.Coordinate("sigma", c.evaluation.sigma);
    f.Coordinate("view_angle", c.evaluation.view_angle);
    f.Number("fov", c.evaluation.fov);
    f.Number("clearance", c.evaluation.clearance);
    f.Number("threshold", c.threshold);
    f.Number("period", c.period);
    f.Number("handoff_margin", c.handoff_margin);
    f.Number("battery_weight", c.battery_weight);
    f.Number("max_prediction", c.max_prediction);
    f.Number("plan_horizon", c.plan_horizon);
    f.Number("hold_time", c.hold_time);
    f.Number("hold_margin", c.hold_margin);
    f.Number("handover_time", c.handover_time);
    f.Number("handover_floor", c.handover_floor);
    f.Number("max_unserved", c.max_unserved);
    f.Integer("exact_partition_limit", c.exact_partition_limit);
  }
  // Checked here rather than only in Schedule: the default region is grown by d_opt and sigma.
  try {
    Validate(c);
  } catch (const InputError& e) {
    Fail("parameters", e.what());
  }
  return c;
}

Vector2 ReadPoint(const Json& value, const std::string& path) {
  if (!value.is_array() || value.size() != 2) Fail(path, "expected [x, y], got " + Describe(value));
  return {AsNumber(value[0], Index(path, 0), /*coordinate=*/true),
          AsNumber(value[1], Index(path, 1), /*coordinate=*/true)};
}

Polygon ReadPolygon(const Json& value, const std::string& path) {
  if (!value.is_array()) Fail(path, "expected a list of [x, y] vertices, got " + Describe(value));
  Polygon polygon;
  for (size_t i = 0; i < value.size(); ++i) {
    polygon.vertices.push_back(ReadPoint(value[i], Index(path, i)));
  }
  ValidatePolygon(polygon, path);
  return polygon;
}

std::optional<Region> ReadRegion(const Json* value) {
  if (!value) return std::nullopt;
  const Fields f(*value, "region", {"boundary", "obstacles"});
  // Counted before anything is read: validation and navigation are quadratic and cubic in it.
  size_t vertices = f.Get("boundary").is_array() ? f.Get("boundary").size() : 0;
  if (const Json* obstacles = f.Find("obstacles"); obstacles && obstacles->is_array()) {
    for (const Json& o : *obstacles) {
      if (o.is_object() && o.contains("polygon") && o["polygon"].is_array())
        vertices += o["polygon"].size();
    }
  }
  if (vertices > static_cast<size_t>(kMaxRegionVertices)) {
    Fail("region", "has " + std::to_string(vertices) + " vertices, at most " +
                       std::to_string(kMaxRegionVertices) + " (docs/limits.md)");
  }
  Region region;
  region.boundary = ReadPolygon(f.Get("boundary"), f.Path("boundary"));
  if (const Json* obstacles = f.Find("obstacles")) {
    const std::string path = f.Path("obstacles");
    AsList(*obstacles, path);
    for (size_t i = 0; i < obstacles->size(); ++i) {
      const Fields o((*obstacles)[i], Index(path, i), {"height", "polygon"});
      double height = 1.0;
      o.Number("height", height);
      region.obstacles.push_back(
          MakeObstacle(ReadPolygon(o.Get("polygon"), o.Path("polygon")), height, Index(path, i)));
    }
  }
  return region;
}

Pose2 ReadPose(const Json& value, const std::string& path, const char* heading,
               bool heading_required) {
  const Fields f(value, path, {"x", "y", heading});
  Pose2 pose;
  pose.x = f.Coordinate("x");
  pose.y = f.Coordinate("y");
  if (heading_required) {
    pose.theta = f.Coordinate(heading);
  } else {
    f.Coordinate(heading, pose.theta);
  }
  return pose;
}

void ReadBattery(const Json& value, const std::string& path, RobotState& robot) {
  const Fields f(value, path,
                 {"camera_power", "capacity", "charge", "idle_power", "per_metre", "per_radian"});
  EnergyModel& energy = robot.energy;
  f.Number("capacity", energy.capacity);
  f.Number("per_metre", energy.per_metre);
  f.Number("per_radian", energy.per_radian);
  f.Number("idle_power", energy.idle_power);
  f.Number("camera_power", energy.camera_power);
  robot.charge = energy.capacity;
  f.Number("charge", robot.charge);
  // The library checks the capacity itself; a charge above it is a state that cannot occur.
  if (energy.capacity > 0.0 && robot.charge > energy.capacity) {
    std::ostringstream problem;
    problem << "must be at most the capacity " << energy.capacity << " J, got " << robot.charge;
    Fail(f.Path("charge"), problem.str());
  }
}

RobotState ReadRobot(const Json& value, const std::string& path) {
  const Fields f(value, path, {"battery", "id", "max_speed", "pose"});
  RobotState robot;
  robot.id = f.Integer("id");
  // The camera pans independently of the base, so its heading does not matter to the scheduler.
  robot.pose = ReadPose(f.Get("pose"), f.Path("pose"), "theta", /*heading_required=*/false);
  f.Number("max_speed", robot.max_speed);
  robot.charge = robot.energy.capacity;
  if (const Json* battery = f.Find("battery")) ReadBattery(*battery, f.Path("battery"), robot);
  return robot;
}

TargetEstimate ReadTarget(const Json& value, const std::string& path) {
  const Fields f(value, path, {"id", "pose", "searched", "velocity"});
  TargetEstimate target;
  target.id = f.Integer("id");
  // A target's facing decides where the camera stands: no silent default for phi.
  target.pose = ReadPose(f.Get("pose"), f.Path("pose"), "phi", /*heading_required=*/true);
  if (const Json* velocity = f.Find("velocity")) {
    const Fields v(*velocity, f.Path("velocity"), {"x", "y"});
    target.velocity = {v.Coordinate("x"), v.Coordinate("y")};
  }
  if (const Json* searched = f.Find("searched")) {
    if (!searched->is_boolean()) {
      Fail(f.Path("searched"), "expected true or false, got " + Describe(*searched));
    }
    target.searched = searched->get<bool>();
  }
  return target;
}

// Memory keys are target ids written as JSON object keys; only the canonical decimal form is
// accepted, so "1" and "01" cannot both name target 1.
int ReadIdKey(const std::string& key, const std::string& path) {
  errno = 0;
  char* end = nullptr;
  const long id = std::strtol(key.c_str(), &end, 10);
  if (key.empty() || *end != '\0' || errno == ERANGE || id < INT_MIN || id > INT_MAX ||
      std::to_string(id) != key) {
    Fail(path, "expected a target id (a decimal integer) as the key");
  }
  return static_cast<int>(id);
}

// `{"<target id>": value, ...}` read with `read` into `out`.
template <typename T, typename Read>
void ReadById(const Fields& f, const char* key, std::map<int, T>& out, Read read) {
  const Json* object = f.Find(key);
  if (!object) return;
  const std::string path = f.Path(key);
  if (!object->is_object()) Fail(path, "expected an object, got " + Describe(*object));
  for (auto it = object->begin(); it != object->end(); ++it) {
    const std::string entry = Join(path, it.key());
    out[ReadIdKey(it.key(), entry)] = read(it.value(), entry);
  }
}

double ReadNonNegative(const Json& value, const std::string& path) {
  const double v = AsNumber(value, path);
  if (v < 0.0) Fail(path, "is " + FormatNumber(v) + " s, expected >= 0");
  return v;
}

SchedulerMemory ReadMemory(const Json* value) {
  SchedulerMemory memory;
  if (!value) return memory;
  const Fields f(*value, "memory",
                 {"groups", "handovers", "last_count_change", "observer_of_target", "since_change",
                  "since_count_change", "since_handoff", "unserved"});
  ReadById(f, "observer_of_target", memory.observer_of_target, AsInteger);
  ReadById(f, "unserved", memory.unserved, ReadNonNegative);
  ReadById(f, "since_handoff", memory.since_handoff, ReadNonNegative);
  ReadById(f, "handovers", memory.handovers, [](const Json& v, const std::string& path) {
    const Fields h(v, path, {"elapsed", "from_robot"});
    return Handover{h.Integer("from_robot"), ReadNonNegative(h.Get("elapsed"), h.Path("elapsed"))};
  });
  if (const Json* groups = f.Find("groups")) {
    const std::string path = f.Path("groups");
    for (size_t i = 0; i < AsList(*groups, path).size(); ++i) {
      const std::string entry = Index(path, i);
      std::vector<int> ids;
      for (size_t k = 0; k < AsList((*groups)[i], entry).size(); ++k) {
        ids.push_back(AsInteger((*groups)[i][k], Index(entry, k)));
      }
      std::sort(ids.begin(), ids.end());
      memory.groups.push_back(ids);
    }
    std::sort(memory.groups.begin(), memory.groups.end());
  }
  if (const Json* v = f.Find("since_change")) {
    memory.since_change = ReadNonNegative(*v, f.Path("since_change"));
  }
  if (const Json* v = f.Find("since_count_change")) {
    memory.since_count_change = ReadNonNegative(*v, f.Path("since_count_change"));
  }
  f.Integer("last_count_change", memory.last_count_change);
  if (memory.last_count_change < -1 || memory.last_count_change > 1) {
    Fail(f.Path("last_count_change"),
         "is " + std::to_string(memory.last_count_change) + ", expected -1, 0 or 1");
  }
  return memory;
}

FileState ReadState(const Json& document) {
  const Fields f(document, "", {"memory", "parameters", "region", "robots", "targets"});
  FileState state;
  state.config = ReadConfig(f.Find("parameters"));
  state.region = ReadRegion(f.Find("region"));
  const Json& robots = AsList(f.Get("robots"), "robots", kMaxRobots);
  for (size_t i = 0; i < robots.size(); ++i) {
    state.robots.push_back(ReadRobot(robots[i], Index("robots", i)));
  }
  const Json& targets = AsList(f.Get("targets"), "targets", kMaxTargets);
  for (size_t i = 0; i < targets.size(); ++i) {
    state.targets.push_back(ReadTarget(targets[i], Index("targets", i)));
  }
  state.memory = ReadMemory(f.Find("memory"));
  return state;
}

// Without a region, the box around every robot and target grown by d_opt plus four sigma holds
// every camera position with a non-negligible evaluation (as `vantage placement` does).
Region DefaultRegion(const FileState& state) {
  std::vector<Vector2> points;
  for (const RobotState& r : state.robots) points.push_back(r.pose.position());
  for (const TargetEstimate& t : state.targets) points.push_back(t.pose.position());
  if (points.empty()) points.push_back(Vector2::Zero());
  Vector2 lo = points.front();
  Vector2 hi = lo;
  for (const Vector2& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const EvaluationParams& e = state.config.evaluation;
  const double margin = e.d_opt + 4.0 * e.sigma;
  return MakeBoxRegion(lo.x() - margin, lo.y() - margin, hi.x() + margin, hi.y() + margin);
}

// The scheduler does not look at where robots stand, but a robot outside the floor or inside an
// obstacle means the state is inconsistent: say so rather than send it through a wall.
std::vector<std::string> RobotPlacementWarnings(const std::vector<RobotState>& robots,
                                                const Region& region) {
  std::vector<std::string> warnings;
  for (const RobotState& r : robots) {
    if (IsFree(region, r.pose.position())) continue;
    const int obstacle = ObstacleAt(region, r.pose.position());
    std::ostringstream w;
    w << "robot " << r.id << " at (" << r.pose.x << ", " << r.pose.y << ") is ";
    if (obstacle >= 0) {
      w << "inside obstacle " << obstacle + 1;
    } else {
      w << "outside the region";
    }
    warnings.push_back(w.str());
  }
  return warnings;
}

// ---- The output

OrderedJson AssignmentJson(const Assignment& a) {
  return {{"robot", a.robot_id},
          {"targets", a.target_ids},
          {"goal", {{"x", a.goal.x}, {"y", a.goal.y}, {"aim", a.goal.theta}}},
          {"predicted_value", a.predicted_value},
          {"unique", a.unique},
          {"distance", a.distance},
          {"handoff", a.handoff},
          {"watching", a.watching}};
}

OrderedJson MemoryJson(const SchedulerMemory& memory) {
  OrderedJson observers = OrderedJson::object();
  for (const auto& [target, robot] : memory.observer_of_target) {
    observers[std::to_string(target)] = robot;
  }
  OrderedJson unserved = OrderedJson::object();
  for (const auto& [target, time] : memory.unserved) unserved[std::to_string(target)] = time;
  OrderedJson since_handoff = OrderedJson::object();
  for (const auto& [target, time] : memory.since_handoff)
    since_handoff[std::to_string(target)] = time;
  OrderedJson handovers = OrderedJson::object();
  for (const auto& [target, h] : memory.handovers) {
    handovers[std::to_string(target)] = {{"from_robot", h.from_robot}, {"elapsed", h.elapsed}};
  }
  // The balanced policy's fields only where they hold something, so the paper's memory stays
  // as short as it is.
  OrderedJson out = {{"observer_of_target", observers}};
  if (!memory.groups.empty()) out["groups"] = memory.groups;
  if (memory.since_change > 0.0) out["since_change"] = memory.since_change;
  if (memory.since_count_change > 0.0) out["since_count_change"] = memory.since_count_change;
  if (memory.last_count_change != 0) out["last_count_change"] = memory.last_count_change;
  if (!handovers.empty()) out["handovers"] = handovers;
  if (!unserved.empty()) out["unserved"] = unserved;
  if (!since_handoff.empty()) out["since_handoff"] = since_handoff;
  return out;
}

OrderedJson ResultJson(const ScheduleResult& result, Policy policy,
                       const std::vector<std::string>& warnings) {
  const Decision& d = result.decision;
  // Every group, observed or not, in a stable order (by smallest target id).
  std::vector<std::vector<int>> groups = d.unobserved;
  for (const Assignment& a : d.assignments) {
    if (!a.target_ids.empty()) groups.push_back(a.target_ids);
  }
  std::sort(groups.begin(), groups.end());
  OrderedJson assignments = OrderedJson::array();
  for (const Assignment& a : d.assignments) assignments.push_back(AssignmentJson(a));
  OrderedJson out;
  out["policy"] = PolicyName(policy);
  out["camera_count"] = d.camera_count;
  out["groups"] = groups;
  out["assignments"] = assignments;
  out["released"] = d.released;
  out["depleted"] = d.depleted;
  out["unobserved"] = d.unobserved;
  out["warnings"] = warnings;
  out["memory"] = MemoryJson(result.memory);
  return out;
}

}  // namespace

ScheduleState ParseScheduleState(const std::string& json_text, const std::string& source) {
  FileState file;
  // Every problem of the text names its source first, as the scenario loader does.
  try {
    file = ReadState(ParseJson(json_text));
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  ScheduleState state;
  state.region = file.region ? *file.region : DefaultRegion(file);
  state.warnings = RobotPlacementWarnings(file.robots, state.region);
  state.config = file.config;
  state.robots = std::move(file.robots);
  state.targets = std::move(file.targets);
  state.memory = std::move(file.memory);
  return state;
}

ScheduleState LoadScheduleState(const std::string& path) {
  const std::string text = ReadText(path);
  return ParseScheduleState(text, path == "-" ? "(stdin)" : path);
}

std::string ScheduleResultToJson(const ScheduleResult& result, Policy policy,
                                 const std::vector<std::string>& warnings) {
  return ResultJson(result, policy, warnings).dump();
}

}  // namespace vantage
