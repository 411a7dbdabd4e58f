# fitbench::controllers — the controller zoo and the robot model it needs.
# Depends on Eigen and KDL only; never on Bullet.
add_library(fitbench_controllers
  src/robot_model.cpp
  src/recursive_dynamics.cpp
  src/recursive_lanes.cpp
  src/params.cpp
  src/registry.cpp
  src/joint_controllers.cpp
  src/task_space.cpp
  src/zero_wrench.cpp
  src/impedance.cpp
  src/admittance.cpp
  src/hybrid.cpp
  src/spiral_search.cpp
  src/reference.cpp
  src/passivity_control.cpp
  src/scripted.cpp
  src/plugin.cpp)
add_library(fitbench::controllers ALIAS fitbench_controllers)
target_include_directories(fitbench_controllers PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(fitbench_controllers PROPERTIES EXPORT_NAME controllers)
target_link_libraries(fitbench_controllers
  PUBLIC Eigen3::Eigen fitbench::common
  PRIVATE fitbench::kdl fitbench::urdfdom ${CMAKE_DL_LIBS} $<BUILD_INTERFACE:fitbench_warnings>)

# fitbench::plugin — what a controller plugin compiles against: the headers and
# Eigen, and no library (the fitbench executable exports the controllers'
# symbols; controllers/plugin.h). Eigen's alignment is the executable's.
add_library(fitbench_plugin INTERFACE)
add_library(fitbench::plugin ALIAS fitbench_plugin)
set_target_properties(fitbench_plugin PROPERTIES EXPORT_NAME plugin)
target_include_directories(fitbench_plugin INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fitbench_plugin INTERFACE Eigen3::Eigen fitbench::common)
if(FITBENCH_ISA_LEVEL STREQUAL "x86-64-v3")
  target_compile_definitions(fitbench_plugin INTERFACE EIGEN_MAX_ALIGN_BYTES=16)
endif()
