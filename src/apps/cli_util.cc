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

#include <opencv2/imgcodecs.hpp>

#include "vantage/src/error.h"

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
    VANTAGE_THROW_UNLESS(false, "cannot write '" << path << "': " << std::strerror(error));
  }
}

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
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
    VANTAGE_THROW_UNLESS(false, "cannot write '" << path << "' (disk full?)");
  }
  RenameInto(temp, path);
}

void WriteImageAtomically(const std::string& path, const cv::Mat& image) {
  const std::string temp = TempPath(path);
  bool written = false;
  try {
    written = cv::imwrite(temp, image);
  } catch (const cv::Exception& e) {
    std::remove(temp.c_str());
    VANTAGE_THROW_UNLESS(false, "cannot write '" << path << "': " << e.what());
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

std::string FormatNumber(double value, int digits) {
  if (std::isnan(value)) return "nan";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*g", digits, value);
  return buffer;
}

}  // namespace vantage::cli
