#pragma once

// Strict YAML reading shared by io's file formats (scenarios, tag bundles): every problem
// collected with file:line:key so a user fixes a file in one pass. Internal to io.

#include <algorithm>
#include <climits>
#include <cmath>
#include <fstream>
#include <functional>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "key_path.h"
#include "read_file.h"
#include "vantage/core/error.h"
#include "vantage/core/geometry.h"
#include "vantage/core/limits.h"
#include "vantage/core/numbers.h"

namespace vantage::detail {

// libapriltag's families: the number of codes, and the widths (in cells) of the black border and
// of the whole printed tag with its white border, from apriltag_family_t.
struct TagFamilyInfo {
  const char* name;
  int codes;
  int width_at_border;
  int total_width;
};
inline constexpr TagFamilyInfo kTagFamilies[] = {
    {"tag36h11", 587, 8, 10},
    {"tag25h9", 35, 7, 9},
    {"tag16h5", 30, 6, 8},
    {"tagCircle21h7", 38, 5, 9},
    {"tagCircle49h12", 65535, 5, 11},
    {"tagStandard41h12", 2115, 5, 9},
    {"tagStandard52h13", 48714, 6, 10},
    {"tagCustom48h12", 42211, 6, 10},
};

inline const TagFamilyInfo* FindTagFamily(const std::string& name) {
  for (const TagFamilyInfo& family : kTagFamilies) {
    if (name == family.name) return &family;
  }
  return nullptr;
}

// The whole text of a file; `kind` names it in the message ("scenario file 'x' cannot be read").

// Parses YAML text; a syntax error is one InputError naming `source` and the line.
inline YAML::Node LoadYaml(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source + ":" + std::to_string(e.mark.line + 1) +
                     ": YAML syntax error: " + e.msg);
  }
}

inline std::string Format(double value) { return FormatNumber(value); }

inline std::string Format(const Vector2& p) {
  return "(" + Format(p.x()) + ", " + Format(p.y()) + ")";
}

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
    const size_t listed = std::min(lines_.size(), static_cast<size_t>(kMaxProblemsListed));
    for (size_t i = 0; i < listed; ++i) message << "\n  " << lines_[i];
    if (listed < lines_.size()) message << "\n  and " << lines_.size() - listed << " more";
    throw InputError(message.str());
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::vector<std::string> lines_;
};

