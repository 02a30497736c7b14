#pragma once

// `vantage footage`: the vision pipeline over recorded camera footage (a video or images).

#include <CLI/CLI.hpp>

namespace vantage::cli {

/// Registers the `footage` subcommand on `app`; its callback runs the command.
void AddFootageCommand(CLI::App& app);

}  // namespace vantage::cli
