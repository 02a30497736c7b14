add_executable(placement_bench placement_bench.cc)
target_link_libraries(placement_bench PRIVATE vantage::placement benchmark::benchmark vantage_options)
add_executable(scheduler_bench scheduler_bench.cc)
target_link_libraries(scheduler_bench PRIVATE vantage::schedule benchmark::benchmark vantage_options)
add_executable(policy_comparison policy_comparison.cc)
target_link_libraries(policy_comparison PRIVATE vantage::schedule vantage_options)
add_executable(render_bench render_bench.cc)
target_link_libraries(render_bench PRIVATE vantage::sim benchmark::benchmark PkgConfig::OSMESA
                                           vantage::apriltag vantage_options)
add_executable(vision_bench vision_bench.cc)
target_link_libraries(vision_bench PRIVATE vantage::sim vantage::vision benchmark::benchmark
                                           vantage_options)
add_executable(simulate_bench simulate_bench.cc)
target_link_libraries(simulate_bench PRIVATE vantage::report vantage::io benchmark::benchmark nlohmann_json::nlohmann_json
                                             vantage_options)
target_compile_definitions(simulate_bench PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(footage_bench footage_bench.cc)
target_include_directories(footage_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(footage_bench PRIVATE vantage_cli vantage::sim benchmark::benchmark
                                            SQLite::SQLite3 PkgConfig::ZSTD PkgConfig::LZ4 ZLIB::ZLIB
                                            opencv_imgcodecs opencv_imgproc vantage_options)
add_executable(localization_sweep localization_sweep.cc)
target_link_libraries(localization_sweep PRIVATE vantage::loop vantage::io vantage_options)
target_compile_definitions(localization_sweep PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
