# The servo module: ViSP visual servoing of the pan head (image-based) and the base
# (position-based), the search and released behaviours, and the navigation safety layer.
# Depends on the core and ViSP only, never on sim or vision (the app converts its outputs).

add_library(vantage_servo
  navigation.cc
  servo.cc
)
add_library(vantage::servo ALIAS vantage_servo)
target_include_directories(vantage_servo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vantage_servo
  PUBLIC vantage::core vantage_options
  PRIVATE visp_core visp_vs visp_robot)
