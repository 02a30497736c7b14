#pragma once

// `vantage simulate`: the closed loop (render -> vision -> scheduler -> servo -> world) on a
// scenario, or a batch of runs.

#include <CLI/CLI.hpp>

namespace vantage::cli {

/// Registers the `simulate` subcommand on `app`; its callback runs the command.
void AddSimulateCommand(CLI::App& app);

}  // namespace vantage::cli
