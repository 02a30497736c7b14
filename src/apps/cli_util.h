#pragma once

// Helpers shared by the vantage subcommands: argument pre-processing and flag checks.

#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace vantage::cli {

/// Rewrites "--flag -1,2,0" as "--flag=-1,2,0" for the value-taking flags listed, so that values
/// starting with a minus sign are not taken for options.
std::vector<std::string> JoinNegativeValues(int argc, char** argv,
                                            const std::vector<std::string>& value_flags);

/// Parses "a,b,c" into exactly `count` finite numbers.
/// @throws InputError naming `flag` and the text when it does not parse.
std::vector<double> ParseNumberList(const std::string& text, size_t count, const std::string& flag);

/// Writes `text` to `path` through a temporary file in the same folder and a rename, so an
/// interrupted run leaves either the old file or the whole new one.
/// @throws InputError naming the path when it cannot be written.
void WriteFileAtomically(const std::string& path, const std::string& text);

/// cv::imwrite through a temporary file and a rename (PNG by the path's extension).
/// @throws InputError naming the path when it cannot be written.
void WriteImageAtomically(const std::string& path, const cv::Mat& image);

/// Creates `dir` (and its parents) when missing.
/// @throws InputError naming `flag` and the path when it cannot be made or is not a folder.
void MakeOutputDir(const std::string& dir, const std::string& flag);

/// A CSV file written row by row, each row flushed as it is written, so an interrupted run
/// keeps every finished row. Movable, not copyable; closes on destruction.
class CsvWriter {
 public:
  /// Opens (truncates) `path` and writes the header line.
  /// @throws InputError naming the path when it cannot be opened.
  CsvWriter(const std::string& path, const std::string& header);
  ~CsvWriter();
  CsvWriter(CsvWriter&& other) noexcept;
  CsvWriter& operator=(CsvWriter&& other) noexcept;
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// Writes one line (without its newline) and flushes it.
  /// @throws InputError naming the path when the write fails (disk full).
  void Row(const std::string& line);

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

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

/// Formats a double with `digits` significant digits ("%.*g"), "nan" for NaN.
std::string FormatNumber(double value, int digits = 6);

}  // namespace vantage::cli
