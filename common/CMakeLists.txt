# fitbench::common — header-only utilities shared by every module (seeded RNG).
add_library(fitbench_common INTERFACE)
add_library(fitbench::common ALIAS fitbench_common)
target_include_directories(fitbench_common INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
