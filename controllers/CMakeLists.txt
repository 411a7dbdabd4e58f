# fitbench::controllers — the controller zoo and the robot model it needs.
# Depends on Eigen and KDL only; never on Bullet.
add_library(fitbench_controllers
  src/robot_model.cpp
  src/recursive_dynamics.cpp
  src/params.cpp
  src/registry.cpp
  src/joint_controllers.cpp
  src/task_space.cpp
  src/zero_wrench.cpp
  src/impedance.cpp
  src/admittance.cpp
  src/hybrid.cpp
  src/spiral_search.cpp
  src/passivity_control.cpp
  src/scripted.cpp)
add_library(fitbench::controllers ALIAS fitbench_controllers)
target_include_directories(fitbench_controllers PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(fitbench_controllers PROPERTIES EXPORT_NAME controllers)
target_link_libraries(fitbench_controllers
  PUBLIC Eigen3::Eigen fitbench::common
  PRIVATE fitbench::kdl fitbench::urdfdom $<BUILD_INTERFACE:fitbench_warnings>)
