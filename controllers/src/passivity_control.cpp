#include "fitbench/controllers/passivity_control.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "builtin.h"
#include "fitbench/common/text.h"

namespace fitbench::controllers {

PassivityControlLaw::PassivityControlLaw(std::unique_ptr<TaskSpaceLaw> inner, const Vector6& alpha_max)
    : inner_(std::move(inner)), alpha_max_(alpha_max) {
  if (!inner_) throw ConfigError("tdpc: no inner law");
  if ((alpha_max.array() < 0).any() || alpha_max.hasNaN())
    throw ConfigError("controller parameter 'alpha_max': values must be >= 0");
}

void PassivityControlLaw::reset(const TaskState& first) {
  inner_->reset(first);
  E_.setZero();
  alpha_.setZero();
}

const Vector6& PassivityControlLaw::step(const TaskState& s) noexcept {
  const Vector6& F_inner = inner_->step(s);
  const Vector6& F_src = inner_->sourceWrench();
  const double T = s.period_s;
  for (int i = 0; i < 6; ++i) {
    const double v = s.xdot_K(i);
    const double W = E_(i) - (F_inner(i) - F_src(i)) * v * T;
    alpha_(i) = (W < 0 && v != 0.0) ? std::min(-W / (T * v * v), alpha_max_(i)) : 0.0;
    F_(i) = F_inner(i) - alpha_(i) * v;
    E_(i) = W + alpha_(i) * v * v * T;
  }
  return F_;
}

namespace builtin {

namespace {
// The listing is built while the registry is being built: the built-in laws.
std::vector<std::string> builtInLawNames() {
  std::vector<std::string> n;
  for (const auto& l : taskLawInfos()) n.push_back(l.name);
  return n;
}
}  // namespace

ControllerInfo passivityControlInfo() {
  const std::string name = "tdpc";
  std::vector<ParamInfo> params = {
      {"inner", "impedance",
       "the wrapped task-space law (any of: " + joinComma(builtInLawNames()) +
           "); its parameters are accepted too"},
      {"alpha_max", "inf,inf,inf,inf,inf,inf", "limit of the variable damper [N s/m, N m s/rad] (0: observer only)"}};
  for (auto& p : taskSpaceParamInfos(TaskSpaceOptions{})) params.push_back(std::move(p));
  return {name,
          "time-domain passivity control (Hannaford & Ryu 2002): passivity observer and variable damper per task "
          "axis around an inner law",
          params,
          [name](const Params& p, std::shared_ptr<const RobotModel> model, double T) -> std::unique_ptr<Controller> {
            const std::string inner_name = p.string("inner", "impedance");
            const ControllerRegistry& reg = ControllerRegistry::instance();
            if (inner_name == name)
              throw ConfigError("controller parameter 'inner': tdpc cannot wrap tdpc (it wraps a task-space law)");
            const TaskLawInfo* inner = reg.findLaw(inner_name);
            if (!inner)
              throw ConfigError("controller parameter 'inner': unknown task-space law '" + inner_name +
                                "' (known: " + joinComma(reg.lawNames()) + ")");
            std::set<std::string> known = inner->keys;
            known.insert(taskSpaceParamKeys().begin(), taskSpaceParamKeys().end());
            known.insert({"inner", "alpha_max"});
            p.rejectUnknown(known, name + " (inner " + inner_name + ")");
            const double inf = std::numeric_limits<double>::infinity();
            Vector6 alpha_max = Vector6::Constant(inf);
            const std::vector<double> a = p.vector("alpha_max", {});
            if (!a.empty()) alpha_max = axisParam(p, "alpha_max", alpha_max, true);
            Params rest;  // the inner law's own parameters
            for (const auto& [k, v] : p.numbers())
              if (k != "alpha_max") rest.set(k, v);
            for (const auto& [k, v] : p.strings())
              if (k != "inner") rest.setString(k, v);
            return std::make_unique<TaskSpaceController>(
                std::move(model), taskSpaceOptionsFrom(p, inner->layer_defaults),
                std::make_unique<PassivityControlLaw>(inner->create(rest, T), alpha_max), T);
          },
          ""};  // code identity: set by the registry
}

}  // namespace builtin
}  // namespace fitbench::controllers
