# libFuzzer harnesses of every parser of user files (docs/limits.md), built with Clang,
# AddressSanitizer and UndefinedBehaviorSanitizer (-DVANTAGE_FUZZ=ON, scripts/fuzz.sh). A harness
# fails on anything but an InputError: a crash, a leak, a timeout, any other exception.
function(vantage_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE vantage::io vantage_options)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

foreach(harness scenario_fuzz bundle_fuzz calibration_xml_fuzz calibration_yaml_fuzz
                schedule_fuzz batch_fuzz image_pattern_fuzz rosbag_mcap_fuzz ros_messages_fuzz)
  vantage_fuzzer(${harness})
endforeach()
