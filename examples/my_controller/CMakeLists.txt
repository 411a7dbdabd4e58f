# A controller of one's own, built against an installed fitbench:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/fitbench/prefix && cmake --build build
#   fitbench --plugin build/libmy_plugin.so run my_suite.yaml   (the installed fitbench)
#   ./build/my_fitbench run my_suite.yaml                       (a program of one's own)
cmake_minimum_required(VERSION 3.22)
project(my_controller LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# The controller needs the controllers component only: Eigen, KDL, urdfdom; no Bullet.
find_package(fitbench 0.1 REQUIRED COMPONENTS controllers)

# The plugin: the law and its registration, linked to nothing (the fitbench
# executable provides fitbench's symbols when it loads it).
add_library(my_plugin MODULE plugin.cpp my_controller.cpp)
target_link_libraries(my_plugin PRIVATE fitbench::plugin)

add_library(my_controller my_controller.cpp)
target_link_libraries(my_controller PUBLIC fitbench::controllers)

# It runs on the robot model alone (no simulation).
add_executable(my_controller_check check.cpp)
target_link_libraries(my_controller_check PRIVATE my_controller)

# fitbench's command line with the controller registered: suites, leaderboards, reports.
option(MY_WITH_BENCH "build my_fitbench (the bench component: Bullet and the scenes)" ON)
if(MY_WITH_BENCH)
  find_package(fitbench 0.1 REQUIRED COMPONENTS bench)
  add_executable(my_fitbench my_fitbench.cpp)
  target_link_libraries(my_fitbench PRIVATE my_controller fitbench::bench)
endif()
