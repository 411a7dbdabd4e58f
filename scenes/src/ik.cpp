#include "fitbench/scenes/ik.h"

#include <Eigen/Cholesky>
#include <stdexcept>

namespace fitbench::scenes {

using namespace controllers;

Vector7 solveIk(const RobotModel& model, const Isometry3& X_des, const Vector7& q_seed) {
  auto data = model.createData();
  const JointLimits& lim = model.limits();
  Vector7 q = q_seed;
  for (int it = 0; it < 500; ++it) {
    model.compute(q, Vector7::Zero(), *data, RobotModel::kPoses | RobotModel::kJacobian);
    Vector6 e;
    e.head<3>() = X_des.translation() - data->X_BT.translation();
    const Eigen::AngleAxisd aa(X_des.linear() * data->X_BT.linear().transpose());
    e.tail<3>() = aa.angle() * aa.axis();
    if (e.head<3>().norm() < 1e-10 && e.tail<3>().norm() < 1e-10) return q;
    const Jacobian& J = data->J;
    const double lambda2 = 1e-6;
    const Matrix6 JJt = J * J.transpose() + lambda2 * Matrix6::Identity();
    const Eigen::Matrix<double, 7, 6> Jpinv = J.transpose() * JJt.ldlt().solve(Matrix6::Identity());
    const Matrix7 N = Matrix7::Identity() - Jpinv * J;
    // Pull towards the seed posture first; then converge on the task alone
    // (damping leaves the projector inexact, and the pull would fight the task).
    Vector7 dq = Jpinv * e + (it < 100 ? Vector7(N * (0.1 * (q_seed - q))) : Vector7::Zero());
    const double step = dq.norm();
    if (step > 0.2) dq *= 0.2 / step;
    q = (q + dq).cwiseMax(lim.q_min_rad).cwiseMin(lim.q_max_rad);
  }
  model.compute(q, Vector7::Zero(), *data, RobotModel::kPoses);
  const double err = (X_des.translation() - data->X_BT.translation()).norm() +
                     Eigen::AngleAxisd(X_des.linear() * data->X_BT.linear().transpose()).angle();
  if (err < 1e-9) return q;
  throw std::runtime_error("inverse kinematics: no configuration reaches the requested tool pose (residual " +
                           std::to_string(err) + " m)");
}

}  // namespace fitbench::scenes
