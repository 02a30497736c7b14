#include "cli_util.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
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

void WriteAll(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // nowhere left to report to
    data += n;
    size -= static_cast<size_t>(n);
  }
}

// The filter behind FilterLibraryNoise (stdio holds the stream's lock around it). Line-buffered
// stdio hands over each fprintf that ends a line whole (libapriltag's warnings are one call
// each); text without a newline (a progress bar's "\r") is passed on at once.
extern "C" ssize_t WriteFiltered(void* /*cookie*/, const char* data, size_t size) {
  const std::string text(data, size);
  size_t start = 0;
  for (size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1) {
    if (!IsLibraryNoise(text.substr(start, end - start)))
      WriteAll(STDERR_FILENO, data + start, end - start + 1);
  }
  WriteAll(STDERR_FILENO, data + start, size - start);
  return static_cast<ssize_t>(size);
}

}  // namespace

bool IsLibraryNoise(const std::string& line) {
  // libpng's default handlers, which OpenCV's PNG reader leaves in place; the frame is reported
  // as unreadable by vantage itself.
  if (line.rfind("libpng error: ", 0) == 0 || line.rfind("libpng warning: ", 0) == 0) return true;
  // libapriltag's debug_print: "<file>.c:<line>:<function>(): WRN: ..." (common/debug_print.h).
  const size_t c = line.find(".c:");
  if (c == std::string::npos || line.find(' ') < c) return false;
  size_t i = c + 3;
  const size_t digits = i;
  while (i < line.size() && std::isdigit(static_cast<unsigned char>(line[i]))) ++i;
  if (i == digits || i >= line.size() || line[i] != ':') return false;
  const size_t call = line.find("(): ", i);
  if (call == std::string::npos || line.find(' ', i) < call) return false;
  return line.compare(call + 4, 5, "WRN: ") == 0;
}

void FilterLibraryNoise() {
  cookie_io_functions_t io{};
  io.write = WriteFiltered;
  std::FILE* stream = fopencookie(nullptr, "w", io);
  if (stream == nullptr) return;  // keep the unfiltered stream
  std::setvbuf(stream, nullptr, _IOLBF, BUFSIZ);
  std::fflush(stderr);
  // glibc documents stdin, stdout and stderr as assignable variables.
  stderr = stream;
}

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
