# The simulator: scenario world, trajectories, OSMesa rendering of robot cameras.
file(GLOB VANTAGE_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(NOT VANTAGE_SIM_SOURCES)  # TEMPORARY while the first sources are written
  return()
endif()
add_library(vantage_sim ${VANTAGE_SIM_SOURCES})
add_library(vantage::sim ALIAS vantage_sim)
target_include_directories(vantage_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vantage_sim
  PUBLIC vantage::core opencv_core opencv_imgproc vantage_options
  PRIVATE PkgConfig::OSMESA PkgConfig::APRILTAG ${APRILTAG_UTILS_LIB} ${CMAKE_DL_LIBS})
