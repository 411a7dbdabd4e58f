// Whole episodes, one per part family, as benchmarks: the wall time of a fixed
// stretch of simulated time, and its real-time factor (counter `rtf`). The
// configurations are the physics references of each family: the scripted
// driver on the rigid robot, no seating phase.
#include <benchmark/benchmark.h>

#include "fitbench/bench/episode.h"
#include "fitbench/scenes/scene_file.h"

namespace {

using namespace fitbench;

void Episode(benchmark::State& state, const char* scene, double sim_s, double push_N) {
  bench::EpisodeOptions o;
  o.scene = scene;
  o.controller = "scripted";
  o.params.set("push_N", push_N);
  o.set = {scenes::parseSceneOverride("compliance=rigid")};
  o.settle_s = 0;
  o.time_limit_s = sim_s;
  o.rules.stuck_window_s = 2 * sim_s;  // runs the whole stretch
  double sim = 0, wall = 0;
  for (auto _ : state) {
    const bench::EpisodeResult r = bench::runEpisode(o);
    sim += r.sim_time_s;
    wall += r.wall_time_s;
    benchmark::DoNotOptimize(r.depth_m);
  }
  state.counters["rtf"] = wall > 0 ? sim / wall : 0;
  state.counters["sim_s"] = benchmark::Counter(sim, benchmark::Counter::kAvgIterations);
}
BENCHMARK_CAPTURE(Episode, insertion_h7h6_20mm, "peg_in_hole_physics", 0.5, 20.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Episode, connector_rj45, "connector_rj45", 0.3, 10.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Episode, screw_m6, "screw_m6", 0.3, 5.0)->Unit(benchmark::kMillisecond);

}  // namespace
