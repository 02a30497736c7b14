# vantage::placement: the evaluation of a camera position (the paper's eqs. 1-3, 5) and the
# optimal placement (eq. 4).
vantage_module(placement
  SOURCES evaluation.cc placement.cc
  PUBLIC vantage::core)
