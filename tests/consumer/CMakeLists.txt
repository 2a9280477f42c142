# A project outside trotlab that uses its installed libraries (tests/install_test.sh builds
# it against the prefix): a HyQ trot with C1 on the plant.
cmake_minimum_required(VERSION 3.20)
project(trotlab_consumer CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(trotlab REQUIRED CONFIG)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE trotlab::trotlab)
