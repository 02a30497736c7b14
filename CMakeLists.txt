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

# Warnings and sanitizers go on an interface target that every vantage target links,
# so nothing leaks into (or from) the dependencies' flags.
add_library(vantage_options INTERFACE)
target_compile_options(vantage_options INTERFACE -Wall -Wextra -Wpedantic)
if(VANTAGE_SANITIZE)
  target_compile_options(vantage_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                   -fno-sanitize-recover=undefined)
  target_link_options(vantage_options INTERFACE -fsanitize=address,undefined)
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
add_subdirectory(src/report)
add_subdirectory(src/apps)
add_subdirectory(tests)
if(VANTAGE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
