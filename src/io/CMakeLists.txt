# vantage::io: every file format, read and written: scenario and bundle YAML, camera
# calibrations (ViSP XML, OpenCV/ROS YAML), the JSON state and decision of `vantage schedule`,
# image sequence patterns, output files that survive interrupts.
vantage_module(io
  SOURCES batch_io.cc bundle_io.cc calibration_io.cc image_pattern.cc output_files.cc
          read_file.cc scenario_io.cc schedule_io.cc
  PUBLIC vantage::core vantage::model vantage::schedule opencv_core
  PRIVATE yaml-cpp LibXml2::LibXml2 nlohmann_json::nlohmann_json opencv_imgcodecs)
