#pragma once

/// @file
/// Numbers written once: the degree, a percentile and the formatter of every number vantage
/// writes to a CSV, JSON detail or message.

#include <string>
#include <vector>

namespace vantage {

/// One degree in radians: `angle_deg * kRadPerDeg` is in radians, `angle / kRadPerDeg` in degrees.
inline constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

/// The `p`-quantile (p in [0, 1]) of `values` with linear interpolation between order statistics
/// (NumPy's default, "linear"); NaN for an empty list.
double Percentile(std::vector<double> values, double p);

/// Whether `text` is a number written in decimal: an optional sign, digits with an optional
/// point (or a point and digits), an optional exponent (12, -0.5, .5, 3., 1e-3). Not hex, octal,
/// binary, inf or nan, which strtod, yaml-cpp and CLI11 also take: in an input file or a flag
/// those are typing mistakes. Integers: `integer` true allows no point and no exponent.
bool IsDecimalNumber(const std::string& text, bool integer = false);

/// Formats a double with `digits` significant digits ("%.*g"), "nan" for NaN.
std::string FormatNumber(double value, int digits = 6);

}  // namespace vantage
