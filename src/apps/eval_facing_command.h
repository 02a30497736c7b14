#pragma once

// `vantage eval-facing`: the vision pipeline's accuracy benchmark on rendered images.

#include <CLI/CLI.hpp>

namespace vantage::cli {

/// Registers the `eval-facing` subcommand on `app`; its callback runs the command.
void AddEvalFacingCommand(CLI::App& app);

}  // namespace vantage::cli
