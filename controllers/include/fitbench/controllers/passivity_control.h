// Time-domain passivity control (B. Hannaford and J.-H. Ryu, "Time-Domain
// Passivity Control of Haptic Interfaces", IEEE Trans. Robot. Autom. 18(1), 2002)
// around any task-space law: a passivity observer of the law's network and a
// passivity controller, a variable damper, per task axis. With F_n = F − F_src
// the inner law's wrench without its set-point source (the feed: the operator's
// intent, outside the observed network; task_space.h, sourceWrench):
//   W_i(n) = E_i(n−1) − F_n,i(n) ẋ_i(n) T            (energy the network absorbed)
//   α_i(n) = −W_i / (T ẋ_i²) if W_i < 0, else 0       (clipped to alpha_max_i)
//   F_i = F_inner,i − α_i ẋ_i,   E_i(n) = W_i + α_i ẋ_i² T  (≥ 0 unless clipped)
// The damper dissipates exactly the energy the observer saw generated, so the
// observed energy stays non-negative. Its force α ẋ = −W / (T ẋ) is computed as
// such, so that a vanishing velocity cannot overflow it.
#pragma once

#include "fitbench/controllers/task_space.h"

namespace fitbench::controllers {

class PassivityControlLaw final : public TaskSpaceLaw {
 public:
  // alpha_max: the damper's limit [N s/m, N m s/rad] (∞: none; 0: observer only).
  PassivityControlLaw(std::unique_ptr<TaskSpaceLaw> inner, const Vector6& alpha_max);
  void reset(const TaskState& first) override;
  const Vector6& step(const TaskState& s) noexcept override;
  const Vector6& sourceWrench() const override { return inner_->sourceWrench(); }
  const Vector6& disturbanceEstimate() const override { return inner_->disturbanceEstimate(); }

  const Vector6& observedEnergy() const { return E_; }  // [J] per axis
  const Vector6& damping() const { return alpha_; }     // the damper this cycle

  bool aimsAtHole() const override { return inner_->aimsAtHole(); }

 private:
  std::unique_ptr<TaskSpaceLaw> inner_;
  Vector6 alpha_max_;
  Vector6 E_ = Vector6::Zero(), alpha_ = Vector6::Zero(), F_ = Vector6::Zero();
};

}  // namespace fitbench::controllers
