# vantage::localization: the maximum-likelihood robot position from dead reckoning and beacon
# ranges (the paper's eq. 6, Appendix A), and the heading from the track between fixes.
vantage_module(localization
  SOURCES ml_position.cc heading.cc
  PUBLIC vantage::core)
