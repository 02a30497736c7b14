#pragma once

/// @file
/// Output files that survive an interrupted run: whole files written through a temporary file
/// and a rename, CSV files flushed row by row, and output folders.

#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace vantage {

/// Writes `text` to `path` through a temporary file in the same folder and a rename, so an
/// interrupted run leaves either the old file or the whole new one.
/// @throws InputError naming the path when it cannot be written.
void WriteFileAtomically(const std::string& path, const std::string& text);

/// Checks that `path` names an image format OpenCV writes (by its extension), before any work
/// is done for it.
/// @throws InputError naming the path and its extension otherwise.
void CheckImagePath(const std::string& path);

/// cv::imwrite through a temporary file and a rename (PNG by the path's extension).
/// @throws InputError naming the path when it cannot be written.
void WriteImageAtomically(const std::string& path, const cv::Mat& image);

/// Creates `dir` (and its parents) when missing.
/// @throws InputError naming `flag` and the path when it cannot be made or is not a folder.
void MakeOutputDir(const std::string& dir, const std::string& flag);

/// An output folder that never holds a mix of two runs: a run writes into a hidden staging
/// folder inside it, `<dir>/.partial-<pid>/`, and Publish() first removes from `<dir>` the
/// entries this run owns (an earlier run's files or folders of those names), then moves every
/// staged entry into `<dir>` and removes the staging folder. Destruction publishes too, so a run
/// ended by an error or a signal keeps what it wrote; only a killed process leaves its staging
/// folder behind. Not copyable.
class OutputFolder {
 public:
  /// Creates `dir` (and its parents) and the staging folder. `owned`: the file and folder names
  /// this run may write, removed from `dir` at Publish() whether or not this run wrote them.
  /// @throws InputError naming `flag` and the path when a folder cannot be made.
  OutputFolder(const std::string& dir, const std::string& flag, std::vector<std::string> owned);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// Where to write `name` during the run (inside the staging folder).
  std::string Path(const std::string& name) const;
  /// The folder the files end up in.
  const std::string& dir() const { return dir_; }
  /// Moves the staged files into dir(); later calls do nothing.
  /// @throws InputError naming the path when an entry cannot be moved or removed.
  void Publish();

 private:
  std::string dir_, staging_;
  std::vector<std::string> owned_;
  bool published_ = false;
};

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
