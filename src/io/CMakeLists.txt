# vantage::io: every file format, read and written: scenario and bundle YAML, camera
# calibrations (ViSP XML, OpenCV/ROS YAML), output files that survive interrupts.
vantage_module(io
  SOURCES batch_io.cc bundle_io.cc calibration_io.cc output_files.cc scenario_io.cc
  PUBLIC vantage::core vantage::model vantage::schedule opencv_core
  PRIVATE yaml-cpp LibXml2::LibXml2 opencv_calib3d opencv_imgcodecs)
