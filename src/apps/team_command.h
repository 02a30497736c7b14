#pragma once

// `vantage node` (one process of a team over DDS) and `vantage team` (the whole team as
// processes on this machine, supervised).

#include <stdexcept>

#include <CLI/CLI.hpp>

namespace vantage::cli {

/// A process of the team failed (the world or the leader died, or a peer stopped answering):
/// not bad input, exit 1 with this one line.
struct TeamFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Registers the `node` and `team` subcommands on `app`.
void AddTeamCommands(CLI::App& app);

}  // namespace vantage::cli
