#include "fitbench/controllers/hybrid.h"

#include <algorithm>

#include "builtin.h"

namespace fitbench::controllers {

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
      F_(i) = cfg_.stiffness(i) * s.error_K(i) - cfg_.damping(i) * s.xdot_K(i);
    }
  }
  return F_;
}

namespace builtin {

TaskLawInfo hybridLaw() {
  const HybridConfig d;
  return {"hybrid",
          "hybrid force/motion (Raibert & Craig 1981): PI force control on the selected axes, stiffness/damping on "
          "the others",
          {{"selection", axisText(d.selection), "1: force axis, 0: motion axis"},
           {"feed", axisText(d.feed), "desired wrench of the robot on the environment, force axes [N, N m]"},
           {"force_kp", axisText(d.force_kp), "proportional force gain [-] (assumed)"},
           {"force_ki", axisText(d.force_ki), "integral force gain [1/s] (assumed)"},
           {"force_damping", axisText(d.force_damping), "active damping on force axes [N s/m, N m s/rad] (assumed)"},
           {"integral_limit", axisText(d.integral_limit), "clamp of the integral term [N, N m] (assumed)"},
           {"stiffness", axisText(d.stiffness), "motion axes K [N/m, N m/rad] (libfranka example)"},
           {"damping", axisText(d.damping), "motion axes D [N s/m, N m s/rad] (libfranka example: 2 sqrt(K))"}},
          {"selection", "feed", "force_kp", "force_ki", "force_damping", "integral_limit", "stiffness", "damping"},
          [d](const Params& p, double T) -> std::unique_ptr<TaskSpaceLaw> {
            HybridConfig c = d;
            c.selection = axisParam(p, "selection", c.selection, true);
            c.feed = axisParam(p, "feed", c.feed, false);
            c.force_kp = axisParam(p, "force_kp", c.force_kp, true);
            c.force_ki = axisParam(p, "force_ki", c.force_ki, true);
            c.force_damping = axisParam(p, "force_damping", c.force_damping, true);
            c.integral_limit = axisParam(p, "integral_limit", c.integral_limit, true);
            c.stiffness = axisParam(p, "stiffness", c.stiffness, true);
            c.damping = axisParam(p, "damping", c.damping, true);
            return std::make_unique<HybridLaw>(c, T);
          },
          TaskSpaceOptions{}};
}

}  // namespace builtin
}  // namespace fitbench::controllers
