cmake_minimum_required(VERSION 3.22)
project(vantage VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VANTAGE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VANTAGE_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(VANTAGE_WERROR "Treat warnings as errors (the test command and CI turn this on)" OFF)
option(VANTAGE_FUZZ "Build the libFuzzer harnesses of the parsers (Clang; implies VANTAGE_SANITIZE)"
       OFF)
if(VANTAGE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VANTAGE_FUZZ needs Clang (CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(VANTAGE_SANITIZE ON)
endif()

# Warnings and sanitizers go on an interface target that every vantage target links,
# so nothing leaks into (or from) the dependencies' flags.
add_library(vantage_options INTERFACE)
target_compile_options(vantage_options INTERFACE -Wall -Wextra -Wpedantic)
if(VANTAGE_WERROR)
  target_compile_options(vantage_options INTERFACE -Werror)
endif()
if(VANTAGE_SANITIZE)
  target_compile_options(vantage_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                   -fno-sanitize-recover=undefined)
  target_link_options(vantage_options INTERFACE -fsanitize=address,undefined)
endif()
if(VANTAGE_FUZZ)
  # Coverage for libFuzzer in every vantage target; only the harnesses link its main.
  target_compile_options(vantage_options INTERFACE -fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
include(cmake/dependencies.cmake)
include(cmake/modules.cmake)

enable_testing()
add_subdirectory(src)
add_subdirectory(vision)
add_subdirectory(sim)
add_subdirectory(servo)
add_subdirectory(src/loop)
add_subdirectory(src/team)
add_subdirectory(src/report)
add_subdirectory(src/apps)
add_subdirectory(tests)
if(VANTAGE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(VANTAGE_FUZZ)
  add_subdirectory(fuzz)
endif()

# The bundled data, found by the CLI beside its binary: <prefix>/bin/vantage reads
# <prefix>/share/vantage/ (vantage::cli::DataDir). The build tree has the same layout, with
# build/bin/vantage and build/share/vantage/ holding links to the source folders.
set(VANTAGE_DATA_FOLDERS scenarios bundles placement schedule)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/vantage)
foreach(folder IN LISTS VANTAGE_DATA_FOLDERS)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/data/${folder} ${CMAKE_BINARY_DIR}/share/vantage/${folder}
       COPY_ON_ERROR SYMBOLIC)
  install(DIRECTORY data/${folder} DESTINATION ${CMAKE_INSTALL_DATADIR}/vantage)
endforeach()

# find_package(vantage) for other projects: the module libraries (installed by vantage_module)
# as vantage::<module>, and the dependencies their link interfaces name
# (cmake/vantageConfig.cmake.in). scripts/check_install.sh checks the installed package.
include(CMakePackageConfigHelpers)
set(VANTAGE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
install(EXPORT vantageTargets NAMESPACE vantage:: DESTINATION ${VANTAGE_CMAKE_DIR})
configure_package_config_file(cmake/vantageConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/vantageConfig.cmake
                              INSTALL_DESTINATION ${VANTAGE_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vantageConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vantageConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/vantageConfigVersion.cmake
        DESTINATION ${VANTAGE_CMAKE_DIR})
