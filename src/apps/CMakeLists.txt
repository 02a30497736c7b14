# The vantage CLI: the one place that links every module.
add_executable(vantage
  main.cc
  cli_util.cc
  placement_command.cc
  schedule_command.cc
  render_command.cc
  footage_command.cc
  eval_facing_command.cc
)
target_link_libraries(vantage PRIVATE vantage::core vantage::sim vantage::vision opencv_imgcodecs opencv_imgproc opencv_videoio CLI11::CLI11 nlohmann_json::nlohmann_json
                                      spdlog::spdlog vantage_options)
