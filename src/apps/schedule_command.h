#pragma once

// `vantage schedule`: one step of the camera scheduler (paper, section IV.B) on a JSON state
// (docs/schedule.md).

#include <CLI/CLI.hpp>

namespace vantage::cli {

/// Registers the `schedule` subcommand on `app`; its callback runs the command.
void AddScheduleCommand(CLI::App& app);

}  // namespace vantage::cli
