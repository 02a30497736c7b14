# vantage::io: every file format, read and written: scenario and bundle YAML, camera
# calibrations (ViSP XML, OpenCV/ROS YAML), the JSON state and decision of `vantage schedule`,
# image sequence patterns, output files that survive interrupts, ROS 2 bags (sqlite3 and MCAP)
# and the CDR messages vantage reads from them (images, calibrations, and the poses that give a
# camera's trajectory).
vantage_module(io
  SOURCES batch_io.cc bundle_io.cc calibration_io.cc camera_trajectory_io.cc image_pattern.cc
          output_files.cc
          read_file.cc scenario_io.cc schedule_io.cc cdr.cc ros_camera_info.cc ros_messages.cc
          rosbag.cc rosbag_compression.cc rosbag_mcap.cc rosbag_sqlite.cc
          bag_camera_trajectory.cc
  PUBLIC vantage::core vantage::model vantage::schedule opencv_core
  PRIVATE yaml-cpp LibXml2::LibXml2 nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc
          SQLite::SQLite3 PkgConfig::ZSTD PkgConfig::LZ4 ZLIB::ZLIB)
