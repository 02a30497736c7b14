# vantage::localization: the maximum-likelihood robot position from dead reckoning and beacon
# ranges (the paper's eq. 6, Appendix A), the heading from the track between fixes, and the
# pose from a sighting of a surveyed landmark.
vantage_module(localization
  SOURCES heading.cc landmark.cc ml_position.cc
  PUBLIC vantage::core)
