# A zoo law extended as a plugin: the paper's zero-wrench PD plus task-space
# damping, its parameters the zoo law's rows plus one.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/fitbench/prefix && cmake --build build
#   fitbench --plugin build/libpd_damping.so run pd_damping_suite.yaml
cmake_minimum_required(VERSION 3.22)
project(pd_damping LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(fitbench 0.1 REQUIRED COMPONENTS controllers)
add_library(pd_damping MODULE pd_damping.cpp)
target_link_libraries(pd_damping PRIVATE fitbench::plugin)