// Reports keys of `map` not in `allowed`; returns false when `map` is not a map.
inline bool CheckKeys(const YAML::Node& map, const std::string& path,
                      const std::set<std::string>& allowed, Problems& problems) {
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

// Reports map[key] as missing (at the enclosing mapping's line) unless present; returns whether
// it is present.
inline bool Require(const YAML::Node& map, const std::string& path, const std::string& key,
                    Problems& problems) {
  if (map[key].IsDefined()) return true;
  problems.Add(map, Join(path, key), "missing");
  return false;
}

// A number written in decimal (IsDecimalNumber): yaml-cpp also converts 0x267, 0o17 and .inf.
// @throws YAML::BadConversion otherwise.
inline double AsDecimal(const YAML::Node& node) {
  if (!node.IsScalar() || !IsDecimalNumber(node.Scalar())) throw YAML::BadConversion(node.Mark());
  return node.as<double>();
}

// An integer written in decimal digits. @throws YAML::BadConversion otherwise (or out of range).
inline long long AsInteger(const YAML::Node& node) {
  if (!node.IsScalar() || !IsDecimalNumber(node.Scalar(), true)) {
    throw YAML::BadConversion(node.Mark());
  }
  return node.as<long long>();
}

// Reads map[key] as a finite double into `out` when present; `check` names a range problem.
// Returns whether a valid value was read.
inline bool ReadNumber(const YAML::Node& map, const std::string& path, const std::string& key,
                       double& out, Problems& problems,
                       const std::function<std::string(double)>& check = nullptr) {
  const YAML::Node node = map[key];
  if (!node.IsDefined()) return false;
  double value = 0.0;
  try {
    value = AsDecimal(node);
  } catch (const YAML::Exception&) {
    problems.Add(node, Join(path, key), "expected a number, got '" + YAML::Dump(node) + "'");
    return false;
  }
  if (!std::isfinite(value)) {
    problems.Add(node, Join(path, key), "must be finite, got " + YAML::Dump(node));
    return false;
  }
  if (check) {
    const std::string problem = check(value);
    if (!problem.empty()) {
      problems.Add(node, Join(path, key), problem + ", got " + YAML::Dump(node));
      return false;
    }
  }
  out = value;
  return true;
}

// Reads map[key] as an integer in [min, max] into `out` when present; returns whether it did.
inline bool ReadInteger(const YAML::Node& map, const std::string& path, const std::string& key,
                        long long min, long long max, long long& out, Problems& problems) {
  const YAML::Node node = map[key];
  if (!node.IsDefined()) return false;
  long long value = 0;
  try {
    value = AsInteger(node);
  } catch (const YAML::Exception&) {
    problems.Add(node, Join(path, key), "expected an integer, got '" + YAML::Dump(node) + "'");
    return false;
  }
  if (value < min || value > max) {
    const std::string range =
        value < min ? "must be >= " + std::to_string(min) : "must be <= " + std::to_string(max);
    problems.Add(node, Join(path, key), range + ", got " + YAML::Dump(node));
    return false;
  }
  out = value;
  return true;
}

// Reads map[key] as an int id (any int) into `out` when present; returns whether it did.
inline bool ReadId(const YAML::Node& map, const std::string& path, const std::string& key, int& out,
                   Problems& problems) {
  long long value = 0;
  if (!ReadInteger(map, path, key, INT_MIN, INT_MAX, value, problems)) return false;
  out = static_cast<int>(value);
  return true;
}

// Reads map[key] as one of `choices` when present; returns it, or nothing.
inline std::optional<std::string> ReadChoice(const YAML::Node& map, const std::string& path,
                                             const std::string& key,
                                             const std::vector<std::string>& choices,
                                             Problems& problems) {
  const YAML::Node node = map[key];
  if (!node.IsDefined()) return std::nullopt;
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + c;
  if (node.IsScalar()) {
    const std::string value = node.Scalar();
    if (std::find(choices.begin(), choices.end(), value) != choices.end()) return value;
  }
  problems.Add(node, Join(path, key),
               "expected one of " + list + ", got '" + YAML::Dump(node) + "'");
  return std::nullopt;
}

inline std::string Positive(double v) { return v > 0.0 ? "" : "must be > 0"; }
// A range check for ReadNumber: "must be in [lo, hi] unit".
inline std::function<std::string(double)> Within(double lo, double hi, const std::string& unit) {
  return [lo, hi, unit](double v) {
    return v >= lo && v <= hi ? std::string()
                              : "must be in [" + Format(lo) + ", " + Format(hi) + "]" +
                                    (unit.empty() ? "" : " " + unit);
  };
}
inline std::string NonNegative(double v) { return v >= 0.0 ? "" : "must be >= 0"; }
// A range check for ReadNumber: "must be in (0, hi] unit".
inline std::function<std::string(double)> AboveZeroAtMost(double hi, const std::string& unit) {
  return [hi, unit](double v) {
    return v > 0.0 && v <= hi
               ? std::string()
               : "must be in (0, " + Format(hi) + "]" + (unit.empty() ? "" : " " + unit);
  };
}

// Reads a list of `n` finite numbers; `what` describes it ("[x, y] in metres").
inline std::optional<std::vector<double>> ReadTuple(const YAML::Node& node, const std::string& path,
                                                    size_t n, const std::string& what,
                                                    Problems& problems) {
  std::vector<double> values;
  try {
    if (!node.IsSequence() || node.size() != n) throw YAML::Exception(node.Mark(), "");
    for (size_t i = 0; i < n; ++i) values.push_back(AsDecimal(node[i]));
  } catch (const YAML::Exception&) {
    problems.Add(node, path, "expected " + what + ", got " + YAML::Dump(node));
    return std::nullopt;
  }
  for (double v : values) {
    if (!std::isfinite(v)) {
      problems.Add(node, path, "must be finite, got " + YAML::Dump(node));
      return std::nullopt;
    }
  }
  return values;
}

// Reads [x, y]; each |value| at most `max_abs` (kMaxCoordinate m for a point).
inline std::optional<Vector2> ReadPoint(const YAML::Node& node, const std::string& path,
                                        Problems& problems,
                                        const std::string& what = "[x, y] in metres",
                                        double max_abs = kMaxCoordinate) {
  const auto values = ReadTuple(node, path, 2, what, problems);
  if (!values) return std::nullopt;
  if (std::abs((*values)[0]) > max_abs || std::abs((*values)[1]) > max_abs) {
    problems.Add(node, path,
                 "each value must be within +-" + Format(max_abs) + ", got " + YAML::Dump(node));
    return std::nullopt;
  }
  return Vector2((*values)[0], (*values)[1]);
}

}  // namespace vantage::detail
