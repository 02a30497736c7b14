#pragma once

// `vantage node` (one process of a team over DDS) and `vantage team` (the whole team as
// processes on this machine, supervised).

#include <CLI/CLI.hpp>

namespace vantage::cli {

/// Registers the `node` and `team` subcommands on `app`.
void AddTeamCommands(CLI::App& app);

}  // namespace vantage::cli
