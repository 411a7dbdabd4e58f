# fitbench::meshes — ISO 286 fits, parametric parts, mesh I/O, clearance checks.
add_library(fitbench_meshes INTERFACE)
add_library(fitbench::meshes ALIAS fitbench_meshes)
target_include_directories(fitbench_meshes INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(fitbench_meshes INTERFACE Eigen3::Eigen)
