#include "vantage/model/energy.h"

#include <cmath>

#include "vantage/core/error.h"

namespace vantage {

void Validate(const EnergyModel& m, const std::string& name) {
  VANTAGE_THROW_UNLESS(std::isfinite(m.capacity) && m.capacity > 0.0,
                       name << " capacity is " << m.capacity << " J");
  VANTAGE_THROW_UNLESS(std::isfinite(m.per_metre) && m.per_metre >= 0.0,
                       name << " per_metre is " << m.per_metre << " J/m");
  VANTAGE_THROW_UNLESS(std::isfinite(m.per_radian) && m.per_radian >= 0.0,
                       name << " per_radian is " << m.per_radian << " J/rad");
  VANTAGE_THROW_UNLESS(std::isfinite(m.idle_power) && m.idle_power >= 0.0,
                       name << " idle_power is " << m.idle_power << " W");
  VANTAGE_THROW_UNLESS(std::isfinite(m.camera_power) && m.camera_power >= 0.0,
                       name << " camera_power is " << m.camera_power << " W");
}

double EnergyDrawn(const EnergyModel& m, double distance, double pan, double dt, bool camera_on) {
  return m.per_metre * std::abs(distance) + m.per_radian * std::abs(pan) +
         (m.idle_power + (camera_on ? m.camera_power : 0.0)) * dt;
}

}  // namespace vantage
