# vantage::sim: the scenario world (targets on their trajectories, robots under commands) and
# the OSMesa renderer of the robot cameras. Depends on core and model (and the AprilTag family
# table), never on vision or servo.
vantage_module(sim
  SOURCES degrade.cc exposure.cc localization.cc osmesa_api.cc proximity.cc render_scene.cc renderer.cc
    scene_mesh.cc tag_pattern.cc
    visp_tag_renderer.cc world.cc
  PUBLIC vantage::core vantage::model opencv_core
  # libOSMesa is loaded at run time (osmesa_api.cc), so a machine without it gets a clear error
  # from the Renderer instead of a binary that cannot start; only its headers are needed here.
  PRIVATE vantage::apriltag opencv_imgproc ${CMAKE_DL_LIBS}
  # vpImageSimulator (visp_robot) draws the independent check's tag images (visp_tag_renderer.h).
  visp_core visp_robot)
target_include_directories(vantage_sim PRIVATE ${OSMESA_INCLUDE_DIRS})
