# fitbench::meshes — ISO 286 fits, parametric parts, mesh I/O, clearance checks.
add_library(fitbench_meshes
  src/iso286.cpp
  src/mesh.cpp
  src/profile.cpp
  src/parts.cpp
  src/mesh_io.cpp
  src/thread.cpp
  src/connector.cpp)
add_library(fitbench::meshes ALIAS fitbench_meshes)
target_include_directories(fitbench_meshes PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(fitbench_meshes PROPERTIES EXPORT_NAME meshes)
target_link_libraries(fitbench_meshes PUBLIC Eigen3::Eigen fitbench::common PRIVATE assimp::assimp $<BUILD_INTERFACE:fitbench_warnings>)
