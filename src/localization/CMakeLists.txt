# vantage::localization: the maximum-likelihood robot position from dead reckoning and beacon
# ranges (the paper's eq. 6, Appendix A).
vantage_module(localization
  SOURCES ml_position.cc
  PUBLIC vantage::core)
