// The vantage command-line tool. Exit codes (README): 0 success, 2 bad input or no usable input
// (flags, files, values), 1 an internal fault, 130 / 143 after SIGINT / SIGTERM (what was done
// so far written).

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>

#include "cli_util.h"
#include "eval_facing_command.h"
#include "footage_command.h"
#include "placement_command.h"
#include "render_command.h"
#include "schedule_command.h"
#include "simulate_command.h"
#include "team_command.h"
#include "vantage/core/error.h"

int main(int argc, char** argv) {
  // Every command is single-threaded by design (one camera's pipeline per step; batch runs use
  // their own threads): OpenCV's worker pool would only compete with them for the cores.
  cv::setNumThreads(0);
  // FFmpeg's own log lines ("[mov,mp4,... @ 0x55...] moov atom not found") are not for a user's
  // terminal: vantage says what failed in its own words. A user's setting is kept.
  setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", /*overwrite=*/0);
  // Likewise OpenCV's warnings from its capture backends ("GStreamer warning: cannot find appsink
  // in manual pipeline"): the input that failed is named in one line.
  if (std::getenv("OPENCV_LOG_LEVEL") == nullptr) {
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  }
  vantage::cli::FilterLibraryNoise();
  CLI::App app{"vantage: cameras on mobile robots that keep frontal views of moving targets"};
  app.name("vantage");
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("vantage ") + VANTAGE_VERSION);
  vantage::cli::AddPlacementCommand(app);
  vantage::cli::AddScheduleCommand(app);
  vantage::cli::AddRenderCommand(app);
  vantage::cli::AddFootageCommand(app);
  vantage::cli::AddEvalFacingCommand(app);
  vantage::cli::AddSimulateCommand(app);
  vantage::cli::AddTeamCommands(app);

  std::vector<std::string> value_flags;
  for (const char* const* f = vantage::cli::kPlacementValueFlags; *f; ++f)
    value_flags.push_back(*f);
  // eval-facing's lists may start with a negative angle or value.
  for (const char* f : {"--angles", "--noise", "--distances"}) value_flags.push_back(f);
  std::vector<std::string> args = vantage::cli::JoinNegativeValues(argc, argv, value_flags);
  // CLI11 parses a vector in reverse order, without the program name.
  std::vector<std::string> reversed(args.rbegin(), args.rend() - 1);
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "vantage: error: %s (see vantage --help)\n", e.what());
    return 2;
  } catch (const vantage::InputError& e) {
    std::fprintf(stderr, "vantage: error: %s\n", e.what());
    // The failed C++ condition is for developers, not on a user's terminal.
    const char* debug = std::getenv("VANTAGE_DEBUG");
    if (debug != nullptr && std::string(debug) == "1" && !e.detail().empty()) {
      std::fprintf(stderr, "vantage: debug: %s\n", e.detail().c_str());
    }
    return 2;
  } catch (const vantage::cli::Interrupted& e) {
    std::fprintf(stderr, "vantage: %s\n", e.what());
    return 128 + e.signal();
  } catch (const vantage::cli::TeamFailure& e) {
    std::fprintf(stderr, "vantage: %s\n", e.what());
    return 1;
  } catch (const vantage::InvariantError& e) {
    std::fprintf(stderr, "vantage: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vantage: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
