# Instruction set of the project's own code (Debian's libraries are untouched).
# A control cycle on the recursive model takes ~35 % fewer instructions with
# AVX2's three-operand forms and FMA (x86-64-v3) than with the x86-64 baseline's
# SSE2 (callgrind; docs/latency.md). The suite is built where it runs, so
# `auto` uses x86-64-v3 when this machine supports it. Results differ between ISA
# levels by rounding, so the level is part of the code version in every key.
set(FITBENCH_ISA "auto" CACHE STRING "ISA of fitbench's code: auto, x86-64-v3 or baseline")
set_property(CACHE FITBENCH_ISA PROPERTY STRINGS auto x86-64-v3 baseline)
if(NOT FITBENCH_ISA MATCHES "^(auto|x86-64-v3|baseline)$")
  message(FATAL_ERROR "FITBENCH_ISA: '${FITBENCH_ISA}' is not one of auto, x86-64-v3, baseline")
endif()

set(FITBENCH_ISA_LEVEL baseline)
if(FITBENCH_ISA STREQUAL "x86-64-v3")
  set(FITBENCH_ISA_LEVEL x86-64-v3)
elseif(FITBENCH_ISA STREQUAL "auto" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=x86-64-v3 FITBENCH_HAVE_MARCH_V3)
  if(FITBENCH_HAVE_MARCH_V3)
    try_run(_fitbench_v3_run _fitbench_v3_compile ${CMAKE_BINARY_DIR}/isa_probe
            ${CMAKE_CURRENT_LIST_DIR}/probes/cpu_x86_64_v3.cpp)
    if(_fitbench_v3_compile AND _fitbench_v3_run EQUAL 0)
      set(FITBENCH_ISA_LEVEL x86-64-v3)
    endif()
  endif()
endif()

if(FITBENCH_ISA_LEVEL STREQUAL "x86-64-v3")
  add_compile_options(-march=x86-64-v3)
  # Keep Eigen's ABI that of the baseline build: KDL (a Debian binary) passes
  # Eigen objects allocated with 16-byte alignment, and AVX would assume 32.
  add_compile_definitions(EIGEN_MAX_ALIGN_BYTES=16)
  # GCC 12 misreads Eigen's unaligned AVX loads of 3-vectors as out of bounds.
  add_compile_options(-Wno-array-bounds -Wno-stringop-overflow)
endif()
message(STATUS "fitbench ISA: ${FITBENCH_ISA_LEVEL} (FITBENCH_ISA=${FITBENCH_ISA})")
