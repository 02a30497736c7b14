# libapriltag's family table (header-only), the one piece of libapriltag that the simulator's
# tag textures and the vision module's detector share.
add_subdirectory(apriltag)

# vantage::vision: AprilTag detection (libapriltag) with sub-pixel corners, tag and bundle poses,
# facing, the multi-camera tracker. Depends on core and model only, never on sim or servo.
vantage_module(vision
  SOURCES corner_refine.cc detector.cc facing.cc observe.cc pose.cc target_pose.cc tracker.cc
  PUBLIC vantage::core vantage::model opencv_core opencv_calib3d
  PRIVATE vantage::apriltag)
