#pragma once

/// @file
/// The battery and energy model of a camera robot. Moving is the dominant cost, as the
/// paper stresses (section IV); panning, idling and the camera cost less.

#include <string>

namespace vantage {

/// Energy drawn by one robot. Plain value; the defaults are of a small indoor robot.
struct EnergyModel {
  double capacity = 2000.0;   ///< full battery (J). > 0.
  double per_metre = 20.0;    ///< drawn per metre the base moves (J/m). >= 0.
  double per_radian = 0.5;    ///< drawn per radian the pan head turns (J/rad). >= 0.
  double idle_power = 0.2;    ///< drawn all the time, even released (W). >= 0.
  double camera_power = 1.0;  ///< drawn while the camera observes (W). >= 0.
};

/// @throws InputError naming `name`, the field and its value when a field is out of range.
void Validate(const EnergyModel& model, const std::string& name);

/// Energy (J) drawn over `dt` seconds by a robot that moves `distance` metres, pans `pan` radians
/// and has its camera on or off.
double EnergyDrawn(const EnergyModel& model, double distance, double pan, double dt,
                   bool camera_on);

}  // namespace vantage
