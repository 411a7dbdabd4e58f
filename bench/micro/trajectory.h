// Inputs for the microbenchmarks: a precomputed trajectory of arm states and
// wrenches, so consecutive iterations see different values and nothing folds
// into a constant.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "fitbench/common/random.h"
#include "fitbench/controllers/controller.h"
#include "fitbench/controllers/robot_model.h"

namespace fitbench::micro {

inline std::string pandaUrdf() { return std::string(FITBENCH_DATA_DIR) + "/scenes/robots/panda_ft.urdf"; }

struct State {
  Vector7 q, qd;
  Vector6 F_ext_S;
};

// 1024 samples at 1 kHz of a smooth motion around the peg-in-hole start pose:
// each joint ±0.3 rad at its own frequency, wrenches of up to ~20 N / 2 N m.
inline const std::vector<State>& trajectory() {
  static const std::vector<State> states = [] {
    std::vector<State> s(1024);
    const Vector7 q0 = (Vector7() << -2.136, 0.2, 0, -2.0, 0, 2.2, -1.35).finished();
    Rng rng(5);
    double f[7], ph[7];
    for (int i = 0; i < 7; ++i) {
      f[i] = rng.uniform(0.2, 2.0);
      ph[i] = rng.uniform(0.0, 6.28);
    }
    for (std::size_t k = 0; k < s.size(); ++k) {
      const double t = 1e-3 * k;
      for (int i = 0; i < 7; ++i) {
        const double w = 2 * M_PI * f[i];
        s[k].q(i) = q0(i) + 0.3 * std::sin(w * t + ph[i]);
        s[k].qd(i) = 0.3 * w * std::cos(w * t + ph[i]);
      }
      for (int i = 0; i < 6; ++i) s[k].F_ext_S(i) = (i < 3 ? 20.0 : 2.0) * std::sin(3.0 * t + i) + rng.normal() * 0.1;
    }
    return s;
  }();
  return states;
}

// The recursive model's quantities at the first 64 states, computed once, for
// benchmarks of stages that take them as inputs (Λ, the law, the null space).
struct ModelSample {
  Matrix7 M;
  Jacobian J;
  Matrix6 Lambda;
  Eigen::Matrix<double, kNumJoints, 6> Minv_Jt;
};
inline const std::vector<ModelSample>& modelSamples() {
  static const std::vector<ModelSample> samples = [] {
    const auto model = controllers::RobotModel::fromUrdfFile(pandaUrdf());
    auto d = model.createData();
    std::vector<ModelSample> out;
    for (std::size_t k = 0; k < 64; ++k) {
      model.compute(trajectory()[k].q, trajectory()[k].qd, *d);
      out.push_back({d->M, d->J, d->Lambda, d->Minv_Jt});
    }
    return out;
  }();
  return samples;
}

}  // namespace fitbench::micro
