#pragma once

// The shared body of the harnesses: the input as text, a parser call, and only InputError
// accepted as the answer to bad input.

#include <cstddef>
#include <cstdint>
#include <string>

#include "vantage/core/error.h"

namespace vantage::fuzz {

template <typename Parse>
int Run(const std::uint8_t* data, std::size_t size, Parse&& parse) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    parse(text);
  } catch (const InputError&) {
    // Bad input, reported as such: what a parser should do.
  }
  return 0;
}

}  // namespace vantage::fuzz
