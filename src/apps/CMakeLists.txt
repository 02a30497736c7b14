# The vantage CLI: one thin file per command over the libraries. The commands are a static
# library so tests and benchmarks can drive them without a process; main.cc sits on top.
add_library(vantage_cli STATIC
  cli_util.cc
  eval_facing_command.cc
  eval_facing_compare.cc
  footage_command.cc
  frame_source.cc
  placement_command.cc
  render_command.cc
  schedule_command.cc
  simulate_command.cc
  team_command.cc
)
target_include_directories(vantage_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vantage_cli
  PUBLIC vantage::core vantage::model vantage::placement vantage::schedule vantage::io
         vantage::report vantage::loop vantage::sim vantage::vision vantage::servo vantage::team CLI11::CLI11
         opencv_core vantage_options
  PRIVATE yaml-cpp opencv_imgcodecs opencv_imgproc opencv_videoio opencv_highgui
          nlohmann_json::nlohmann_json Threads::Threads)

# build/bin/vantage, so that it finds the bundled data in build/share/vantage/ as an installed
# <prefix>/bin/vantage finds <prefix>/share/vantage/ (DataDir in cli_util.h).
add_executable(vantage main.cc)
target_link_libraries(vantage PRIVATE vantage_cli vantage_options)
target_compile_definitions(vantage PRIVATE VANTAGE_VERSION="${PROJECT_VERSION}")
set_target_properties(vantage PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS vantage RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
