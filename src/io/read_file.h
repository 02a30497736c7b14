#pragma once

// Reading a whole input file, shared by io's formats. Internal to io.

#include <string>

namespace vantage::detail {

// The whole of the file at `path`, a `kind` file ("scenario", "camera", ...), read as bytes.
// @throws InputError naming the path: it does not exist, is a folder, is larger than
// kMaxInputFileBytes (docs/limits.md) or cannot be read.
std::string ReadInputFile(const std::string& path, const std::string& kind);

}  // namespace vantage::detail
