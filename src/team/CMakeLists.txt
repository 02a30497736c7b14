# vantage::team: the team as separate processes over Eclipse Cyclone DDS: the messages (IDL
# compiled by idlc into C types, kept private) and typed writers and readers of plain values.
set(idl ${CMAKE_CURRENT_SOURCE_DIR}/idl/vantage_msgs.idl)
set(generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${generated}/vantage_msgs.c ${generated}/vantage_msgs.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${generated}
  COMMAND ${VANTAGE_IDLC} -x final -o ${generated} ${idl}
  DEPENDS ${idl} ${VANTAGE_IDLC}
  COMMENT "idlc: vantage_msgs.idl"
  VERBATIM)
vantage_module(team
  SOURCES dds.cc nodes.cc ${generated}/vantage_msgs.c
  PUBLIC vantage::core vantage::schedule vantage::sim vantage::vision vantage::servo vantage::loop vantage::report
  PRIVATE CycloneDDS::ddsc)
target_include_directories(vantage_team PRIVATE ${generated})
# The generated C is idlc's, not ours: our warning flags are for C++.
set_source_files_properties(${generated}/vantage_msgs.c PROPERTIES COMPILE_OPTIONS "-w")
