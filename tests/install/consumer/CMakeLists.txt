# A project of its own that uses an installed vantage through find_package, as another project
# would (scripts/check_install.sh builds it against a moved install prefix):
#   cmake -S tests/install/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=<prefix>
# Not part of vantage's own build.
cmake_minimum_required(VERSION 3.22)
project(vantage_consumer LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(vantage 0.1 REQUIRED)

add_executable(vantage_consumer main.cc)
target_link_libraries(vantage_consumer PRIVATE vantage::placement)

# The closed loop as a library, from rendered images.
add_executable(vantage_loop_consumer loop_main.cc)
target_link_libraries(vantage_loop_consumer PRIVATE vantage::loop vantage::io)
