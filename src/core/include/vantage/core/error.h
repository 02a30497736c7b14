#pragma once

/// @file
/// The two kinds of failure in vantage, and the macros that raise them.
///
/// - Bad input (a flag, a file, a parameter a caller passed): `VANTAGE_THROW_UNLESS(cond, msg)`
///   and `VANTAGE_THROW(msg)` throw `vantage::InputError`. Always on. The CLI catches it in
///   `main`, prints the message on one line and exits with code 2. The message names the value;
///   the C++ condition that failed is kept apart, in `InputError::detail()`, which the CLI shows
///   only with VANTAGE_DEBUG=1.
/// - A broken internal invariant (a bug in vantage itself): `VANTAGE_DEMAND` throws
///   `vantage::InvariantError`. Also always on; the CLI exits with code 3.

#include <sstream>
#include <stdexcept>
#include <string>

namespace vantage {

/// Raised for bad input; the message names the parameter (or file and line) and its value.
class InputError : public std::invalid_argument {
 public:
  /// `message` is what a user reads; `detail` is for developers (the failed condition and the
  /// source line), empty when there is none.
  explicit InputError(const std::string& message, std::string detail = "")
      : std::invalid_argument(message), detail_(std::move(detail)) {}

  /// The failed C++ condition and where it was checked, or empty.
  const std::string& detail() const { return detail_; }

 private:
  std::string detail_;
};

/// Raised when an internal invariant fails; the message names the condition and the source line.
class InvariantError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace vantage

/// Throws `vantage::InputError` with message `msg` unless `cond` holds; the condition goes into
/// the error's detail(). `msg` is a stream expression: `VANTAGE_THROW_UNLESS(s > 0, "sigma is " <<
/// s);`
#define VANTAGE_THROW_UNLESS(cond, msg)                                                           \
  do {                                                                                            \
    if (!(cond)) {                                                                                \
      std::ostringstream vantage_message_;                                                        \
      vantage_message_ << msg;                                                                    \
      throw ::vantage::InputError(                                                                \
          vantage_message_.str(),                                                                 \
          std::string("requires ") + #cond + " at " + __FILE__ + ":" + std::to_string(__LINE__)); \
    }                                                                                             \
  } while (false)

/// Throws `vantage::InputError` with message `msg` (a stream expression), for bad input found
/// where there is no single condition to test.
#define VANTAGE_THROW(msg)                                                                       \
  do {                                                                                           \
    std::ostringstream vantage_message_;                                                         \
    vantage_message_ << msg;                                                                     \
    throw ::vantage::InputError(vantage_message_.str(),                                          \
                                std::string("at ") + __FILE__ + ":" + std::to_string(__LINE__)); \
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
