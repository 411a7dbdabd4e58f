// Microbenchmarks of the robot model and the simulated arm (Google Benchmark).
// Run: build/fitbench_microbench --benchmark_repetitions=9 --benchmark_format=json
#include <benchmark/benchmark.h>

#include "fitbench/common/random.h"
#include "fitbench/controllers/robot_model.h"
#include "fitbench/scenes/simulation.h"

namespace {

using namespace fitbench;

std::string urdf() { return std::string(FITBENCH_DATA_DIR) + "/scenes/robots/panda_ft.urdf"; }

struct ModelFixture : benchmark::Fixture {
  void SetUp(const benchmark::State&) override {
    model = std::make_unique<controllers::RobotModel>(controllers::RobotModel::fromUrdfFile(urdf()));
    data = model->createData();
    Rng rng(7);
    const auto& lim = model->limits();
    for (int k = 0; k < 64; ++k) {
      controllers::Vector7 q, qd;
      for (int i = 0; i < 7; ++i) {
        q(i) = rng.uniform(lim.q_min_rad(i), lim.q_max_rad(i));
        qd(i) = rng.uniform(-1, 1);
      }
      qs.push_back(q);
      qds.push_back(qd);
    }
  }
  std::unique_ptr<controllers::RobotModel> model;
  std::unique_ptr<controllers::RobotModelData> data;
  std::vector<controllers::Vector7> qs, qds;
};

// M, c, g, J, J̇q̇, both poses and Λ: everything a task-space controller needs.
BENCHMARK_F(ModelFixture, AllModelQuantities)(benchmark::State& state) {
  std::size_t k = 0;
  for (auto _ : state) {
    model->compute(qs[k % qs.size()], qds[k % qs.size()], *data);
    benchmark::DoNotOptimize(data->Lambda.data());
    ++k;
  }
}

// M + J + Λ: the quantities DW-DOB's nominal model needs each cycle.
BENCHMARK_F(ModelFixture, MassJacobianLambda)(benchmark::State& state) {
  std::size_t k = 0;
  for (auto _ : state) {
    model->compute(qs[k % qs.size()], qds[k % qs.size()], *data, controllers::RobotModel::kLambda);
    benchmark::DoNotOptimize(data->Lambda.data());
    ++k;
  }
}

BENCHMARK_F(ModelFixture, JdotQdotOnly)(benchmark::State& state) {
  std::size_t k = 0;
  for (auto _ : state) {
    model->compute(qs[k % qs.size()], qds[k % qs.size()], *data, controllers::RobotModel::kJdotQdot);
    benchmark::DoNotOptimize(data->Jdot_qdot.data());
    ++k;
  }
}

BENCHMARK_F(ModelFixture, TaskSpaceInertiaOnly)(benchmark::State& state) {
  model->compute(qs[0], qds[0], *data);
  for (auto _ : state) {
    controllers::Matrix6 L = controllers::taskSpaceInertia(data->M, data->J);
    benchmark::DoNotOptimize(L.data());
  }
}

// One 1 ms control cycle of the simulated arm in free space (joint PD hold).
void ArmCycle(benchmark::State& state) {
  scenes::SimulationConfig cfg;
  cfg.arm.urdf_path = urdf();
  cfg.loop.substeps = static_cast<int>(state.range(0));
  scenes::Simulation sim(cfg);
  auto ctrl = controllers::ControllerRegistry::instance().create("joint_pd", {}, sim.controllerModel(), 1e-3);
  sim.start(*ctrl);
  for (auto _ : state) sim.cycle(*ctrl);
  state.counters["rtf"] = benchmark::Counter(1e-3 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(ArmCycle)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
