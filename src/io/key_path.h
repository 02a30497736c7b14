#pragma once

// Key paths in messages ("robots[1].pose.x"), shared by io's YAML and JSON readers so every file
// format names a value the same way. Internal to io.

#include <cstddef>
#include <string>

namespace vantage::detail {

// `path.key`, or `key` at the document's root.
inline std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// `path[i]`.
inline std::string Index(const std::string& path, size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

}  // namespace vantage::detail
