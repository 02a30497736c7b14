#pragma once

// Helpers shared by the vantage subcommands: argument pre-processing and flag checks.

#include <cstdio>
#include <string>
#include <vector>

#include "vantage/core/numbers.h"
#include "vantage/io/output_files.h"

namespace vantage::cli {

/// Rewrites "--flag -1,2,0" as "--flag=-1,2,0" for the value-taking flags listed, so that values
/// starting with a minus sign are not taken for options.
std::vector<std::string> JoinNegativeValues(int argc, char** argv,
                                            const std::vector<std::string>& value_flags);

/// Parses "a,b,c" into exactly `count` finite numbers.
/// @throws InputError naming `flag` and the text when it does not parse.
std::vector<double> ParseNumberList(const std::string& text, size_t count, const std::string& flag);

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


}  // namespace vantage::cli
