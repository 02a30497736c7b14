#pragma once

// Helpers shared by the vantage subcommands: argument pre-processing and flag checks.

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "vantage/core/numbers.h"
#include "vantage/io/output_files.h"
#include "vantage/report/progress.h"

namespace vantage::cli {

/// The bundled data folder (scenarios/, bundles/, placement/, schedule/): share/vantage/ beside
/// the folder holding the running binary, i.e. <directory of the real path of /proc/self/exe>/
/// ../share/vantage, so <prefix>/bin/vantage reads <prefix>/share/vantage wherever the prefix
/// was installed or moved (and build/bin/vantage reads build/share/vantage).
/// @throws InputError naming the path looked at when that folder does not exist.
std::string DataDir();

/// Rewrites "--flag -1,2,0" as "--flag=-1,2,0" for the value-taking flags listed, so that values
/// starting with a minus sign are not taken for options.
std::vector<std::string> JoinNegativeValues(int argc, char** argv,
                                            const std::vector<std::string>& value_flags);

/// Handlers for SIGINT and SIGTERM, for a command that stops cleanly: the first signal is only
/// recorded (InterruptSignal), and the command ends its current step, writes what it has and
/// throws Interrupted; a second signal ends the process at once with 128 + the signal.
void InstallInterruptHandlers();

/// The first SIGINT or SIGTERM received since InstallInterruptHandlers, or 0.
int InterruptSignal();

/// Thrown by a command that stopped for a signal after writing everything so far; main prints
/// what() and exits with 128 + signal (130 for SIGINT, 143 for SIGTERM).
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal, const std::string& what) : std::runtime_error(what), signal_(signal) {}
  int signal() const { return signal_; }

 private:
  int signal_;
};

/// Whether `line` (without its newline) is a library's debugging chatter, not for a user's
/// terminal: libapriltag's debug_print warnings ("apriltag.c:457:homography_compute2(): WRN:
/// Matrix is singular."), which the Debian build prints for a degenerate quad it then drops, and
/// libpng's default error and warning lines ("libpng error: IEND: out of place").
bool IsLibraryNoise(const std::string& line);

/// Points the C stream `stderr` (which libraries print to) at a line filter that drops
/// IsLibraryNoise lines and passes everything else to file descriptor 2 unchanged. Writes to
/// descriptor 2 itself (sanitizer reports) and std::cerr bypass it. Call once, early in main.
void FilterLibraryNoise();

/// A CLI11 check that a numeric flag's value is written in decimal (IsDecimalNumber; `integer`:
/// digits only). CLI11 itself also reads 0x10 as 16 and 0b11 as 3.
CLI::Validator DecimalNumber(bool integer = false);

/// A CLI11 check that a number is in [lo, hi] ((lo, hi] when `above`): "must be in [1, 64], got 0".
CLI::Validator Within(double lo, double hi, bool above = false);

/// Parses "a,b,c" into exactly `count` finite decimal numbers (at least one when `count` is 0).
/// @throws InputError naming `flag` and the text when it does not parse.
std::vector<double> ParseNumberList(const std::string& text, size_t count, const std::string& flag);

}  // namespace vantage::cli
