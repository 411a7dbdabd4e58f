# libFuzzer targets (clang; configured by tools/fuzz.sh with -DFITBENCH_FUZZ=ON).
foreach(target fit override scene suite urdf)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE fitbench::bench fitbench::scenes fitbench::controllers fitbench::meshes)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endforeach()
