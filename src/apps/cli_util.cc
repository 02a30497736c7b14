#include "cli_util.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <system_error>

#include "vantage/core/error.h"

namespace vantage::cli {

namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void OnInterrupt(int signal) {
  if (g_signal != 0) _exit(128 + signal);  // the second: at once (async-signal-safe)
  g_signal = signal;
}

}  // namespace

void InstallInterruptHandlers() {
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  // Writes and reads in progress go on (no EINTR): the command stops at its next step.
  action.sa_flags = SA_RESTART;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int InterruptSignal() { return g_signal; }

std::string DataDir() {
  std::error_code error;
  // The real path: a symbolic link to the binary (say /usr/local/bin/vantage -> /opt/...) still
  // finds the data of the prefix the binary belongs to.
  const std::filesystem::path exe = std::filesystem::canonical("/proc/self/exe", error);
  VANTAGE_THROW_UNLESS(!error, "the bundled data cannot be found: /proc/self/exe cannot be read ("
                                   << error.message() << ")");
  const std::filesystem::path dir = exe.parent_path().parent_path() / "share" / "vantage";
  VANTAGE_THROW_UNLESS(std::filesystem::is_directory(dir, error),
                       "the bundled data folder "
                           << dir.string() << " is missing (../share/vantage from the binary "
                           << exe.string() << ")");
  return dir.string();
}

std::vector<std::string> JoinNegativeValues(int argc, char** argv,
                                            const std::vector<std::string>& value_flags) {
  std::vector<std::string> out;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    bool joined = false;
    if (i + 1 < argc) {
      const std::string next = argv[i + 1];
      const bool negative = next.size() > 1 && next[0] == '-' &&
                            (std::isdigit(static_cast<unsigned char>(next[1])) || next[1] == '.');
      for (const std::string& flag : value_flags) {
        if (arg == flag && negative) {
          out.push_back(arg + "=" + next);
          ++i;
          joined = true;
          break;
        }
      }
    }
    if (!joined) out.push_back(arg);
  }
  return out;
}

CLI::Validator DecimalNumber(bool integer) {
  return CLI::Validator(
      [integer](std::string& value) {
        return IsDecimalNumber(value, integer)
                   ? std::string()
                   : "'" + value + "' is not " + (integer ? "an integer" : "a decimal number");
      },
      integer ? "INT" : "NUMBER");
}

CLI::Validator Within(double lo, double hi, bool above) {
  return CLI::Validator(
      [lo, hi, above](std::string& value) {
        const double v = std::strtod(value.c_str(), nullptr);
        if ((above ? v > lo : v >= lo) && v <= hi) return std::string();
        const std::string upper = std::isinf(hi) ? "" : ", " + FormatNumber(hi) + "]";
        const std::string range =
            std::isinf(hi) ? (above ? "> " : ">= ") + FormatNumber(lo)
                           : "in " + std::string(above ? "(" : "[") + FormatNumber(lo) + upper;
        return "must be " + range + ", got " + value;
      },
      "RANGE");
}

std::vector<double> ParseNumberList(const std::string& text, size_t count,
                                    const std::string& flag) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    VANTAGE_THROW_UNLESS(IsDecimalNumber(item),
                         flag << " '" << text << "': '" << item << "' is not a decimal number");
    const double value = std::strtod(item.c_str(), nullptr);
    VANTAGE_THROW_UNLESS(std::isfinite(value),
                         flag << " '" << text << "': " << item << " is not finite");
    values.push_back(value);
  }
  VANTAGE_THROW_UNLESS(
      !text.empty() && text.back() != ',' && (count == 0 || values.size() == count),
      flag << " '" << text << "' has " << values.size() << " numbers, expected "
           << (count == 0 ? std::string("at least 1") : std::to_string(count)));
  return values;
}

}  // namespace vantage::cli
