# vantage::loop: the closed loop as a library: a loop state value and one step made of named
# stages (sense, estimate, decide, act, step the world, measure).
vantage_module(loop
  SOURCES act.cc adapters.cc decide.cc estimate.cc localize.cc loop.cc measure.cc sense.cc
  PUBLIC vantage::core vantage::model vantage::schedule vantage::sim vantage::vision
         vantage::servo vantage::localization)
