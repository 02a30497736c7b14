#include "vantage/io/batch_io.h"

#include <cmath>
#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "vantage/core/error.h"
#include "yaml_reading.h"

namespace vantage {

std::vector<BatchRun> LoadBatch(const std::string& path) {
  return ParseBatch(detail::ReadInputFile(path, "--batch"), path);
}

std::vector<BatchRun> ParseBatch(const std::string& text, const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    VANTAGE_THROW(path << ":" << e.mark.line + 1 << ": YAML syntax error: " << e.msg);
  }
  VANTAGE_THROW_UNLESS(root.IsMap() && root["runs"].IsSequence() && root["runs"].size() > 0,
                       path << ": expected a mapping with a non-empty list 'runs'");
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  std::vector<BatchRun> runs;
  for (size_t i = 0; i < root["runs"].size(); ++i) {
    const YAML::Node n = root["runs"][i];
    const std::string where =
        path + ":" + std::to_string(n.Mark().line + 1) + ": runs[" + std::to_string(i) + "]";
    VANTAGE_THROW_UNLESS(n.IsMap(), where << ": expected a mapping");
    // Shared with the scenario reader: non-scalar and duplicate keys are errors too.
    detail::Problems problems(path);
    detail::CheckKeys(
        n, "runs[" + std::to_string(i) + "]",
        {"duration", "full_frames", "oracle", "policy", "preposition", "scenario", "seed", "seeds"},
        problems);
    problems.ThrowIfAny();
    BatchRun run;
    VANTAGE_THROW_UNLESS(n["scenario"].IsDefined(), where << ".scenario: missing");
    try {
      const std::filesystem::path s = n["scenario"].as<std::string>();
      run.scenario = s.is_absolute() ? s.string() : (base / s).string();
      if (n["policy"].IsDefined()) run.policy = ParsePolicy(n["policy"].as<std::string>());
      if (n["oracle"].IsDefined()) run.oracle = n["oracle"].as<bool>();
      if (n["preposition"].IsDefined()) run.preposition = n["preposition"].as<bool>();
      if (n["full_frames"].IsDefined()) run.full_frames = n["full_frames"].as<bool>();
      if (n["duration"].IsDefined()) {
        run.duration = detail::AsDecimal(n["duration"]);
        VANTAGE_THROW_UNLESS(std::isfinite(run.duration) && run.duration > 0.0,
                             "duration is " << run.duration << " s, expected > 0");
      }
      if (n["seed"].IsDefined()) {
        run.seed = detail::AsInteger(n["seed"]);
        VANTAGE_THROW_UNLESS(run.seed >= 0, "seed is " << run.seed << ", expected >= 0");
      }
      if (n["seeds"].IsDefined()) {
        for (const auto& seed : n["seeds"]) {
          BatchRun copy = run;
          copy.seed = detail::AsInteger(seed);
          VANTAGE_THROW_UNLESS(copy.seed >= 0, "seeds: " << copy.seed << " is negative");
          runs.push_back(copy);
        }
        continue;
      }
    } catch (const YAML::Exception& e) {
      VANTAGE_THROW(where << ": " << e.msg);
    } catch (const InputError& e) {
      VANTAGE_THROW(where << ": " << e.what());
    }
    runs.push_back(run);
  }
  return runs;
}

}  // namespace vantage
