#pragma once

/// @file
/// Scenario files (YAML, documented in docs/scenario.md): the region S with its obstacles, the
/// camera intrinsics and the operation parameters of the paper. Parsing is strict: unknown keys,
/// wrong types and out-of-range values are all reported, each with the file, line and key.

#include <optional>
#include <string>

#include "vantage/src/camera.h"
#include "vantage/src/evaluation.h"
#include "vantage/src/geometry.h"

namespace vantage {

/// The operation parameters of the paper (section IV.B).
struct ScenarioParameters {
  EvaluationParams evaluation;  ///< d_opt, sigma, view_angle (the fov comes from the camera)
  double threshold = 0.5;       ///< evaluation below which more cameras are scheduled, in [0, 1]
};

/// A parsed, validated scenario. Plain value.
struct Scenario {
  std::string source;                      ///< file path (or name) it was read from
  Region region;                           ///< boundary and obstacles, validated
  std::optional<CameraIntrinsics> camera;  ///< the cameras' intrinsics, when given
  ScenarioParameters parameters;           ///< defaults where the file is silent
};

/// Parses YAML text. `source` names it in messages ("file.yaml:12: ...").
/// @throws InputError listing every problem found, one per line, each as
/// "<source>:<line>: <key path>: <problem>".
Scenario ParseScenario(const std::string& yaml_text, const std::string& source);

/// Reads and parses a scenario file.
/// @throws InputError when the file cannot be read, or as ParseScenario.
Scenario LoadScenario(const std::string& path);

}  // namespace vantage
