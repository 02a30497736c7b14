#pragma once

/// @file
/// Image sequence patterns, as `vantage footage` reads them (`img_%04d.png`): a path with exactly
/// one integer conversion for the frame index (`%d`, `%Nd` or `%0Nd`, N from 1 to 9) and `%%` for
/// a literal percent sign. The pattern is parsed once and formatted here, never handed to a
/// printf-family function, so no other conversion can read or write memory.

#include <string>

namespace vantage::io {

/// A parsed image pattern: prefix, the index written in at least `width` digits (padded with
/// zeros when `zero_pad`, spaces otherwise), suffix. `%%` are already single `%` in prefix and
/// suffix.
struct ImagePattern {
  std::string prefix;     ///< text before the index
  std::string suffix;     ///< text after the index
  int width = 0;          ///< minimum digits, 0..9
  bool zero_pad = false;  ///< pad with '0' instead of ' '
};

/// Whether `text` is meant as a pattern: it has a '%' that is not part of a `%%`.
bool IsImagePattern(const std::string& text);

/// Parses `text` (which IsImagePattern).
/// @throws InputError naming `what` (the flag or argument, e.g. "INPUT") and the pattern: a
/// conversion that is not an integer one (`%s`, `%n`, `%x`, `%5.2f`, a '%' at the end), more than
/// one conversion, or none.
ImagePattern ParseImagePattern(const std::string& text, const std::string& what);

/// The path of frame `index` (>= 0).
std::string FormatImagePattern(const ImagePattern& pattern, long index);

}  // namespace vantage::io
