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
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(fitbench_controllers
  PUBLIC Eigen3::Eigen fitbench::common
  PRIVATE fitbench::kdl fitbench::urdfdom fitbench_warnings)
