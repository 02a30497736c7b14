#pragma once

/// @file
/// Scenario files (YAML, documented in docs/scenario.md) into the model's `Scenario`. Parsing is
/// strict: unknown keys, wrong types and out-of-range values are all reported, each with the
/// file, line and key.

#include <string>

#include "vantage/model/scenario.h"

namespace vantage {

/// Parses YAML text. `source` names it in messages ("file.yaml:12: ...").
/// @throws InputError listing every problem found, one per line, each as
/// "<source>:<line>: <key path>: <problem>".
Scenario ParseScenario(const std::string& yaml_text, const std::string& source);

/// Reads and parses a scenario file.
/// @throws InputError when the file cannot be read, or as ParseScenario.
Scenario LoadScenario(const std::string& path);

}  // namespace vantage
