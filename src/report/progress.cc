#include "vantage/report/progress.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace vantage {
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

}  // namespace vantage
