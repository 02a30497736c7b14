# vantage::core: planar geometry, the project's frames, the camera model with its one Project,
# errors, seeded random numbers and the number formatter. Eigen, and OpenCV for the distortion
# model, only.
vantage_module(core
  SOURCES camera.cc frames.cc geometry.cc numbers.cc
  PUBLIC Eigen3::Eigen
  PRIVATE opencv_core opencv_calib3d)
