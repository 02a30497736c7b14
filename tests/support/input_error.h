#pragma once

// The message of the vantage::InputError a call throws, for tests of error messages.

#include <string>

#include <gtest/gtest.h>

#include "vantage/core/error.h"

namespace vantage::test {

/// Returns the InputError message `f` throws, or fails the test (and returns "").
template <typename F>
std::string InputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

}  // namespace vantage::test
