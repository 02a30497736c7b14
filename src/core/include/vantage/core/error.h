#pragma once

/// @file
/// The two kinds of failure in vantage, and the macros that raise them.
///
/// - Bad input (a flag, a file, a parameter a caller passed): `VANTAGE_THROW_UNLESS` throws
///   `vantage::InputError`. Always on. The CLI catches it in `main`, prints the message on one
///   line and exits with code 2.
/// - A broken internal invariant (a bug in vantage itself): `VANTAGE_DEMAND` throws
///   `vantage::InvariantError`. Also always on; the CLI exits with code 3.

#include <sstream>
#include <stdexcept>
#include <string>

namespace vantage {

/// Raised for bad input; the message names the parameter (or file and line) and its value.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Raised when an internal invariant fails; the message names the condition and the source line.
class InvariantError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace vantage

/// Throws `vantage::InputError` with message `<msg> (requires <cond>)` unless `cond` holds.
/// `msg` is a stream expression: `VANTAGE_THROW_UNLESS(s > 0, "sigma is " << s);`
#define VANTAGE_THROW_UNLESS(cond, msg)                         \
  do {                                                          \
    if (!(cond)) {                                              \
      std::ostringstream vantage_message_;                      \
      vantage_message_ << msg << " (requires " << #cond << ")"; \
      throw ::vantage::InputError(vantage_message_.str());      \
    }                                                           \
  } while (false)

/// Throws `vantage::InvariantError` naming the condition and the source line unless `cond` holds.
#define VANTAGE_DEMAND(cond)                                                                 \
  do {                                                                                       \
    if (!(cond)) {                                                                           \
      std::ostringstream vantage_message_;                                                   \
      vantage_message_ << "internal error: invariant " << #cond << " failed at " << __FILE__ \
                       << ":" << __LINE__;                                                   \
      throw ::vantage::InvariantError(vantage_message_.str());                               \
    }                                                                                        \
  } while (false)
