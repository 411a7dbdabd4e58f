// The robot model's quantities, separately and together, for both backends side
// by side (arg 0: recursive, the default; arg 1: KDL), and the simulated arm.
#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>

#include <fstream>
#include <sstream>

#include "fitbench/controllers/controller.h"
#include "fitbench/scenes/simulation.h"
#include "recursive_dynamics.h"  // white-box: the two kernels
#include "trajectory.h"

namespace {

using namespace fitbench;
using controllers::RobotModel;

struct Model {
  explicit Model(int backend) {
    controllers::RobotModelOptions o;
    o.backend = backend == 0 ? controllers::ModelBackend::kRecursive : controllers::ModelBackend::kKdl;
    model = std::make_unique<RobotModel>(RobotModel::fromUrdfFile(micro::pandaUrdf(), o));
    data = model->createData();
  }
  std::unique_ptr<RobotModel> model;
  std::unique_ptr<controllers::RobotModelData> data;
};

template <unsigned What>
void ModelQuantity(benchmark::State& state) {
  Model m(static_cast<int>(state.range(0)));
  const auto& traj = micro::trajectory();
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& s = traj[k++ & 1023];
    m.model->compute(s.q, s.qd, *m.data, What);
    benchmark::DoNotOptimize(m.data->M.data());
    benchmark::DoNotOptimize(m.data->J.data());
    benchmark::DoNotOptimize(m.data->Lambda.data());
    benchmark::ClobberMemory();
  }
  state.SetLabel(state.range(0) == 0 ? "recursive" : "kdl");
}

constexpr unsigned kMass = RobotModel::kMass, kJac = RobotModel::kJacobian, kJdot = RobotModel::kJdotQdot,
                   kGrav = RobotModel::kGravity, kCor = RobotModel::kCoriolis, kLam = RobotModel::kLambda,
                   kPose = RobotModel::kPoses, kAll = RobotModel::kAll;
BENCHMARK_TEMPLATE(ModelQuantity, kMass)->Name("Model/M")->Arg(0)->Arg(1);
BENCHMARK_TEMPLATE(ModelQuantity, kJac)->Name("Model/J")->Arg(0)->Arg(1);
BENCHMARK_TEMPLATE(ModelQuantity, kJdot)->Name("Model/JdotQdot")->Arg(0)->Arg(1);
BENCHMARK_TEMPLATE(ModelQuantity, kGrav)->Name("Model/g")->Arg(0)->Arg(1);
BENCHMARK_TEMPLATE(ModelQuantity, kCor)->Name("Model/c")->Arg(0)->Arg(1);
BENCHMARK_TEMPLATE(ModelQuantity, kPose)->Name("Model/poses")->Arg(0)->Arg(1);
BENCHMARK_TEMPLATE(ModelQuantity, kLam)->Name("Model/M+J+Lambda")->Arg(0)->Arg(1);
BENCHMARK_TEMPLATE(ModelQuantity, kAll)->Name("Model/all")->Arg(0)->Arg(1);

#if FITBENCH_RECURSIVE_LANES
// The recursive backend's two kernels side by side, every output (arg 0: one
// lane per joint, this build's; arg 1: the scalar kernel, the baseline ISA's).
void Kernel(benchmark::State& state) {
  std::ifstream in(micro::pandaUrdf());
  std::stringstream xml;
  xml << in.rdbuf();
  const controllers::RobotModelOptions o;
  const auto chain =
      controllers::detail::RecursiveChain::fromUrdf(xml.str(), o.base_link, o.tool_link, o.sensor_link, o.gravity_B);
  Matrix7 M;
  Vector7 c, g;
  Jacobian J;
  Vector6 Jdq;
  Isometry3 X_BT, X_BS;
  const controllers::detail::RecursiveOutput out{&M, &c, &g, &J, &Jdq, &X_BT, &X_BS};
  const auto& traj = micro::trajectory();
  std::size_t k = 0;
  const bool lanes = state.range(0) == 0;
  for (auto _ : state) {
    const auto& s = traj[k++ & 1023];
    if (lanes)
      controllers::detail::computeRecursiveLanes(chain, s.q, s.qd, out);
    else
      controllers::detail::computeRecursiveScalar(chain, s.q, s.qd, out);
    benchmark::DoNotOptimize(M.data());
    benchmark::DoNotOptimize(c.data());
    benchmark::ClobberMemory();
  }
  state.SetLabel(lanes ? "lanes" : "scalar");
}
BENCHMARK(Kernel)->Name("Model/kernel")->Arg(0)->Arg(1);
#endif

// Λ from given M and J: two Cholesky factorisations and solves.
void TaskSpaceInertia(benchmark::State& state) {
  const auto& models = micro::modelSamples();
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& m = models[k & 63];
    const Matrix6 L = controllers::taskSpaceInertia(m.M, m.J);
    benchmark::DoNotOptimize(L.data());
    ++k;
  }
}
BENCHMARK(TaskSpaceInertia)->Name("Model/Lambda_from_M_J");

// One 1 ms control cycle of the simulated arm in free space (joint PD hold).
void ArmCycle(benchmark::State& state) {
  scenes::SimulationConfig cfg;
  cfg.arm.urdf_path = micro::pandaUrdf();
  cfg.loop.substeps = static_cast<int>(state.range(0));
  scenes::Simulation sim(cfg);
  auto ctrl = controllers::ControllerRegistry::instance().create("joint_pd", {}, sim.controllerModel(), 1e-3);
  sim.start(*ctrl);
  for (auto _ : state) sim.cycle(*ctrl);
  state.counters["rtf"] = benchmark::Counter(1e-3 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(ArmCycle)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMicrosecond);

}  // namespace

namespace {

// The previous Λ, kept here to measure the fixed-size one against it in one run:
// Eigen's LLT on M, a 6-column solve, J times it, LLT on that, solve for I.
void TaskSpaceInertiaEigenLlt(benchmark::State& state) {
  using namespace fitbench::controllers;
  const auto& models = fitbench::micro::modelSamples();
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& m = models[k & 63];
    const Eigen::LLT<Matrix7> llt_M(m.M);
    const Eigen::Matrix<double, kNumJoints, 6> Minv_Jt = llt_M.solve(m.J.transpose());
    const Matrix6 A = m.J * Minv_Jt;
    const Matrix6 L = Eigen::LLT<Matrix6>(A).solve(Matrix6::Identity());
    benchmark::DoNotOptimize(L.data());
    benchmark::DoNotOptimize(Minv_Jt.data());
    ++k;
  }
}
BENCHMARK(TaskSpaceInertiaEigenLlt)->Name("Model/Lambda_from_M_J_eigen_llt");

}  // namespace
