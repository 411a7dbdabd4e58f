// Task-space zero-wrench control (Choi, Jeong, Oh, "Zero Wrench Control via Wrench
// Disturbance Observer", sections III–IV): the paper's PD, CWDOB and DW-DOB laws.
//
// Task frame K: origin at the tool centre point T, axes of the base B (default) or
// of the tool T. Task axes in order [Fx, Fy, Fz, Tx, Ty, Tz]; each has a role:
//   regulate  F_c,i = −K_P,i F_ext,i − K_D,i Ḟ_ext,i          (paper eq. PD input)
//   feed      F_c,i = feed_i (a constant wrench, e.g. −20 N along z)
//   hold      F_c,i = K_h,i e_i − D_h,i ẋ_i  (stiffness/damping about the pose at reset)
//   rate      F_c,i = clamp(D_r,i (v_i − ẋ_i), ±limit_i)  (a commanded velocity, e.g.
//             turning a screw about z, with a wrench limit: a driver's torque clutch)
// F_ext is the wrench the environment exerts on the robot (the paper's sign: the
// task dynamics are F = Λẍ + μ − F_ext). Ḟ_ext comes from a filtered
// differentiator H(s) = ωs/(s+ω). The PD and the observers each read F_ext with
// their own sign (pd_sign, observer_sign; wrench_sign sets both): +1 is the
// environment's wrench on the robot, −1 the robot's on the environment. The
// passivity monitor always takes the physical +1.
//
// Observers act on the regulated axes and subtract their estimate from the command,
// F_c' = F_c − d̂ (F_c' is what is applied):
//   CWDOB  d̂ = Q(s) (−F_ext − F_c')                          (paper eq. CWDOB_dhat)
//   DW-DOB r̃ = Λ̂ ẍ − L(s) F_ext − L(s) F_c',  d̂ = Q(s) r̃     (paper eq. DW-DOB dhat)
// with ẍ from encoder positions through two filtered differentiators: q̇ = H₁(q)
// (joint space), ẋ = J q̇, ẍ = H₂(ẋ); L(s) = Q₁(s) Q₂(s) is their composite, applied
// to the wrench paths to align phases. The F_c' entering the residual is the
// command applied in the previous cycle — the one that produced the measured
// motion — so there is no algebraic loop.
//
// The task wrench maps to joint torques through the task-space layer
// (task_space.h): τ = Jᵀ (F_c' − Λ J̇q̇) + g + c + Nᵀ τ₀.
#pragma once

#include <array>

#include "fitbench/controllers/controller.h"
#include "fitbench/controllers/filters.h"
#include "fitbench/controllers/task_space.h"

namespace fitbench::controllers {

enum class AxisRole { kRegulate, kFeed, kHold, kRate };
enum class Observer { kNone, kContactWrench, kDynamicWrench };

struct ZeroWrenchConfig {
  std::array<AxisRole, 6> roles = {AxisRole::kRegulate, AxisRole::kRegulate, AxisRole::kFeed,
                                   AxisRole::kRegulate, AxisRole::kRegulate, AxisRole::kHold};
  Vector6 kp = (Vector6() << 0.1, 0.1, 0, 0.5, 0.5, 0).finished();    // [-] on regulated axes
  Vector6 kd = (Vector6() << 0.01, 0.01, 0, 0.06, 0.06, 0).finished(); // [s]
  Vector6 feed = (Vector6() << 0, 0, -20, 0, 0, 0).finished();        // [N,N,N,Nm,Nm,Nm]
  Vector6 hold_stiffness = (Vector6() << 500, 500, 500, 5, 5, 5).finished();   // [N/m, Nm/rad]
  Vector6 hold_damping = (Vector6() << 50, 50, 50, 0.5, 0.5, 0.5).finished();  // [Ns/m, Nms/rad]
  Vector6 rate = Vector6::Zero();                                               // [m/s, rad/s] on rate axes
  Vector6 rate_gain = (Vector6() << 200, 200, 200, 2, 2, 2).finished();       // [Ns/m, Nms/rad]
  Vector6 rate_limit = (Vector6() << 20, 20, 20, 1, 1, 1).finished();         // [N, Nm]
  Observer observer = Observer::kNone;
  bool observer_feedback = true;     // false: estimate only (analysis), do not subtract d̂
  double q_cutoff_hz = 15.0;         // Q(s)
  double velocity_cutoff_hz = 100.0; // H₁: encoders -> q̇
  double accel_cutoff_hz = 15.0;     // H₂: ẋ -> ẍ
  double fdot_cutoff_hz = 15.0;      // H for Ḟ_ext
  double pd_sign = 1.0;        // F_ext as the PD reads it: +1 the wrench on the robot, −1 the robot's
  double observer_sign = 1.0;  // F_ext as the observers read it (same convention)
};

// The task-space law alone (no robot): wrench, velocity and Λ̂ in, applied wrench
// out. Used by the controllers below and directly by analytic-plant tests.
class ZeroWrenchLaw {
 public:
  ZeroWrenchLaw(const ZeroWrenchConfig& config, double period_s);  // throws ConfigError
  // xdot_K from the first differentiator; hold_error_K = pose error (ref − actual)
  // on hold axes. Returns the applied task wrench F_c'.
  const Vector6& step(const Vector6& F_ext_K, const Vector6& xdot_K, const Matrix6& Lambda_hat_K,
                      const Vector6& hold_error_K);
  void reset(const Vector6& F_ext_K, const Vector6& xdot_K);

  const ZeroWrenchConfig& config() const { return cfg_; }
  const Vector6& disturbanceEstimate() const { return d_hat_; }
  const Vector6& acceleration() const { return xddot_; }
  const Vector6& wrenchCommand() const { return F_applied_; }

 private:
  ZeroWrenchConfig cfg_;
  Vector6 regulate_mask_ = Vector6::Zero();
  FirstOrderFilter<6> fdot_, accel_, q_filter_, l1_ext_, l2_ext_, l1_cmd_, l2_cmd_;
  Vector6 d_hat_ = Vector6::Zero(), xddot_ = Vector6::Zero(), F_applied_ = Vector6::Zero();
};

// ZeroWrenchLaw as a TaskSpaceLaw (the hold error is the layer's pose error). Its
// source wrench is the command on feed axes.
class ZeroWrenchTaskLaw final : public TaskSpaceLaw {
 public:
  ZeroWrenchTaskLaw(const ZeroWrenchConfig& config, double period_s);
  void reset(const TaskState& first) override;
  const Vector6& step(const TaskState& s) noexcept override;
  const Vector6& sourceWrench() const override { return source_; }
  const Vector6& disturbanceEstimate() const override { return law_.disturbanceEstimate(); }
  const ZeroWrenchLaw& law() const { return law_; }

 private:
  ZeroWrenchLaw law_;
  Vector6 feed_mask_ = Vector6::Zero(), source_ = Vector6::Zero();
};

// Parses a role name ("regulate", "feed", "hold"); throws ConfigError naming `field`.
AxisRole parseAxisRole(const std::string& text, const std::string& field);

// The laws' parameters (rows and reader over `c`; the observer is the law's, not
// a parameter), for a law that extends a zero-wrench law.
const ParamRows<ZeroWrenchConfig>& zeroWrenchParamRows();
ZeroWrenchConfig zeroWrenchConfigFrom(const Params& p, ZeroWrenchConfig c);

}  // namespace fitbench::controllers
