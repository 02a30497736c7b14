#include "vantage/localization/heading.h"

#include <cmath>

#include <algorithm>

namespace vantage::localization {
namespace {

// Displacements shorter than this many of their across-track standard deviations give no
// usable angle: their direction is not linear in the noise.
constexpr double kMinSignalToNoise = 5.0;
// Estimates beyond this many standard deviations are rejected.
constexpr double kGateSigmas = 4.0;

}  // namespace

HeadingErrorEstimate HeadingErrorFromFixes(const PositionFix& previous, const PositionFix& current,
                                           const Vector2& d_W_odometry, double odometry_variance) {
  HeadingErrorEstimate out;
  const Vector2 d_W_fixes = current.p_W - previous.p_W;
  const double length = d_W_fixes.norm();
  if (!(length > 0.0) || !(d_W_odometry.norm() > 0.0) || !std::isfinite(odometry_variance)) {
    return out;
  }
  // Across the track the fixes' noise turns the angle; along it, to first order, it does not.
  const Vector2 across(-d_W_fixes.y() / length, d_W_fixes.x() / length);
  const double fixes_variance = across.dot((previous.covariance + current.covariance) * across);
  const double variance_m2 = fixes_variance + std::max(0.0, odometry_variance);
  const double sigma = std::sqrt(variance_m2);
  if (length < kMinSignalToNoise * sigma || d_W_odometry.norm() < kMinSignalToNoise * sigma) {
    return out;
  }
  // The angle from the true displacement to the believed one: R(error) d_fixes = d_odometry.
  out.error = std::atan2(d_W_fixes.x() * d_W_odometry.y() - d_W_fixes.y() * d_W_odometry.x(),
                         d_W_fixes.dot(d_W_odometry));
  out.variance = variance_m2 / (length * length);
  out.usable = true;
  return out;
}

HeadingBelief CorrectHeading(double theta, double variance, const HeadingErrorEstimate& estimate) {
  HeadingBelief out{theta, variance, false};
  if (!estimate.usable) return out;
  const double total = variance + estimate.variance;
  if (!(total > 0.0) || estimate.error * estimate.error > kGateSigmas * kGateSigmas * total) {
    return out;
  }
  const double gain = variance / total;
  out.theta = WrapAngle(theta - gain * estimate.error);
  out.variance = (1.0 - gain) * variance;
  out.corrected = true;
  return out;
}

}  // namespace vantage::localization
