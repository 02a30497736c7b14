#include "vantage/model/scenario.h"

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "vantage/core/error.h"
#include "vantage/core/numbers.h"

namespace vantage {
namespace {

// Collects every problem as "<key path>: <what>", so a caller fixes a scenario in one pass.
class Problems {
 public:
  void Add(const std::string& key, const std::string& what) { lines_.push_back(key + ": " + what); }
  // A check that throws InputError (the modules' Validate functions), recorded under `key`.
  void Check(const std::string& key, const std::function<void()>& check) {
    try {
      check();
    } catch (const InputError& e) {
      Add(key, e.what());
    }
  }
  void Positive(const std::string& key, double value, const char* unit) {
    if (!(std::isfinite(value) && value > 0.0)) {
      Add(key, "is " + FormatNumber(value) + Unit(unit) + ", expected > 0");
    }
  }
  void NonNegative(const std::string& key, double value, const char* unit) {
    if (!(std::isfinite(value) && value >= 0.0)) {
      Add(key, "is " + FormatNumber(value) + Unit(unit) + ", expected >= 0");
    }
  }
  void Finite(const std::string& key, double value) {
    if (!std::isfinite(value)) Add(key, "is " + FormatNumber(value) + ", expected a finite value");
  }
  void ThrowIfAny(const std::string& source) const {
    if (lines_.empty()) return;
    std::ostringstream message;
    message << (source.empty() ? std::string("scenario") : source) << ": " << lines_.size()
            << (lines_.size() == 1 ? " problem" : " problems");
    for (const std::string& line : lines_) message << "\n  " << line;
    VANTAGE_THROW(message.str());
  }

