// fitbench_micro: Google Benchmark microbenchmarks of filters, observers, the
// robot model, whole control cycles and the contact geometry (docs/latency.md).
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
