# The vision module: AprilTag detection (libapriltag) and planar tag pose (OpenCV IPPE); camera
# models and calibration files live in the core (scenarios name them). Depends on the core only,
# never on sim or servo.

add_library(vantage_vision
  corner_refine.cc
  detector.cc
  facing.cc
  observe.cc
  pose.cc
  target_pose.cc
  tracker.cc
)
add_library(vantage::vision ALIAS vantage_vision)
target_include_directories(vantage_vision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vantage_vision
  PUBLIC vantage::core opencv_core opencv_calib3d vantage_options
  PRIVATE PkgConfig::APRILTAG ${APRILTAG_UTILS_LIB})