 private:
  static std::string Unit(const char* unit) { return *unit ? std::string(" ") + unit : ""; }
  std::vector<std::string> lines_;
};

std::string Key(const std::string& list, size_t index, const std::string& field) {
  return list + "[" + std::to_string(index) + "]." + field;
}

void CheckPlace(const Region& region, const std::string& key, const Vector2& p, Problems& out) {
  if (!p.allFinite()) {
    out.Add(key, "is not finite");
  } else if (!Contains(region.boundary, p)) {
    out.Add(key,
            "(" + FormatNumber(p.x()) + ", " + FormatNumber(p.y()) + ") is outside the region");
  } else if (ObstacleAt(region, p) >= 0) {
    out.Add(key, "(" + FormatNumber(p.x()) + ", " + FormatNumber(p.y()) + ") is inside obstacle " +
                     std::to_string(ObstacleAt(region, p)));
  }
}

void CheckTrajectory(const Region& region, const std::string& key, const TrajectorySpec& t,
                     Problems& out) {
  CheckPlace(region, key + ".start", t.start, out);
  if (!t.velocity.allFinite()) out.Add(key + ".velocity", "is not finite");
  for (size_t k = 0; k < t.waypoints.size(); ++k) {
    if (!t.waypoints[k].allFinite()) {
      out.Add(key + ".waypoints[" + std::to_string(k) + "]", "is not finite");
    }
  }
  if (t.kind == TrajectoryKind::kWaypoints) {
    if (t.waypoints.empty()) out.Add(key + ".waypoints", "is empty");
    if (t.speeds.size() != 1 && t.speeds.size() != t.waypoints.size()) {
      out.Add(key + ".speeds", "has " + std::to_string(t.speeds.size()) + " speeds for " +
                                   std::to_string(t.waypoints.size()) +
                                   " legs, expected 1 or one per leg");
    }
  }
  for (size_t k = 0; k < t.speeds.size(); ++k) {
    out.NonNegative(key + ".speeds[" + std::to_string(k) + "]", t.speeds[k], "m/s");
  }
  out.NonNegative(key + ".speed", t.speed, "m/s");
  out.Finite(key + ".heading", t.heading);
  out.NonNegative(key + ".manoeuvre_index", t.manoeuvre_index, "rad/s^0.5");
  if (t.facing) out.Finite(key + ".facing", *t.facing);
  out.NonNegative(key + ".enter_time", t.enter_time, "s");
}

void CheckTargets(const Scenario& s, Problems& out) {
  std::set<int> ids;
  std::map<std::pair<std::string, int>, int> tag_owner;  // (family, tag id) -> target id
  for (size_t i = 0; i < s.targets.size(); ++i) {
    const TargetSpec& t = s.targets[i];
    if (!ids.insert(t.id).second)
      out.Add(Key("targets", i, "id"), std::to_string(t.id) + " is used twice");
    const std::string body = Key("targets", i, "body");
    out.Positive(body + ".length", t.body.length, "m");
    out.Positive(body + ".width", t.body.width, "m");
    out.Positive(body + ".height", t.body.height, "m");
    if (t.body.tags.empty())
      out.Add(body + ".tags", "is empty; a target needs at least a front tag");
    for (size_t k = 0; k < t.body.tags.size(); ++k) {
      const TagSpec& tag = t.body.tags[k];
      const std::string key = body + ".tags[" + std::to_string(k) + "].";
      out.Positive(key + "size", tag.size, "m");
      out.Positive(key + "center_height", tag.center_height, "m");
      if (tag.id < 0) out.Add(key + "id", std::to_string(tag.id) + " is negative");
      const auto [it, fresh] = tag_owner.emplace(std::make_pair(t.body.family, tag.id), t.id);
      if (!fresh) {
        out.Add(key + "id", t.body.family + " tag " + std::to_string(tag.id) +
                                " is also on target " + std::to_string(it->second));
      }
    }
    CheckTrajectory(s.region, Key("targets", i, "trajectory"), t.trajectory, out);
  }
}

void CheckRobots(const Scenario& s, Problems& out) {
  std::set<int> ids;
  for (size_t i = 0; i < s.robots.size(); ++i) {
    const RobotSpec& r = s.robots[i];
    if (!ids.insert(r.id).second)
      out.Add(Key("robots", i, "id"), std::to_string(r.id) + " is used twice");
    CheckPlace(s.region, Key("robots", i, "start"), r.start.position(), out);
    out.Finite(Key("robots", i, "start.theta"), r.start.theta);
    out.Positive(Key("robots", i, "max_speed"), r.max_speed, "m/s");
    out.Positive(Key("robots", i, "max_acceleration"), r.max_acceleration, "m/s^2");
    out.Positive(Key("robots", i, "max_turn_rate"), r.max_turn_rate, "rad/s");
    out.Positive(Key("robots", i, "pan.max_rate"), r.pan_max_rate, "rad/s");
    out.Positive(Key("robots", i, "mount_height"), r.mount_height, "m");
    if (!(std::isfinite(r.pan_min) && std::isfinite(r.pan_max) && r.pan_min < r.pan_max)) {
      out.Add(Key("robots", i, "pan"), "limits [" + FormatNumber(r.pan_min) + ", " +
                                           FormatNumber(r.pan_max) + "] rad, expected min < max");
    } else if (!(r.pan_start >= r.pan_min && r.pan_start <= r.pan_max)) {
      out.Add(Key("robots", i, "pan.start"),
              "is " + FormatNumber(r.pan_start) + " rad, outside the limits [" +
                  FormatNumber(r.pan_min) + ", " + FormatNumber(r.pan_max) + "]");
    }
    out.Check(Key("robots", i, "battery"), [&] { Validate(r.energy, "battery"); });
    if (std::isnan(r.charge) || r.charge > r.energy.capacity) {
      out.Add(Key("robots", i, "battery.charge"),
              "is " + FormatNumber(r.charge) + " J, expected at most the capacity " +
                  FormatNumber(r.energy.capacity) + " J (negative: full)");
    }
  }
}

void CheckLocalization(const Scenario& s, Problems& out) {
  const LocalizationSpec& l = s.localization;
  if (!l.enabled) return;
  out.Positive("localization.period", l.period, "s");
  out.Check("localization.odometry", [&] { ValidateOdometryNoise(l.odometry); });
  for (size_t b = 0; b < l.beacons.size(); ++b) {
    CheckPlace(s.region, Key("localization.beacons", b, "position"), l.beacons[b].p_WU, out);
  }
  std::set<int> robots, beacons;
  for (const RobotSpec& r : s.robots) robots.insert(r.id);
  for (size_t k = 0; k < l.beacon_robots.size(); ++k) {
    const int id = l.beacon_robots[k];
    const std::string key = "localization.beacon_robots[" + std::to_string(k) + "]";
    if (!robots.count(id)) out.Add(key, "robot " + std::to_string(id) + " is not in robots");
    if (!beacons.insert(id).second)
      out.Add(key, "robot " + std::to_string(id) + " is listed twice");
  }
  std::set<std::pair<std::string, int>> tags;  // (family, id) of the targets' and wall tags
  for (const TargetSpec& t : s.targets) {
    for (const TagSpec& tag : t.body.tags) tags.emplace(t.body.family, tag.id);
  }
  for (size_t k = 0; k < l.wall_tags.size(); ++k) {
    const WallTagSpec& w = l.wall_tags[k];
    CheckPlace(s.region, Key("localization.wall_tags", k, "position"), w.p_W, out);
    out.Positive(Key("localization.wall_tags", k, "size"), w.size, "m");
    out.Positive(Key("localization.wall_tags", k, "height"), w.center_height, "m");
    if (!std::isfinite(w.facing))
      out.Add(Key("localization.wall_tags", k, "facing"), "is not finite");
    if (w.id < 0) {
      out.Add(Key("localization.wall_tags", k, "id"), std::to_string(w.id) + " is negative");
    } else if (!tags.emplace(w.family, w.id).second) {
      out.Add(Key("localization.wall_tags", k, "id"),
              w.family + " tag " + std::to_string(w.id) + " is already a target's or a wall tag's");
    }
  }
  const int pinging = static_cast<int>(l.beacons.size() + l.beacon_robots.size());
  if (std::isfinite(l.period) && l.period > 0.0) {
    out.Check("localization.ranging", [&] { ValidateRanging(l.ranging, pinging, l.period); });
  }
}

}  // namespace

void ValidateScenario(const Scenario& s) {
  Problems out;
  out.Check("region", [&] { ValidateRegion(s.region); });
  out.Positive("region.wall_height", s.wall_height, "m");
  if (s.camera) {
    out.Check("camera", [&] {
      ValidateCameraModel(CameraModel{*s.camera, s.camera_distortion}, "camera");
    });
  }
  out.Positive("camera.frame_rate", s.frame_rate, "Hz");
  if (!(s.released_frame_rate >= 0.0 && s.released_frame_rate <= s.frame_rate)) {
    out.Add("camera.released_frame_rate",
            "is " + FormatNumber(s.released_frame_rate) +
                " Hz, expected in [0, frame_rate = " + FormatNumber(s.frame_rate) + "]");
  }
  const ScenarioParameters& p = s.parameters;
  out.Check("parameters", [&] { Validate(p.evaluation); });
  if (!(p.threshold >= 0.0 && p.threshold <= 1.0)) {
    out.Add("parameters.threshold", "is " + FormatNumber(p.threshold) + ", expected in [0, 1]");
  }
  out.Positive("parameters.period", p.period, "s");
  out.Positive("parameters.rate", p.rate, "Hz");
  out.Positive("parameters.duration", p.duration, "s");
  const Degradations& d = s.degradations;
  out.NonNegative("degradations.noise_sigma", d.noise_sigma, "");
  out.NonNegative("degradations.defocus_sigma_px", d.defocus_sigma_px, "px");
  out.NonNegative("degradations.exposure_time", d.exposure_time, "s");
  out.Positive("degradations.gain", d.gain, "");
  for (size_t k = 0; k < s.entrances.size(); ++k) {
    if (!s.entrances[k].first.allFinite() || !s.entrances[k].second.allFinite()) {
      out.Add("region.entrances[" + std::to_string(k) + "]", "is not finite");
    }
  }
  CheckTargets(s, out);
  CheckRobots(s, out);
  CheckLocalization(s, out);
  out.ThrowIfAny(s.source);
}

CameraModel CameraModelFromScenario(const Scenario& scenario) {
  VANTAGE_THROW_UNLESS(scenario.camera.has_value(),
                       scenario.source << ": camera: missing; the scenario gives no intrinsics");
  CameraModel model = CameraModelFromIntrinsics(*scenario.camera);
  model.distortion = scenario.camera_distortion;
  ValidateCameraModel(model, scenario.source + ": camera");
  return model;
}

}  // namespace vantage
