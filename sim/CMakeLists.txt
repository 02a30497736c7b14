# The simulator: scenario world, trajectories, OSMesa rendering of robot cameras.
add_library(vantage_sim
  degrade.cc
  osmesa_api.cc
  render_scene.cc
  renderer.cc
  scene_mesh.cc
  tag_pattern.cc
  world.cc
)
add_library(vantage::sim ALIAS vantage_sim)
target_include_directories(vantage_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vantage_sim
  PUBLIC vantage::core opencv_core opencv_imgproc vantage_options
  # libOSMesa is loaded at run time (osmesa_api.cc), so a machine without it gets a clear error
  # from the Renderer instead of a binary that cannot start; only its headers are needed here.
  PRIVATE PkgConfig::APRILTAG ${APRILTAG_UTILS_LIB} ${CMAKE_DL_LIBS})
target_include_directories(vantage_sim PRIVATE ${OSMESA_INCLUDE_DIRS})
