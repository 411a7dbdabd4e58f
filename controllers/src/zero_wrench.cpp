#include "fitbench/controllers/zero_wrench.h"

#include <cmath>

#include <algorithm>

#include "builtin.h"

namespace fitbench::controllers {

AxisRole parseAxisRole(const std::string& text, const std::string& field) {
  if (text == "regulate") return AxisRole::kRegulate;
  if (text == "feed") return AxisRole::kFeed;
  if (text == "hold") return AxisRole::kHold;
  if (text == "rate") return AxisRole::kRate;
  throw ConfigError("controller parameter '" + field + "': unknown axis role '" + text +
                    "' (expected regulate, feed, hold or rate)");
}

namespace {

FirstOrderCoefficients checkedLowPass(double hz, double T, const std::string& field) {
  checkCutoffParam(hz, T, field);
  return lowPassCoefficients(hz, T);
}

FirstOrderCoefficients checkedDifferentiator(double hz, double T, const std::string& field) {
  checkedLowPass(hz, T, field);
  return differentiatorCoefficients(hz, T);
}

void checkNonNegative(const Vector6& v, const std::string& field) {
  for (int i = 0; i < 6; ++i)
    if (!(v(i) >= 0.0) || !std::isfinite(v(i)))
      throw ConfigError("controller parameter '" + field + "[" + std::to_string(i) + "]': must be finite and >= 0, got " +
                        std::to_string(v(i)));
}

}  // namespace

ZeroWrenchLaw::ZeroWrenchLaw(const ZeroWrenchConfig& c, double T)
    : cfg_(c),
      fdot_(checkedDifferentiator(c.fdot_cutoff_hz, T, "fdot_cutoff_hz")),
      accel_(checkedDifferentiator(c.accel_cutoff_hz, T, "accel_cutoff_hz")),
      q_filter_(checkedLowPass(c.q_cutoff_hz, T, "q_cutoff_hz")),
      l1_ext_(checkedLowPass(c.velocity_cutoff_hz, T, "velocity_cutoff_hz")),
      l2_ext_(lowPassCoefficients(c.accel_cutoff_hz, T)),
      l1_cmd_(lowPassCoefficients(c.velocity_cutoff_hz, T)),
      l2_cmd_(lowPassCoefficients(c.accel_cutoff_hz, T)) {
  checkNonNegative(c.kp, "kp");
  checkNonNegative(c.kd, "kd");
  checkNonNegative(c.hold_stiffness, "hold_stiffness");
  checkNonNegative(c.rate_gain, "rate_gain");
  checkNonNegative(c.rate_limit, "rate_limit");
  if (!c.rate.allFinite()) throw ConfigError("controller parameter 'rate': values must be finite");
  checkNonNegative(c.hold_damping, "hold_damping");
  if (!c.feed.allFinite()) throw ConfigError("controller parameter 'feed': values must be finite");
  for (const auto& [value, field] : {std::pair{c.pd_sign, "pd_sign"}, std::pair{c.observer_sign, "observer_sign"}})
    if (value != 1.0 && value != -1.0)
      throw ConfigError(std::string("controller parameter '") + field + "': must be +1 or -1, got " + numberText(value));
  for (int i = 0; i < 6; ++i) regulate_mask_(i) = c.roles[i] == AxisRole::kRegulate ? 1.0 : 0.0;
  reset(Vector6::Zero(), Vector6::Zero());
}

void ZeroWrenchLaw::reset(const Vector6& F_ext, const Vector6& xdot) {
  fdot_.reset(cfg_.pd_sign * F_ext, Vector6::Zero());
  accel_.reset(xdot, Vector6::Zero());
  q_filter_.reset(Vector6::Zero(), Vector6::Zero());
  const Vector6 F_obs = cfg_.observer_sign * F_ext;
  l1_ext_.reset(F_obs, F_obs);
  l2_ext_.reset(F_obs, F_obs);
  l1_cmd_.reset(Vector6::Zero(), Vector6::Zero());
  l2_cmd_.reset(Vector6::Zero(), Vector6::Zero());
  d_hat_.setZero();
  xddot_.setZero();
  F_applied_.setZero();
}

const Vector6& ZeroWrenchLaw::step(const Vector6& F_ext_in, const Vector6& xdot, const Matrix6& Lambda_hat,
                                   const Vector6& hold_error) {
  const Vector6 F_ext = cfg_.pd_sign * F_ext_in, F_obs = cfg_.observer_sign * F_ext_in;
  const Vector6& Fdot = fdot_.step(F_ext);
  xddot_ = accel_.step(xdot);

  // Observer, from the command applied in the previous cycle.
  const Vector6& F_prev = F_applied_;
  switch (cfg_.observer) {
    case Observer::kNone:
      break;
    case Observer::kContactWrench:
      d_hat_ = q_filter_.step(-F_obs - F_prev);
      break;
    case Observer::kDynamicWrench: {
      const Vector6& LF_ext = l2_ext_.step(l1_ext_.step(F_obs));
      const Vector6& LF_cmd = l2_cmd_.step(l1_cmd_.step(F_prev));
      d_hat_ = q_filter_.step(Lambda_hat * xddot_ - LF_ext - LF_cmd);
      break;
    }
  }

  Vector6 F_c;
  for (int i = 0; i < 6; ++i) {
    switch (cfg_.roles[i]) {
      case AxisRole::kRegulate:
        F_c(i) = -cfg_.kp(i) * F_ext(i) - cfg_.kd(i) * Fdot(i);
        break;
      case AxisRole::kFeed:
        F_c(i) = cfg_.feed(i);
        break;
      case AxisRole::kHold:
        F_c(i) = cfg_.hold_stiffness(i) * hold_error(i) - cfg_.hold_damping(i) * xdot(i);
        break;
      case AxisRole::kRate:
        F_c(i) = std::clamp(cfg_.rate_gain(i) * (cfg_.rate(i) - xdot(i)), -cfg_.rate_limit(i), cfg_.rate_limit(i));
        break;
    }
  }
  if (cfg_.observer != Observer::kNone && cfg_.observer_feedback)
    F_applied_ = F_c - regulate_mask_.cwiseProduct(d_hat_);
  else
    F_applied_ = F_c;
  return F_applied_;
}

ZeroWrenchTaskLaw::ZeroWrenchTaskLaw(const ZeroWrenchConfig& c, double T) : law_(c, T) {
  for (int i = 0; i < 6; ++i) feed_mask_(i) = c.roles[i] == AxisRole::kFeed ? 1.0 : 0.0;
}

void ZeroWrenchTaskLaw::reset(const TaskState& first) {
  law_.reset(first.F_ext_K, Vector6::Zero());
  source_.setZero();
}

const Vector6& ZeroWrenchTaskLaw::step(const TaskState& s) noexcept {
  const Vector6& F = law_.step(s.F_ext_K, s.xdot_K, s.Lambda_K, s.error_K);
  source_ = feed_mask_.cwiseProduct(F);
  return F;
}

namespace {

const char* roleName(AxisRole r) {
  switch (r) {
    case AxisRole::kRegulate: return "regulate";
    case AxisRole::kFeed: return "feed";
    case AxisRole::kHold: return "hold";
    case AxisRole::kRate: return "rate";
  }
  return "?";
}

using C = ZeroWrenchConfig;

ParamRow<C> rolesRow() {
  return {"roles", "role of each task axis Fx,Fy,Fz,Tx,Ty,Tz",
          [](const C& c) {
            std::string t;
            for (int i = 0; i < 6; ++i) t += std::string(i ? "," : "") + roleName(c.roles[i]);
            return t;
          },
          [](const Params& p, C& c) {
            const std::string roles = p.string("roles", "");
            if (roles.empty()) return;
            std::size_t start = 0;
            for (int i = 0; i < 6; ++i) {
              const std::size_t end = roles.find(',', start);
              if ((end == std::string::npos) != (i == 5))
                throw ConfigError("controller parameter 'roles': expected 6 comma-separated roles, got '" + roles + "'");
              c.roles[i] = parseAxisRole(roles.substr(start, end == std::string::npos ? std::string::npos : end - start),
                                         "roles[" + std::to_string(i) + "]");
              start = end + 1;
            }
          }};
}

// A gain on the regulated axes: 6 values, or one per regulated axis in axis
// order (the roles are read first).
ParamRow<C> regulatedAxis(const std::string& key, Vector6 C::*member, const std::string& description) {
  return {key, description, [member](const C& c) { return axisText(c.*member); },
          [key, member](const Params& p, C& c) {
            const std::vector<double> v = p.vector(key, {});
            if (v.empty()) return;
            int n_reg = 0;
            for (auto r : c.roles) n_reg += r == AxisRole::kRegulate;
            if (v.size() == 6) {
              for (int i = 0; i < 6; ++i) (c.*member)(i) = v[i];
            } else if (static_cast<int>(v.size()) == n_reg) {
              int k = 0;
              for (int i = 0; i < 6; ++i)
                if (c.roles[i] == AxisRole::kRegulate) (c.*member)(i) = v[k++];
            } else {
              throw ConfigError("controller parameter '" + key + "': expected 6 values or one per regulated axis (" +
                                std::to_string(n_reg) + "), got " + std::to_string(v.size()));
            }
          }};
}

// wrench_sign sets both readings; pd_sign and observer_sign (read after it) then set either one.
ParamRow<C> wrenchSignRow() {
  return {"wrench_sign", "sets pd_sign and observer_sign together", [](const C&) { return std::string("1"); },
          [](const Params& p, C& c) {
            if (!p.has("wrench_sign")) return;
            c.pd_sign = c.observer_sign = p.scalar("wrench_sign", 1.0);
            if (c.pd_sign != 1.0 && c.pd_sign != -1.0)
              throw ConfigError("controller parameter 'wrench_sign': must be +1 or -1, got " + numberText(c.pd_sign));
          }};
}

TaskLawInfo zeroWrenchLaw(const std::string& name, const std::string& description, const ZeroWrenchConfig& base) {
  return makeLawInfo<ZeroWrenchConfig, ZeroWrenchTaskLaw>(name, description, base, zeroWrenchParamRows());
}

}  // namespace

const ParamRows<ZeroWrenchConfig>& zeroWrenchParamRows() {
  static const ParamRows<C> rows = {
      rolesRow(),
      regulatedAxis("kp", &C::kp, "K_P [-]: 6 values or one per regulated axis"),
      regulatedAxis("kd", &C::kd, "K_D [s]: 6 values or one per regulated axis"),
      axis("feed", &C::feed, "constant wrench on feed axes [N, N m]"),
      axis("hold_stiffness", &C::hold_stiffness, "stiffness on hold axes [N/m, N m/rad]"),
      axis("hold_damping", &C::hold_damping, "damping on hold axes [N s/m, N m s/rad]"),
      axis("rate", &C::rate, "commanded velocity on rate axes [m/s, rad/s]"),
      axis("rate_gain", &C::rate_gain, "velocity gain on rate axes [N s/m, N m s/rad]"),
      axis("rate_limit", &C::rate_limit, "wrench limit on rate axes [N, N m] (a torque clutch)"),
      scalar("q_cutoff_hz", &C::q_cutoff_hz, "observer filter Q(s) [Hz]"),
      scalar("velocity_cutoff_hz", &C::velocity_cutoff_hz, "first differentiator H1, encoders -> q' [Hz]"),
      scalar("accel_cutoff_hz", &C::accel_cutoff_hz, "second differentiator H2, x' -> x'' [Hz]"),
      scalar("fdot_cutoff_hz", &C::fdot_cutoff_hz, "differentiator of F_ext [Hz]"),
      wrenchSignRow(),
      scalar("pd_sign", &C::pd_sign,
             "F_ext as the PD reads it: +1 the environment's wrench on the robot, -1 the robot's on it"),
      scalar("observer_sign", &C::observer_sign, "F_ext as the observers read it (+1 or -1, as pd_sign)"),
      flag("observer_feedback", &C::observer_feedback, "subtract the observer estimate (1) or only estimate it (0)"),
  };
  return rows;
}

ZeroWrenchConfig zeroWrenchConfigFrom(const Params& p, ZeroWrenchConfig c) {
  return readConfig(zeroWrenchParamRows(), p, c);
}

namespace builtin {

std::vector<TaskLawInfo> zeroWrenchLaws() {
  ZeroWrenchConfig a;  // gain set A (paper table I)
  ZeroWrenchConfig b = a;
  b.kp << 1.0, 1.0, 0, 5.0, 5.0, 0;  // gain set B
  ZeroWrenchConfig cw = a;
  cw.observer = Observer::kContactWrench;
  ZeroWrenchConfig dw = a;
  dw.observer = Observer::kDynamicWrench;
  ZeroWrenchConfig null = a;  // the harness floor: the feed and the z-rotation hold, nothing regulated
  null.kp.setZero();
  null.kd.setZero();
  return {
      zeroWrenchLaw("pd_l", "zero-wrench PD, F_c = -K_P F_ext - K_D dF_ext/dt, gain set A (paper PD_l)", a),
      zeroWrenchLaw("pd_h", "zero-wrench PD with gain set B (paper PD_h)", b),
      zeroWrenchLaw("cwdob", "PD (set A) + contact-wrench DOB, d = Q(-F_ext - F_c') (paper CWDOB)", cw),
      zeroWrenchLaw("dwdob",
                     "PD (set A) + dynamic wrench DOB, d = Q(Lambda x'' - L F_ext - L F_c') (paper DW-DOB)", dw),
      zeroWrenchLaw("null_feed",
                     "the harness floor: the paper's -20 N feed and nothing else (zero-wrench PD with K_P = K_D = 0); "
                     "its peak wrench is what the start contributes",
                     null),
  };
}

}  // namespace builtin
}  // namespace fitbench::controllers
