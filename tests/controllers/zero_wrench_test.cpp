// The paper's task-space laws on an analytic plant, in plain C++ (no Bullet): a
// 6-DOF rigid body with task inertia Λ, Λ ẍ = F_c' + F_ext + d, integrated exactly
// over each 1 ms cycle's substeps with the command held (zero-order hold).
#include <gtest/gtest.h>

#include <functional>

#include "fitbench/controllers/zero_wrench.h"
#include "task_plant.h"

namespace fitbench::controllers {
namespace {

using analytic::Plant;
using analytic::T;
using analytic::plantInertia;

ZeroWrenchConfig allRegulated(Observer obs) {
  ZeroWrenchConfig c;
  c.roles.fill(AxisRole::kRegulate);
  c.kp << 0.1, 0.1, 0.1, 0.5, 0.5, 0.5;
  c.kd << 0.01, 0.01, 0.01, 0.06, 0.06, 0.06;
  c.observer = obs;
  return c;
}

// Runs the law in closed loop with the plant; returns per-cycle d̂ and Λ ẍ.
struct LoopTrace {
  std::vector<Vector6> d_hat, Lxdd, F_ext;
};

LoopTrace closedLoop(Plant& p, ZeroWrenchLaw& law, int cycles) {
  auto diff = makeDifferentiator<6>(law.config().velocity_cutoff_hz, T);
  diff.reset(p.x, Vector6::Zero());
  law.reset(p.Fext(), Vector6::Zero());
  LoopTrace r;
  for (int k = 0; k < cycles; ++k) {
    const Vector6 F_ext = p.Fext();
    const Vector6& xdot = diff.step(p.x);  // first differentiator, from "encoders"
    const Vector6 F = law.step(F_ext, xdot, p.Lambda, Vector6::Zero());
    const Vector6 v0 = p.v;
    p.step(F);
    r.d_hat.push_back(law.disturbanceEstimate());
    r.Lxdd.push_back(p.Lambda * (p.v - v0) / T);
    r.F_ext.push_back(F_ext);
  }
  return r;
}

TEST(ZeroWrench, DwdobEstimateConvergesToTheDisturbance) {
  Plant p;
  p.d << 2.0, -1.5, 0.8, 0.05, -0.03, 0.02;
  ZeroWrenchLaw law(allRegulated(Observer::kDynamicWrench), T);
  const LoopTrace r = closedLoop(p, law, 2000);
  EXPECT_LT((r.d_hat.back() - p.d).norm(), 1e-3 * p.d.norm()) << r.d_hat.back().transpose();
  // With the disturbance cancelled the body no longer accelerates.
  EXPECT_LT(r.Lxdd.back().norm(), 1e-3 * p.d.norm());
}

// Under a known external wrench that accelerates the body (no disturbance), the
// CWDOB estimate is −Λẍ through Q, while DW-DOB's stays near zero. Observers run
// without feedback so both see the same motion.
TEST(ZeroWrench, CwdobSeesTheInertialTermDwdobDoesNot) {
  for (Observer obs : {Observer::kContactWrench, Observer::kDynamicWrench}) {
    Plant p;
    p.env = [t = 0.0](const Vector6&, const Vector6&) mutable {
      Vector6 f;
      f << 6, -4, 3, 0.1, 0.08, -0.05;
      t += T / 50;
      return Vector6(f * std::sin(2 * M_PI * 1.0 * t));
    };
    ZeroWrenchConfig c = allRegulated(obs);
    c.observer_feedback = false;
    ZeroWrenchLaw law(c, T);
    const LoopTrace r = closedLoop(p, law, 3000);
    auto q = makeLowPass<6>(c.q_cutoff_hz, T);
    double rms_L = 0, rms_dhat = 0, rms_cw_err = 0;
    for (std::size_t k = 0; k < r.Lxdd.size(); ++k) {
      const Vector6& Qminus = q.step(-r.Lxdd[k]);
      if (k < 1000) continue;
      rms_L += r.Lxdd[k].squaredNorm();
      rms_dhat += r.d_hat[k].squaredNorm();
      rms_cw_err += (r.d_hat[k] - Qminus).squaredNorm();
    }
    if (obs == Observer::kContactWrench) {
      EXPECT_GT(rms_dhat, 0.5 * rms_L) << "CWDOB must see the inertial reaction";
      EXPECT_LT(rms_cw_err, 0.05 * 0.05 * rms_L) << "CWDOB estimate = Q(−Λẍ)";
    } else {
      EXPECT_LT(rms_dhat, 0.05 * 0.05 * rms_L) << "DW-DOB must cancel the inertial reaction";
    }
  }
}

// In contact with a damped spring, a constant friction-like disturbance leaves
// PD with a steady wrench −d/(1 − K_P); either observer removes it. K_D = 0 here:
// through the spring's damping c the term −K_D Ḟ_ext contains K_D c ẍ, which
// lowers the apparent inertia by K_D c and, on the light rotational axes, makes it
// negative (unstable) for any c that would also outweigh the negative damping
// K_D k (see DerivativeTermInjectsEnergyOnASpring). The steady state does not
// depend on K_D.
TEST(ZeroWrench, ObserversRemoveTheSteadyStateWrenchOfAConstantDisturbance) {
  const Vector6 d = (Vector6() << 3.0, -2.0, 1.0, 0.05, -0.04, 0.03).finished();
  for (Observer obs : {Observer::kNone, Observer::kContactWrench, Observer::kDynamicWrench}) {
    Plant p;
    p.d = d;
    const Vector6 k_env = (Vector6() << 2000, 2000, 2000, 20, 20, 20).finished();
    const Vector6 c_env = (Vector6() << 200, 200, 200, 5.0, 5.0, 5.0).finished();
    p.env = [k_env, c_env](const Vector6& x, const Vector6& v) {
      return Vector6(-k_env.cwiseProduct(x) - c_env.cwiseProduct(v));
    };
    ZeroWrenchConfig c = allRegulated(obs);
    c.kd.setZero();
    ZeroWrenchLaw law(c, T);
    const LoopTrace r = closedLoop(p, law, 5000);
    const Vector6 F_ss = r.F_ext.back();
    if (obs == Observer::kNone) {
      const Vector6 expected = -d.cwiseQuotient(Vector6::Ones() - c.kp);
      EXPECT_LT((F_ss - expected).norm(), 1e-3 * expected.norm()) << F_ss.transpose();
    } else {
      EXPECT_LT(F_ss.norm(), 1e-3 * d.norm()) << static_cast<int>(obs) << ": " << F_ss.transpose();
    }
  }
}

// Paper assumption (i): PD with 0 ⪯ K_P ⪯ I keeps the port passive. The body starts
// at rest against a pre-compressed spring; ρ = ΔS − E_port (true velocities).
double maxPassivityResidual(const Vector6& kp, const Vector6& kd, double* storage_scale) {
  Plant p;
  const Vector6 k_env = (Vector6() << 3000, 3000, 3000, 30, 30, 30).finished();
  p.x << 1e-3, -1e-3, 1e-3, 0.01, -0.01, 0.01;
  p.env = [k_env](const Vector6& x, const Vector6&) { return Vector6(-k_env.cwiseProduct(x)); };
  ZeroWrenchConfig c = allRegulated(Observer::kNone);
  c.kp = kp;
  c.kd = kd;
  ZeroWrenchLaw law(c, T);
  auto diff = makeDifferentiator<6>(c.velocity_cutoff_hz, T);
  diff.reset(p.x, Vector6::Zero());
  law.reset(p.Fext(), Vector6::Zero());
  double rho_max = -1e300, s_max = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vector6 F = law.step(p.Fext(), diff.step(p.x), p.Lambda, Vector6::Zero());
    p.step(F);
    rho_max = std::max(rho_max, p.rho);
    s_max = std::max(s_max, std::abs(p.E_port));
    if (!p.x.allFinite() || p.x.norm() > 1.0) break;  // diverged: certainly not passive
  }
  *storage_scale = s_max;
  return rho_max;
}

TEST(ZeroWrench, PdWithKpInsideUnitIntervalIsPassiveOnASpring) {
  for (double kp : {0.0, 0.1, 0.5, 1.0}) {
    double scale = 0;
    const double rho = maxPassivityResidual(Vector6::Constant(kp), Vector6::Zero(), &scale);
    // The zero-order hold of the 1 kHz command leaks O(dt) energy.
    EXPECT_LE(rho, 1e-2 * scale + 1e-12) << "K_P = " << kp << ", port energy scale " << scale;
  }
}

TEST(ZeroWrench, GainSetBOnTheMomentAxesIsNotPassive) {
  double scale = 0;
  const Vector6 kp_b = (Vector6() << 1, 1, 1, 5, 5, 5).finished();
  const double rho = maxPassivityResidual(kp_b, Vector6::Zero(), &scale);
  EXPECT_GT(rho, 0.1 * scale) << "scale " << scale;
}

// Not an assumption of the paper but a fact of its sign convention: on a spring
// F_ext = −kx, the term −K_D Ḟ_ext = K_D k ẋ pushes along the velocity (negative
// damping), so K_D > 0 alone injects energy.
TEST(ZeroWrench, DerivativeTermInjectsEnergyOnASpring) {
  double scale = 0;
  const Vector6 kd = (Vector6() << 0.01, 0.01, 0.01, 0.06, 0.06, 0.06).finished();
  const double rho = maxPassivityResidual(Vector6::Zero(), kd, &scale);
  EXPECT_GT(rho, 0.05 * scale) << "scale " << scale;
}

// A rate axis (screw driving): the yaw velocity settles at the commanded rate in
// free space; against a resisting torque beyond the limit, the applied torque is
// the limit (a clutch), and the axis stalls.
TEST(ZeroWrench, RateAxisTracksItsVelocityAndClampsItsWrench) {
  ZeroWrenchConfig c = allRegulated(Observer::kNone);
  c.roles[5] = AxisRole::kRate;
  c.rate(5) = 3.0;        // rad/s
  c.rate_gain(5) = 0.5;   // N m s/rad: time constant Λ_zz / gain = 40 ms
  c.rate_limit(5) = 0.4;  // N m
  ZeroWrenchLaw law(c, T);
  Plant free;
  closedLoop(free, law, 1000);
  EXPECT_NEAR(free.v(5), 3.0, 0.03);
  Plant loaded;  // a friction-like resisting torque of 1 N m > limit
  loaded.env = [](const Vector6&, const Vector6& v) {
    Vector6 F = Vector6::Zero();
    F(5) = -1.0 * std::tanh(v(5) / 1e-3);
    return F;
  };
  ZeroWrenchLaw law2(c, T);
  closedLoop(loaded, law2, 500);
  EXPECT_NEAR(law2.wrenchCommand()(5), 0.4, 1e-9);
  EXPECT_LT(std::abs(loaded.v(5)), 0.05);
}

TEST(ZeroWrench, BadConfigurationIsRejected) {
  auto expectRejected = [](ZeroWrenchConfig c, const std::string& field) {
    try {
      ZeroWrenchLaw law(c, T);
      ADD_FAILURE() << field << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  ZeroWrenchConfig c;
  c.q_cutoff_hz = -15;
  expectRejected(c, "q_cutoff_hz");
  c = ZeroWrenchConfig{};
  c.kp(0) = std::nan("");
  expectRejected(c, "kp");
  c = ZeroWrenchConfig{};
  c.kd(3) = -0.1;
  expectRejected(c, "kd");
  c = ZeroWrenchConfig{};
  c.velocity_cutoff_hz = 900;  // above Nyquist at 1 kHz
  expectRejected(c, "velocity_cutoff_hz");
  c = ZeroWrenchConfig{};
  c.pd_sign = 0.5;
  expectRejected(c, "pd_sign");
  c = ZeroWrenchConfig{};
  c.observer_sign = -2;
  expectRejected(c, "observer_sign");
  EXPECT_THROW(parseAxisRole("comply", "roles[2]"), ConfigError);
}

// The PD and the observers read F_ext each with their own sign: a constant wrench
// on x gives the PD's −pd_sign K_P F and the CWDOB's estimate Q(−observer_sign F −
// F_c') → −observer_sign F − F_c (estimate only: F_c' = F_c).
TEST(ZeroWrench, PdAndObserverReadTheWrenchWithTheirOwnSigns) {
  const Vector6 F = (Vector6() << 2.0, 0, 0, 0, 0, 0).finished();
  for (double pd : {1.0, -1.0})
    for (double obs : {1.0, -1.0}) {
      ZeroWrenchConfig c = allRegulated(Observer::kContactWrench);
      c.observer_feedback = false;
      c.pd_sign = pd;
      c.observer_sign = obs;
      ZeroWrenchLaw law(c, T);
      law.reset(F, Vector6::Zero());
      for (int k = 0; k < 2000; ++k) law.step(F, Vector6::Zero(), plantInertia(), Vector6::Zero());
      const double F_c = -pd * c.kp(0) * F(0);
      EXPECT_NEAR(law.wrenchCommand()(0), F_c, 1e-9) << pd << " " << obs;
      EXPECT_NEAR(law.disturbanceEstimate()(0), -obs * F(0) - F_c, 1e-6) << pd << " " << obs;
    }
}

}  // namespace
}  // namespace fitbench::controllers
