include(GoogleTest)

# One precompiled header for every test: GoogleTest, GoogleMock and Eigen are most of each test
# file's compile time. The tests reuse it, so they share its definitions (below) and flags.
add_library(vantage_test_pch OBJECT pch.cc)
target_link_libraries(vantage_test_pch PRIVATE GTest::gmock GTest::gtest vantage_options
                                               Eigen3::Eigen)
target_compile_definitions(vantage_test_pch PRIVATE
  VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VANTAGE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  VANTAGE_BINARY="$<TARGET_FILE:vantage>")
target_precompile_headers(vantage_test_pch PRIVATE
  <algorithm> <cmath> <filesystem> <fstream> <map> <sstream> <string> <vector>
  <Eigen/Core> <Eigen/Geometry> <gmock/gmock.h> <gtest/gtest.h>)

# Tests sit by module (tests/<module>/<unit>_test.cc), each labelled with its module
# (`ctest -L vision`). They find the bundled data, the copied real data (tests/data/) and the
# vantage binary through these definitions.
function(vantage_test module name)
  cmake_parse_arguments(T "" "TIMEOUT" "LIBS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_executable(${name} ${module}/${name}.cc)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gmock GTest::gtest_main vantage_options)
  target_precompile_headers(${name} REUSE_FROM vantage_test_pch)
  target_compile_definitions(${name} PRIVATE
    VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VANTAGE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    VANTAGE_BINARY="$<TARGET_FILE:vantage>")
  set(properties LABELS ${module} TIMEOUT ${T_TIMEOUT})
  if(VANTAGE_SANITIZE)
    # fontconfig keeps its font cache until exit (scripts/lsan.supp); the CLI tests inherit this.
    list(APPEND properties ENVIRONMENT
         "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/scripts/lsan.supp")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
  if(module STREQUAL "apps")
    add_dependencies(${name} vantage)
  endif()
endfunction()

vantage_test(core geometry_test LIBS vantage::core)
vantage_test(core frames_test LIBS vantage::core vantage::model)

vantage_test(model scenario_validation_test LIBS vantage::model vantage::io)
vantage_test(model camera_trajectory_test LIBS vantage::model vantage::io)
vantage_test(model frame_tree_test LIBS vantage::model)

vantage_test(placement evaluation_test LIBS vantage::placement)
vantage_test(placement placement_test LIBS vantage::placement)

vantage_test(localization ml_position_test LIBS vantage::localization)
vantage_test(localization heading_test LIBS vantage::localization)
vantage_test(localization landmark_test LIBS vantage::localization)

vantage_test(schedule scheduler_test LIBS vantage::schedule)
vantage_test(schedule metrics_test LIBS vantage::schedule)
vantage_test(schedule transit_density_test LIBS vantage::schedule)

vantage_test(io scenario_test LIBS vantage::io)
vantage_test(io calibration_test LIBS vantage::io visp_core)
vantage_test(io tag_bundle_test LIBS vantage::io)
vantage_test(io image_pattern_test LIBS vantage::io)
vantage_test(io batch_io_test LIBS vantage::io)
vantage_test(io output_files_test LIBS vantage::io)
vantage_test(io bag_poses_test LIBS vantage::io SQLite::SQLite3 PkgConfig::ZSTD PkgConfig::LZ4
             ZLIB::ZLIB)
vantage_test(io rosbag_test LIBS vantage::io SQLite::SQLite3 PkgConfig::ZSTD PkgConfig::LZ4
             ZLIB::ZLIB opencv_imgcodecs opencv_imgproc)
vantage_test(io rosbag_compression_test LIBS vantage::io SQLite::SQLite3 PkgConfig::ZSTD
             PkgConfig::LZ4 ZLIB::ZLIB)

vantage_test(report plot_test LIBS vantage::report)
vantage_test(report traffic_test LIBS vantage::report)
vantage_test(report simulation_video_test LIBS vantage::report opencv_imgproc opencv_imgcodecs
             opencv_videoio)

vantage_test(sim render_scene_test LIBS vantage::sim)
vantage_test(sim render_test LIBS vantage::sim vantage::apriltag opencv_imgcodecs)
vantage_test(sim world_test LIBS vantage::sim vantage::io)
vantage_test(sim proximity_test LIBS vantage::sim vantage::io)
vantage_test(sim localization_test LIBS vantage::sim)
vantage_test(sim exposure_test LIBS vantage::sim vantage::io)
vantage_test(sim visp_tag_renderer_test LIBS vantage::sim)

# Vision tests render their images with the simulator (the tests may join modules the
# libraries keep apart).
vantage_test(vision detector_test LIBS vantage::vision vantage::apriltag opencv_imgcodecs
             opencv_imgproc)
vantage_test(vision pose_test LIBS vantage::vision opencv_imgcodecs)
vantage_test(vision render_pose_test LIBS vantage::vision vantage::sim)
vantage_test(vision facing_test LIBS vantage::vision vantage::sim)
vantage_test(vision corner_refine_test LIBS vantage::vision vantage::sim opencv_imgproc)
vantage_test(vision target_pose_test LIBS vantage::vision vantage::sim)
vantage_test(vision observe_test LIBS vantage::vision vantage::sim)
vantage_test(vision tracker_test LIBS vantage::vision)

vantage_test(servo servo_test LIBS vantage::servo)
vantage_test(servo navigation_test LIBS vantage::servo)

vantage_test(loop adapters_test LIBS vantage::loop vantage::io)
vantage_test(loop stages_test LIBS vantage::loop vantage::io)
vantage_test(loop localization_loop_test LIBS vantage::loop vantage::io)

# The team over DDS: the round trips and a peer process killed under a liveliness lease.
add_executable(team_peer team/team_peer.cc)
target_link_libraries(team_peer PRIVATE vantage::team vantage_options)
vantage_test(team dds_test LIBS vantage::team)
target_compile_definitions(dds_test PRIVATE VANTAGE_TEAM_PEER="$<TARGET_FILE:team_peer>")
add_dependencies(dds_test team_peer)
vantage_test(loop golden_test LIBS vantage::report vantage::io TIMEOUT 600)
if(VANTAGE_SANITIZE OR NOT CMAKE_BUILD_TYPE STREQUAL "Release")
  # Recorded from the Release build; other flags round differently in the last digit.
  target_compile_definitions(golden_test PRIVATE VANTAGE_GOLDEN_EXACT=0)
endif()

vantage_test(apps cli_util_test LIBS vantage_cli)
vantage_test(apps robustness_cli_test LIBS opencv_core opencv_imgcodecs TIMEOUT 600)
vantage_test(apps cli_test LIBS vantage::core nlohmann_json::nlohmann_json)
vantage_test(apps schedule_cli_test LIBS vantage::core nlohmann_json::nlohmann_json)
vantage_test(apps render_cli_test LIBS opencv_core opencv_imgcodecs)
vantage_test(apps footage_cli_test LIBS vantage::sim vantage::io opencv_imgcodecs opencv_imgproc
             opencv_videoio nlohmann_json::nlohmann_json SQLite::SQLite3 PkgConfig::ZSTD
             PkgConfig::LZ4 ZLIB::ZLIB TIMEOUT 300)
vantage_test(apps eval_facing_cli_test LIBS nlohmann_json::nlohmann_json TIMEOUT 300)
vantage_test(apps eval_facing_compare_test LIBS vantage_cli)
vantage_test(apps simulate_cli_test LIBS nlohmann_json::nlohmann_json TIMEOUT 600)
vantage_test(apps team_cli_test LIBS nlohmann_json::nlohmann_json TIMEOUT 900)
add_subdirectory(architecture)
vantage_test(io schedule_io_test LIBS vantage::io)
