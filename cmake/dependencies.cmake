# Every dependency comes from a Debian 12 package (scripts/packages.txt).

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 QUIET CONFIG)
if(NOT TARGET CLI11::CLI11)
  # Debian's libcli11-dev 2.1 ships only the headers.
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${CLI11_INCLUDE_DIR})
endif()
find_package(LibXml2 REQUIRED)  # ViSP camera XML files (vision/calibration.cc)
# ROS 2 bags (io/rosbag*.cc): sqlite3 storage, MCAP chunk decompression and CRCs.
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)
# The team as separate processes (team/): Eclipse Cyclone DDS and its IDL compiler, idlc.
find_package(CycloneDDS 0.10 REQUIRED)
find_program(VANTAGE_IDLC idlc REQUIRED)  # cyclonedds-tools
find_package(GTest REQUIRED)
if(VANTAGE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
pkg_check_modules(APRILTAG REQUIRED IMPORTED_TARGET apriltag)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)  # Debian ships no CMake config for it
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_library(APRILTAG_UTILS_LIB apriltag-utils REQUIRED)  # image_u8_* live here, not in apriltag.pc
# As a target, so the installed package names it, not this machine's path to it
# (cmake/vantageConfig.cmake.in finds it again).
add_library(apriltag::utils UNKNOWN IMPORTED)
set_target_properties(apriltag::utils PROPERTIES IMPORTED_LOCATION ${APRILTAG_UTILS_LIB})

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio)

# VISPConfig.cmake appends -fopenmp -fPIC (and coverage flags for Debug) to the global
# CMAKE_CXX_FLAGS*. Finding it inside a function keeps those edits in the function's scope;
# the imported targets it defines stay visible to the whole project.
function(vantage_find_visp)
  find_package(VISP 3.5 REQUIRED COMPONENTS visp_core visp_detection visp_vs visp_robot visp_vision
                                             visp_io)
endfunction()
vantage_find_visp()
