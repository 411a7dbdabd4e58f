# fitbench::bench — the CLI (suite runner) and the Google Benchmark microbenchmarks.
add_executable(fitbench src/main.cpp)
target_link_libraries(fitbench PRIVATE fitbench::scenes fitbench::controllers fitbench::meshes CLI11::CLI11
                      fitbench_warnings)
set_target_properties(fitbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_executable(fitbench_microbench microbench/model_bench.cpp microbench/parts_bench.cpp)
target_link_libraries(fitbench_microbench PRIVATE fitbench::scenes fitbench::controllers benchmark::benchmark
                      fitbench_warnings)
set_target_properties(fitbench_microbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
