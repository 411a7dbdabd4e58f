#include "fitbench/controllers/hybrid.h"

#include <algorithm>

#include "builtin.h"

namespace fitbench::controllers {

const ParamRows<HybridConfig>& hybridParamRows() {
  using C = HybridConfig;
  static const ParamRows<C> rows = {
      axis("selection", &C::selection, "1: force axis, 0: motion axis", true),
      axis("feed", &C::feed, "desired wrench of the robot on the environment, force axes [N, N m]"),
      axis("force_kp", &C::force_kp, "proportional force gain [-] (assumed)", true),
      axis("force_ki", &C::force_ki, "integral force gain [1/s] (assumed)", true),
      axis("force_damping", &C::force_damping, "active damping on force axes [N s/m, N m s/rad] (assumed)", true),
      axis("integral_limit", &C::integral_limit, "clamp of the integral term [N, N m] (assumed)", true),
      axis("stiffness", &C::stiffness, "motion axes K [N/m, N m/rad] (libfranka example)", true),
      axis("damping", &C::damping, "motion axes D [N s/m, N m s/rad] (libfranka example: 2 sqrt(K))", true),
      aimRow(&C::target),
  };
  return rows;
}

HybridConfig hybridConfigFrom(const Params& p, HybridConfig c) { return readConfig(hybridParamRows(), p, c); }

HybridLaw::HybridLaw(const HybridConfig& c, double T) : cfg_(c), T_(T) {
  for (int i = 0; i < 6; ++i)
    if (c.selection(i) != 0.0 && c.selection(i) != 1.0)
      throw ConfigError("controller parameter 'selection[" + std::to_string(i) + "]': must be 0 (motion) or 1 (force), got " +
                        numberText(c.selection(i)));
  for (const auto& [v, name] : {std::pair{&c.force_kp, "force_kp"}, std::pair{&c.force_ki, "force_ki"},
                                std::pair{&c.force_damping, "force_damping"}, std::pair{&c.integral_limit, "integral_limit"},
                                std::pair{&c.stiffness, "stiffness"}, std::pair{&c.damping, "damping"}})
    if (!v->allFinite() || (v->array() < 0).any())
      throw ConfigError(std::string("controller parameter '") + name + "': values must be finite and >= 0");
  if (!c.feed.allFinite()) throw ConfigError("controller parameter 'feed': values must be finite");
}

void HybridLaw::reset(const TaskState&) {
  integral_.setZero();
  source_ = cfg_.selection.cwiseProduct(cfg_.feed);
}

const Vector6& HybridLaw::step(const TaskState& s) noexcept {
  for (int i = 0; i < 6; ++i) {
    if (cfg_.selection(i) == 1.0) {
      const double e = cfg_.feed(i) + s.F_ext_K(i);  // F_d − F_r, F_r = −F_ext
      integral_(i) = std::clamp(integral_(i) + cfg_.force_ki(i) * e * T_, -cfg_.integral_limit(i), cfg_.integral_limit(i));
      F_(i) = cfg_.feed(i) + cfg_.force_kp(i) * e + integral_(i) - cfg_.force_damping(i) * s.xdot_K(i);
    } else {
      F_(i) = cfg_.stiffness(i) * aimError(s, cfg_.target)(i) - cfg_.damping(i) * s.xdot_K(i);
    }
  }
  return F_;
}

namespace builtin {

TaskLawInfo hybridLaw() {
  return makeLawInfo<HybridConfig, HybridLaw>(
      "hybrid",
      "hybrid force/motion (Raibert & Craig 1981): PI force control on the selected axes, stiffness/damping on "
      "the others",
      {}, hybridParamRows());
}

}  // namespace builtin
}  // namespace fitbench::controllers
