#include "vantage/io/output_files.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "vantage/core/error.h"

namespace vantage {
namespace {

std::string TempPath(const std::string& path) {
  const std::filesystem::path p(path);
  // Same folder (so the rename stays on one file system), same extension (imwrite needs it).
  return (p.parent_path() /
          ("." + p.stem().string() + ".tmp" + std::to_string(::getpid()) + p.extension().string()))
      .string();
}

void RenameInto(const std::string& temp, const std::string& path) {
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    std::remove(temp.c_str());
    VANTAGE_THROW("cannot write '" << path << "': " << std::strerror(error));
  }
}
}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string temp = TempPath(path);
  std::FILE* file = std::fopen(temp.c_str(), "wb");
  VANTAGE_THROW_UNLESS(file != nullptr, "cannot write '" << path << "': " << std::strerror(errno));
  const bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed) {
    std::remove(temp.c_str());
    VANTAGE_THROW("cannot write '" << path << "' (disk full?)");
  }
  RenameInto(temp, path);
}

void CheckImagePath(const std::string& path) {
  const std::string extension = std::filesystem::path(path).extension().string();
  VANTAGE_THROW_UNLESS(!extension.empty() && cv::haveImageWriter(path),
                       "cannot write '" << path << "': '" << extension
                                        << "' is not an image format (use .png or .jpg)");
}

void WriteImageAtomically(const std::string& path, const cv::Mat& image) {
  CheckImagePath(path);
  const std::string temp = TempPath(path);
  bool written = false;
  try {
    written = cv::imwrite(temp, image);
  } catch (const cv::Exception&) {  // OpenCV's text names its own source lines, not the problem
    written = false;
  }
  if (!written) std::remove(temp.c_str());
  VANTAGE_THROW_UNLESS(written, "cannot write '" << path << "'");
  RenameInto(temp, path);
}

void MakeOutputDir(const std::string& dir, const std::string& flag) {
  VANTAGE_THROW_UNLESS(!dir.empty(), flag << " is empty");
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  VANTAGE_THROW_UNLESS(std::filesystem::is_directory(dir),
                       flag << " '" << dir << "' is not a folder that can be made"
                            << (error ? ": " + error.message() : std::string()));
}

OutputFolder::OutputFolder(const std::string& dir, const std::string& flag,
                           std::vector<std::string> owned)
    : dir_(dir), owned_(std::move(owned)) {
  MakeOutputDir(dir, flag);
  staging_ = (std::filesystem::path(dir) / (".partial-" + std::to_string(::getpid()))).string();
  std::error_code ignored;
  std::filesystem::remove_all(staging_, ignored);  // a crashed run of an earlier process, same pid
  MakeOutputDir(staging_, flag);
}

OutputFolder::~OutputFolder() {
  try {
    Publish();
  } catch (const std::exception&) {
    // Already unwinding or ending: the staged files stay in the staging folder.
  }
}

std::string OutputFolder::Path(const std::string& name) const {
  return (std::filesystem::path(staging_) / name).string();
}

void OutputFolder::Publish() {
  if (published_) return;
  published_ = true;
  namespace fs = std::filesystem;
  std::error_code error;
  std::vector<fs::path> staged;
  for (fs::directory_iterator it(staging_, error), end; !error && it != end; it.increment(error))
    staged.push_back(it->path());
  VANTAGE_THROW_UNLESS(!error, "cannot read '" << staging_ << "': " << error.message());
  // A run that wrote nothing (it failed on its input) leaves an earlier run's files alone.
  if (!staged.empty()) {
    for (const std::string& name : owned_) {
      fs::remove_all(fs::path(dir_) / name, error);
      VANTAGE_THROW_UNLESS(!error, "cannot remove '" << (fs::path(dir_) / name).string()
                                                     << "' of an earlier run: " << error.message());
    }
  }
  for (const fs::path& from : staged) {
    const fs::path to = fs::path(dir_) / from.filename();
    fs::remove_all(to, error);  // one this run writes but did not list as owned
    fs::rename(from, to, error);
    VANTAGE_THROW_UNLESS(!error, "cannot move '" << from.string() << "' to '" << to.string()
                                                 << "': " << error.message());
  }
  fs::remove(staging_, error);
}

CsvWriter::CsvWriter(const std::string& path, const std::string& header) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  VANTAGE_THROW_UNLESS(file_ != nullptr, "cannot write '" << path << "': " << std::strerror(errno));
  Row(header);
}

CsvWriter::~CsvWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

CsvWriter::CsvWriter(CsvWriter&& other) noexcept
    : path_(std::move(other.path_)), file_(other.file_) {
  other.file_ = nullptr;
}

CsvWriter& CsvWriter::operator=(CsvWriter&& other) noexcept {
  if (this != &other) {
    if (file_ != nullptr) std::fclose(file_);
    path_ = std::move(other.path_);
    file_ = other.file_;
    other.file_ = nullptr;
  }
  return *this;
}

void CsvWriter::Row(const std::string& line) {
  VANTAGE_THROW_UNLESS(file_ != nullptr, "CSV '" << path_ << "' is closed");
  const bool ok = std::fputs(line.c_str(), file_) >= 0 && std::fputc('\n', file_) != EOF &&
                  std::fflush(file_) == 0;
  VANTAGE_THROW_UNLESS(ok, "cannot write '" << path_ << "' (disk full?)");
}

}  // namespace vantage
