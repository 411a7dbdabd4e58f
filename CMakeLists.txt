cmake_minimum_required(VERSION 3.22)
project(fitbench VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(FitbenchDependencies)
include(FitbenchIsa)

# Sanitizers for the whole build (tools/sanitize.sh): e.g. address,undefined.
# Every test runs under them; a report fails the test (no recovery).
set(FITBENCH_SANITIZE "" CACHE STRING "sanitizers for every target, e.g. address,undefined (empty: none)")
if(FITBENCH_SANITIZE)
  if(NOT FITBENCH_SANITIZE MATCHES "^[a-z,]+$")
    message(FATAL_ERROR "FITBENCH_SANITIZE: '${FITBENCH_SANITIZE}' is not a comma-separated list of sanitizers")
  endif()
  add_compile_options(-fsanitize=${FITBENCH_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${FITBENCH_SANITIZE})
  message(STATUS "fitbench sanitizers: ${FITBENCH_SANITIZE}")
endif()

# libFuzzer targets (tools/fuzz.sh): clang only; every target is instrumented for
# coverage and built with ASan and UBSan, the fuzz targets link libFuzzer's main.
option(FITBENCH_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(FITBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FITBENCH_FUZZ needs clang (CXX=clang++): libFuzzer is clang's")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for the project's own code only (third-party includes are SYSTEM).
add_library(fitbench_warnings INTERFACE)
target_compile_options(fitbench_warnings INTERFACE -Wall -Wextra -Wpedantic)
option(FITBENCH_WERROR "Treat warnings as errors" ON)
if(FITBENCH_WERROR)
  target_compile_options(fitbench_warnings INTERFACE -Werror)
endif()

# Absolute path of the source tree's data (URDFs, scene YAMLs) for the binaries.
set(FITBENCH_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

enable_testing()
add_subdirectory(common)
add_subdirectory(controllers)
add_subdirectory(meshes)
add_subdirectory(scenes)
add_subdirectory(bench)
add_subdirectory(tests)
if(FITBENCH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
include(FitbenchInstall)
