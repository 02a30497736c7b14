#include "schedule_command.h"

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "vantage/io/schedule_io.h"
#include "vantage/schedule/scheduler.h"

namespace vantage::cli {
namespace {

// The state's warnings come first, then the scheduler's; all go to stderr and into the output.
void Run(const std::string& path) {
  const ScheduleState state = LoadScheduleState(path);
  const ScheduleResult result =
      Schedule(state.robots, state.targets, state.region, state.config, state.memory);
  std::vector<std::string> warnings = state.warnings;
  warnings.insert(warnings.end(), result.decision.warnings.begin(), result.decision.warnings.end());
  for (const std::string& w : warnings) std::fprintf(stderr, "vantage: warning: %s\n", w.c_str());
  std::cout << ScheduleResultToJson(result, state.config.policy, warnings) << std::endl;
}

}  // namespace

void AddScheduleCommand(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "schedule",
      "One step of the camera scheduler (paper, section IV.B): how many cameras observe which "
      "targets, which robot goes where, which robots are released. Reads a JSON state, prints "
      "one JSON object (docs/schedule.md).");
  cmd->add_option("STATE", *path, "The state as JSON (docs/schedule.md), or - for stdin")
      ->required();
  cmd->callback([path] { Run(*path); });
}

}  // namespace vantage::cli
