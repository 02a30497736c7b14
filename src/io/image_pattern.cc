#include "vantage/io/image_pattern.h"

#include <cctype>

#include "vantage/core/error.h"

namespace vantage::io {

bool IsImagePattern(const std::string& text) {
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '%') continue;
    if (i + 1 < text.size() && text[i + 1] == '%') {
      ++i;
      continue;
    }
    return true;
  }
  return false;
}

ImagePattern ParseImagePattern(const std::string& text, const std::string& what) {
  ImagePattern pattern;
  std::string* out = &pattern.prefix;
  int conversions = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '%') {
      *out += text[i];
      continue;
    }
    if (i + 1 < text.size() && text[i + 1] == '%') {
      *out += '%';
      ++i;
      continue;
    }
    // %d, %Nd or %0Nd: at most one zero flag, then at most one width digit.
    size_t j = i + 1;
    bool zero = false;
    if (j < text.size() && text[j] == '0') {
      zero = true;
      ++j;
    }
    int width = 0;
    if (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j])) && text[j] != '0') {
      width = text[j] - '0';
      ++j;
    }
    const bool integer = j < text.size() && text[j] == 'd' && (!zero || width > 0);
    if (!integer) {
      // Name the conversion as written: up to its letter (%5.2f), or to where it broke off.
      size_t end = j;
      while (end < text.size() && end < i + 12 &&
             !std::isalpha(static_cast<unsigned char>(text[end])))
        ++end;
      if (end >= text.size() || !std::isalpha(static_cast<unsigned char>(text[end]))) end = j;
      // Length modifiers (%ld, %hhd, %zu) belong to the conversion.
      while (end + 1 < text.size() && std::string("hlLqjzt").find(text[end]) != std::string::npos)
        ++end;
      const std::string conversion = text.substr(i, end - i + 1);
      VANTAGE_THROW(what << " '" << text << "': '" << conversion
                         << "' is not a frame index; an image pattern takes one %d, %Nd or %0Nd "
                            "(N 1-9), and %% for a percent sign");
    }
    ++conversions;
    VANTAGE_THROW_UNLESS(
        conversions == 1,
        what << " '" << text << "' has more than one frame index; an image pattern takes one");
    pattern.width = width;
    pattern.zero_pad = zero;
    out = &pattern.suffix;
    i = j;
  }
  VANTAGE_THROW_UNLESS(conversions == 1,
                       what << " '" << text << "' has no frame index (%d, %Nd or %0Nd)");
  return pattern;
}

std::string FormatImagePattern(const ImagePattern& pattern, long index) {
  VANTAGE_DEMAND(index >= 0);
  std::string digits = std::to_string(index);
  if (static_cast<int>(digits.size()) < pattern.width) {
    digits.insert(0, pattern.width - digits.size(), pattern.zero_pad ? '0' : ' ');
  }
  return pattern.prefix + digits + pattern.suffix;
}

}  // namespace vantage::io
