# The vantage CLI: the one place that links every module. The commands (and the closed loop of
# `vantage simulate`) are a static library so benchmarks and tests can drive them without a
# process; the executable is main.cc on top.
add_library(vantage_cli STATIC
  cli_util.cc
  placement_command.cc
  schedule_command.cc
  render_command.cc
  footage_command.cc
  eval_facing_command.cc
  simulate_command.cc
  simulation.cc
  simulation_video.cc
)
target_include_directories(vantage_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vantage_cli
  PUBLIC vantage::core vantage::sim vantage::vision vantage::servo CLI11::CLI11 opencv_core
         vantage_options
  PRIVATE yaml-cpp opencv_imgcodecs opencv_imgproc opencv_videoio nlohmann_json::nlohmann_json
          spdlog::spdlog)
target_compile_definitions(vantage_cli PRIVATE VANTAGE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(vantage main.cc)
target_link_libraries(vantage PRIVATE vantage_cli vantage_options)
