# vantage::loop: the closed loop as a library: a loop state value and one step made of named
# stages (sense, estimate, decide, act, step the world, measure).
vantage_module(loop
  SOURCES adapters.cc
  PUBLIC vantage::core vantage::model vantage::schedule vantage::sim vantage::vision
         vantage::servo)
