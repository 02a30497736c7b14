# vantage::servo: ViSP visual servoing of the pan head (image-based) and the base
# (position-based), the search and released behaviours, and the navigation safety layer.
# Depends on core and model only, never on sim or vision (the loop converts their outputs).
vantage_module(servo
  SOURCES navigation.cc servo.cc
  PUBLIC vantage::core vantage::model
  PRIVATE visp_core visp_vs visp_robot)
