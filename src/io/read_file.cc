#include "read_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/core/limits.h"

namespace vantage::detail {

std::string ReadInputFile(const std::string& path, const std::string& kind) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  VANTAGE_THROW_UNLESS(fs::exists(status), kind << " file '" << path << "' does not exist");
  VANTAGE_THROW_UNLESS(!fs::is_directory(status),
                       kind << " file '" << path << "' is a folder, not a file");
  if (fs::is_regular_file(status)) {
    const auto size = fs::file_size(path, ec);
    VANTAGE_THROW_UNLESS(ec || size <= static_cast<std::uintmax_t>(kMaxInputFileBytes),
                         kind << " file '" << path << "' is " << size << " bytes, more than "
                              << kMaxInputFileBytes << " (docs/limits.md)");
  }
  std::ifstream file(path, std::ios::binary);
  VANTAGE_THROW_UNLESS(file.good(),
                       kind << " file '" << path << "' cannot be read: " << std::strerror(errno));
  std::ostringstream text;
  text << file.rdbuf();
  VANTAGE_THROW_UNLESS(!file.bad(), kind << " file '" << path << "' cannot be read");
  return text.str();
}

}  // namespace vantage::detail
