#include "cli_util.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "vantage/core/error.h"

namespace vantage::cli {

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

std::vector<double> ParseNumberList(const std::string& text, size_t count,
                                    const std::string& flag) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    char* end = nullptr;
    const double value = std::strtod(item.c_str(), &end);
    VANTAGE_THROW_UNLESS(!item.empty() && end != item.c_str() && *end == '\0',
                         flag << " '" << text << "': '" << item << "' is not a number");
    VANTAGE_THROW_UNLESS(std::isfinite(value),
                         flag << " '" << text << "': " << item << " is not finite");
    values.push_back(value);
  }
  VANTAGE_THROW_UNLESS(
      values.size() == count && !text.empty() && text.back() != ',',
      flag << " '" << text << "' has " << values.size() << " numbers, expected " << count);
  return values;
}

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

Progress::Progress(std::string what, long total, bool enabled)
    : what_(std::move(what)), total_(std::max(1L, total)), terminal_(enabled && ::isatty(2) == 1) {}

void Progress::Update(long done, const std::string& note) {
  if (!terminal_) return;
  const double now = Now();
  if (done < total_ && last_draw_ >= 0.0 && now - last_draw_ < 0.1) return;
  last_draw_ = now;
  constexpr int kWidth = 30;
  const double fraction = std::clamp(static_cast<double>(done) / total_, 0.0, 1.0);
  const int filled = static_cast<int>(std::lround(fraction * kWidth));
  std::fprintf(stderr, "\r%s [%s%s] %3d%% %ld/%ld %s\033[K", what_.c_str(),
               std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(),
               static_cast<int>(std::lround(100.0 * fraction)), done, total_, note.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::Finish() {
  if (drawn_) std::fputc('\n', stderr);
  drawn_ = false;
}

Progress::~Progress() { Finish(); }


}  // namespace vantage::cli
