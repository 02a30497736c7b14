# The vantage CLI: the one place that links every module.
add_executable(vantage
  main.cc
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
target_link_libraries(vantage PRIVATE vantage::core vantage::sim vantage::vision vantage::servo yaml-cpp opencv_imgcodecs opencv_imgproc opencv_videoio CLI11::CLI11 nlohmann_json::nlohmann_json
                                      spdlog::spdlog vantage_options)
target_compile_definitions(vantage PRIVATE VANTAGE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
