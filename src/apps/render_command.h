#pragma once

// `vantage render`: a robot camera's rendered view, or a top-down map, at a time of a scenario.

#include <CLI/CLI.hpp>

namespace vantage::cli {

/// Registers the `render` subcommand on `app`; its callback runs the command.
void AddRenderCommand(CLI::App& app);

}  // namespace vantage::cli
