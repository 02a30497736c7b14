#pragma once

/// @file
/// A tiny random generator whose whole state is one 64-bit integer (splitmix64, Steele, Lea and
/// Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014), so simulation states
/// that carry it stay plain, copyable values and runs are reproducible from a seed.

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace vantage {

/// splitmix64's output function: a bijection of 64-bit integers that mixes every bit.
inline std::uint64_t Mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// A uniform number in [0, 1); advances `state`.
inline double NextUniform(std::uint64_t& state) {
  state += 0x9E3779B97F4A7C15ull;
  return static_cast<double>(Mix64(state) >> 11) * 0x1.0p-53;
}

/// A standard normal number (Box-Muller); advances `state` twice.
inline double NextGaussian(std::uint64_t& state) {
  const double u1 = std::max(NextUniform(state), 1e-300);
  const double u2 = NextUniform(state);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

}  // namespace vantage
