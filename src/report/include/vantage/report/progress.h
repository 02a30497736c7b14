#pragma once

/// @file
/// A progress bar for long runs, on terminals only.

#include <string>

namespace vantage {

/// A one-line progress report on stderr, redrawn in place, only when stderr is a terminal
/// (quiet otherwise, so logs and pipes stay clean).
class Progress {
 public:
  /// `what` prefixes the line; `total` is the number of steps (> 0); `enabled` false keeps it
  /// quiet even on a terminal (e.g. parallel batch runs).
  Progress(std::string what, long total, bool enabled = true);
  /// Reports `done` steps of the total and an optional note; redraws at most 10 times a second.
  void Update(long done, const std::string& note = "");
  /// Ends the line (when one was drawn).
  void Finish();
  ~Progress();

 private:
  std::string what_;
  long total_;
  bool terminal_;
  bool drawn_ = false;
  double last_draw_ = -1.0;
};

}  // namespace vantage
