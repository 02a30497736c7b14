#pragma once

/// @file
/// Output files that survive an interrupted run: whole files written through a temporary file
/// and a rename, CSV files flushed row by row, and output folders.

#include <cstdio>
#include <string>

#include <opencv2/core.hpp>

namespace vantage {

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

}  // namespace vantage
