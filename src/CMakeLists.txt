# The core: geometry, evaluation (eqs. 1-3, 5), placement (eq. 4), scenario files, figures.
add_library(vantage_core
  calibration.cc
  camera.cc
  energy.cc
  evaluation.cc
  frames.cc
  geometry.cc
  kinematic.cc
  metrics.cc
  placement.cc
  plot.cc
  scenario.cc
  scheduler.cc
  tag_bundle.cc
)
add_library(vantage::core ALIAS vantage_core)
target_include_directories(vantage_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vantage_core
  PUBLIC Eigen3::Eigen vantage_options
  PRIVATE yaml-cpp PkgConfig::PLPLOT LibXml2::LibXml2 opencv_core opencv_calib3d)

add_subdirectory(apps)
