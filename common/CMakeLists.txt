# fitbench::common — header-only utilities shared by every module (seeded RNG).
add_library(fitbench_common INTERFACE)
add_library(fitbench::common ALIAS fitbench_common)
target_include_directories(fitbench_common INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(fitbench_common PROPERTIES EXPORT_NAME common)
# Eigen's ABI of the build (FitbenchIsa.cmake) for code built against the package.
target_compile_definitions(fitbench_common INTERFACE $<INSTALL_INTERFACE:EIGEN_MAX_ALIGN_BYTES=16>)
# A sanitizer build's libraries need the sanitizer runtime in every program linking them.
if(FITBENCH_SANITIZE)
  target_link_options(fitbench_common INTERFACE $<INSTALL_INTERFACE:-fsanitize=${FITBENCH_SANITIZE}>)
endif()
