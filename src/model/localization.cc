#include "vantage/model/localization.h"

#include <cmath>

#include "vantage/core/error.h"

namespace vantage {

double PingSlot(const RangingConfig& config) {
  return config.max_range / config.speed_of_sound + config.slot_margin;
}

double PingScheduleDuration(int beacons, const RangingConfig& config) {
  return static_cast<double>(beacons) * config.pings * PingSlot(config);
}

void ValidateOdometryNoise(const OdometryNoise& n) {
  VANTAGE_THROW_UNLESS(std::isfinite(n.translation_sigma) && n.translation_sigma >= 0.0,
                       "translation_sigma is " << n.translation_sigma << " m/sqrt(m) (>= 0)");
  VANTAGE_THROW_UNLESS(
      std::isfinite(n.heading_sigma_per_metre) && n.heading_sigma_per_metre >= 0.0,
      "heading_sigma_per_metre is " << n.heading_sigma_per_metre << " rad/sqrt(m) (>= 0)");
  VANTAGE_THROW_UNLESS(
      std::isfinite(n.heading_sigma_per_radian) && n.heading_sigma_per_radian >= 0.0,
      "heading_sigma_per_radian is " << n.heading_sigma_per_radian << " rad/sqrt(rad) (>= 0)");
  VANTAGE_THROW_UNLESS(std::isfinite(n.scale_bias) && std::abs(n.scale_bias) < 1.0,
                       "scale_bias is " << n.scale_bias << " (in (-1, 1))");
  VANTAGE_THROW_UNLESS(std::isfinite(n.heading_bias),
                       "heading_bias is " << n.heading_bias << " rad/m");
}

void ValidateRanging(const RangingConfig& c, int beacons, double period) {
  VANTAGE_THROW_UNLESS(std::isfinite(c.sigma) && c.sigma >= 0.0,
                       "sigma is " << c.sigma << " m (>= 0)");
  VANTAGE_THROW_UNLESS(c.pings >= 1, "pings is " << c.pings << " (>= 1)");
  VANTAGE_THROW_UNLESS(std::isfinite(c.max_range) && c.max_range > 0.0,
                       "max_range is " << c.max_range << " m (> 0)");
  VANTAGE_THROW_UNLESS(std::isfinite(c.speed_of_sound) && c.speed_of_sound > 0.0,
                       "speed_of_sound is " << c.speed_of_sound << " m/s (> 0)");
  VANTAGE_THROW_UNLESS(std::isfinite(c.slot_margin) && c.slot_margin >= 0.0,
                       "slot_margin is " << c.slot_margin << " s (>= 0)");
  const double duration = PingScheduleDuration(beacons, c);
  VANTAGE_THROW_UNLESS(duration <= period, "the ping schedule ("
                                               << beacons << " beacons x " << c.pings << " pings x "
                                               << PingSlot(c) << " s slots = " << duration
                                               << " s) is longer than the period, " << period
                                               << " s");
}

}  // namespace vantage
