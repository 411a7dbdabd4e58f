# fitbench::bench — episodes and metrics (library), the CLI, and the Google
# Benchmark microbenchmarks.
add_library(fitbench_bench src/episode.cpp)
add_library(fitbench::bench ALIAS fitbench_bench)
target_include_directories(fitbench_bench PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(fitbench_bench PUBLIC fitbench::scenes PRIVATE fitbench_warnings)

add_executable(fitbench src/main.cpp)
target_link_libraries(fitbench PRIVATE fitbench::bench fitbench::scenes fitbench::controllers fitbench::meshes
                      CLI11::CLI11 fitbench_warnings)
set_target_properties(fitbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_executable(fitbench_microbench microbench/model_bench.cpp microbench/parts_bench.cpp)
target_link_libraries(fitbench_microbench PRIVATE fitbench::scenes fitbench::controllers benchmark::benchmark
                      fitbench_warnings)
set_target_properties(fitbench_microbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Side-by-side comparison with stock Bullet contact (not a test; prints a table).
add_executable(fitbench_stock_baseline src/stock_baseline.cpp)
target_link_libraries(fitbench_stock_baseline PRIVATE fitbench::scenes fitbench_warnings)
set_target_properties(fitbench_stock_baseline PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
