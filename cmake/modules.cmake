# vantage_module(NAME SOURCES <files...> [PUBLIC <deps...>] [PRIVATE <deps...>])
#   vantage_module(NAME HEADER_ONLY [PUBLIC <deps...>])
# One module: the target vantage_NAME (alias and exported name vantage::NAME), its public headers
# in include/vantage/NAME/ beside the CMakeLists that calls it, installed with the library.
# The warning flags (vantage_options) are a build-only requirement, never exported.
function(vantage_module name)
  cmake_parse_arguments(M "HEADER_ONLY" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(target vantage_${name})
  set(include_dir ${CMAKE_CURRENT_SOURCE_DIR}/include)
  if(M_HEADER_ONLY)
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE $<BUILD_INTERFACE:${include_dir}>
                                                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${target} INTERFACE ${M_PUBLIC})
  else()
    add_library(${target} STATIC ${M_SOURCES})
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${include_dir}>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${target} PUBLIC ${M_PUBLIC} PRIVATE ${M_PRIVATE}
                                           $<BUILD_INTERFACE:vantage_options>)
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  add_library(vantage::${name} ALIAS ${target})
  install(TARGETS ${target} EXPORT vantageTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${include_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set_property(GLOBAL APPEND PROPERTY VANTAGE_MODULES ${name})
endfunction()
