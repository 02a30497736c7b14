include(GoogleTest)

# One <unit>_test.cc per unit. Tests find ../shared data and the vantage binary through these.
set(VANTAGE_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder with real data")

function(vantage_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gmock GTest::gtest_main vantage_options)
  target_compile_definitions(${name} PRIVATE
    VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VANTAGE_SHARED_DIR="${VANTAGE_SHARED_DIR}"
    VANTAGE_BINARY="$<TARGET_FILE:vantage>")
  if(VANTAGE_SANITIZE)
    # fontconfig keeps its font cache until exit (scripts/lsan.supp); the CLI tests inherit this.
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT
                         "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/scripts/lsan.supp")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

vantage_test(geometry_test vantage::core)
vantage_test(evaluation_test vantage::core)
vantage_test(placement_test vantage::core)
vantage_test(scenario_test vantage::core)
vantage_test(plot_test vantage::core)
vantage_test(cli_test vantage::core nlohmann_json::nlohmann_json)
add_dependencies(cli_test vantage)
vantage_test(scheduler_test vantage::core)
vantage_test(metrics_test vantage::core)
vantage_test(schedule_cli_test vantage::core nlohmann_json::nlohmann_json)
add_dependencies(schedule_cli_test vantage)
vantage_test(render_scene_test vantage::sim)
vantage_test(render_test vantage::sim PkgConfig::APRILTAG ${APRILTAG_UTILS_LIB} opencv_imgcodecs)
vantage_test(world_test vantage::sim)
vantage_test(render_cli_test opencv_core opencv_imgcodecs)
add_dependencies(render_cli_test vantage)
vantage_test(detector_test vantage::vision PkgConfig::APRILTAG ${APRILTAG_UTILS_LIB} opencv_imgcodecs opencv_imgproc)
vantage_test(pose_test vantage::vision opencv_imgcodecs)
vantage_test(calibration_test vantage::vision)
vantage_test(render_pose_test vantage::vision vantage::sim)
vantage_test(facing_test vantage::vision vantage::sim)
vantage_test(corner_refine_test vantage::vision vantage::sim opencv_imgproc)
vantage_test(target_pose_test vantage::vision vantage::sim)
vantage_test(observe_test vantage::vision vantage::sim)
vantage_test(footage_cli_test vantage::sim opencv_imgcodecs opencv_imgproc opencv_videoio nlohmann_json::nlohmann_json)
add_dependencies(footage_cli_test vantage)
vantage_test(eval_facing_cli_test nlohmann_json::nlohmann_json)
add_dependencies(eval_facing_cli_test vantage)

vantage_test(frames_test vantage::core)
vantage_test(tag_bundle_test vantage::core)
vantage_test(tracker_test vantage::vision)

vantage_test(simulation_video_test vantage_cli opencv_imgproc opencv_imgcodecs opencv_videoio)
vantage_test(simulate_cli_test nlohmann_json::nlohmann_json)
add_dependencies(simulate_cli_test vantage)
# Servo tests (servo/): appended below this line.

vantage_test(servo_test vantage::servo)
vantage_test(navigation_test vantage::servo)
