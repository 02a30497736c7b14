# vantage::schedule: the camera scheduler (section IV.B and the balanced policy), the estimate
# and robot-state types it decides from, the run metrics and the kinematic team runs.
vantage_module(schedule
  SOURCES balanced.cc kinematic.cc metrics.cc scheduler.cc transit_density.cc
  PUBLIC vantage::core vantage::model vantage::placement)
