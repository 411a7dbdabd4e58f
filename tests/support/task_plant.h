// An analytic plant for task-space laws, in plain C++ (no Bullet): a 6-DOF rigid
// body with task inertia Λ, Λ ẍ = F_c' + F_ext + d, integrated over each 1 ms
// cycle's substeps with the command held (zero-order hold).
#pragma once

#include <Eigen/Cholesky>
#include <functional>

#include "fitbench/common/types.h"

namespace fitbench::controllers::analytic {

constexpr double T = 1e-3;

inline Matrix6 plantInertia() {
  Matrix6 L = Matrix6::Zero();
  L.diagonal() << 3.0, 3.5, 2.5, 0.05, 0.06, 0.02;
  L(0, 4) = L(4, 0) = 0.05;   // translation-rotation coupling, as at an offset TCP
  L(1, 3) = L(3, 1) = -0.04;
  return L;
}

struct Plant {
  Matrix6 Lambda = plantInertia();
  Vector6 x = Vector6::Zero(), v = Vector6::Zero();
  Vector6 d = Vector6::Zero();                               // disturbance
  std::function<Vector6(const Vector6&, const Vector6&)> env;  // F_ext(x, v)
  Eigen::LLT<Matrix6> llt{plantInertia()};
  int substeps = 50;
  // True port bookkeeping: E_port = ∫ F_extᵀ v dt (trapezoid per substep) and
  // ρ = ΔS − E_port with S = ½ vᵀ Λ v.
  double E_port = 0.0, S0 = -1.0, rho = 0.0;

  Vector6 Fext() const { return env ? env(x, v) : Vector6::Zero(); }
  double storage() const { return 0.5 * v.dot(Lambda * v); }
  // Velocity Verlet per substep, the command held over the cycle.
  void step(const Vector6& F_cmd) {
    if (S0 < 0) S0 = storage();
    const double h = T / substeps;
    for (int s = 0; s < substeps; ++s) {
      const Vector6 F0 = Fext();
      const double P0 = F0.dot(v);
      const Vector6 a0 = llt.solve(F_cmd + F0 + d);
      x += v * h + 0.5 * a0 * h * h;
      const Vector6 v_pred = v + a0 * h;
      const Vector6 F1 = env ? env(x, v_pred) : Vector6::Zero();
      v += 0.5 * (a0 + llt.solve(F_cmd + F1 + d)) * h;
      E_port += 0.5 * (P0 + F1.dot(v)) * h;
    }
    rho = (storage() - S0) - E_port;
  }
};

}  // namespace fitbench::controllers::analytic
