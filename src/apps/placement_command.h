#pragma once

// `vantage placement`: eq. (4) of the paper from the command line.

#include <CLI/CLI.hpp>

namespace vantage::cli {

/// Registers the `placement` subcommand on `app`; its callback runs the command.
void AddPlacementCommand(CLI::App& app);

/// The flags of `placement` that take values (for JoinNegativeValues).
extern const char* const kPlacementValueFlags[];

}  // namespace vantage::cli
