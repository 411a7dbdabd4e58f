#include "fitbench/controllers/admittance.h"

#include "builtin.h"

namespace fitbench::controllers {

const ParamRows<AdmittanceConfig>& admittanceParamRows() {
  using C = AdmittanceConfig;
  static const ParamRows<C> rows = {
      axis("mass", &C::mass, "M_a per task axis [kg, kg m^2] (assumed)", true),
      axis("damping", &C::damping, "D_a [N s/m, N m s/rad] (assumed: 2 sqrt(M_a K_a), z as x)", true),
      axis("stiffness", &C::stiffness, "K_a [N/m, N m/rad] (the impedance law's, z: 0)", true),
      axis("feed", &C::feed, "wrench set-point [N, N m]: in contact F_ext -> -feed"),
      axis("inner_stiffness", &C::inner_stiffness, "inner loop K_in [N/m, N m/rad] (assumed)", true),
      axis("inner_damping", &C::inner_damping, "inner loop D_in [N s/m, N m s/rad] (assumed: 2 sqrt(Lambda K_in))",
           true),
      aimRow(&C::target),
  };
  return rows;
}

AdmittanceConfig admittanceConfigFrom(const Params& p, AdmittanceConfig c) {
  return readConfig(admittanceParamRows(), p, c);
}

AdmittanceLaw::AdmittanceLaw(const AdmittanceConfig& c, double T) : cfg_(c), T_(T) {
  if (!c.mass.allFinite() || (c.mass.array() <= 0).any())
    throw ConfigError("controller parameter 'mass': values must be finite and > 0");
  for (const auto& [v, name] : {std::pair{&c.stiffness, "stiffness"}, std::pair{&c.damping, "damping"},
                                std::pair{&c.inner_stiffness, "inner_stiffness"},
                                std::pair{&c.inner_damping, "inner_damping"}})
    if (!v->allFinite() || (v->array() < 0).any())
      throw ConfigError(std::string("controller parameter '") + name + "': values must be finite and >= 0");
  if (!c.feed.allFinite()) throw ConfigError("controller parameter 'feed': values must be finite");
}

void AdmittanceLaw::reset(const TaskState&) {
  y_.setZero();
  ydot_.setZero();
}

const Vector6& AdmittanceLaw::step(const TaskState& s) noexcept {
  const Vector6 yddot =
      (s.F_ext_K + cfg_.feed - cfg_.damping.cwiseProduct(ydot_) - cfg_.stiffness.cwiseProduct(y_)).cwiseQuotient(cfg_.mass);
  ydot_ += T_ * yddot;
  y_ += T_ * ydot_;
  // x_d − x = y + (x_reset − x).
  F_ = cfg_.inner_stiffness.cwiseProduct(y_ + aimError(s, cfg_.target)) +
       cfg_.inner_damping.cwiseProduct(ydot_ - s.xdot_K);
  return F_;
}

namespace builtin {

TaskLawInfo admittanceLaw() {
  return makeLawInfo<AdmittanceConfig, AdmittanceLaw>(
      "admittance",
      "admittance M_a y'' + D_a y' + K_a y = F_ext + feed moving the set-point of an inner impedance "
      "(the structure of ros2_controllers' admittance_controller)",
      {}, admittanceParamRows());
}

}  // namespace builtin
}  // namespace fitbench::controllers
