// The paper's zero-wrench PD (fitbench's pd_l) plus task-space damping,
//   F = F_zw(F_ext, Ḟ_ext) − D ẋ,
// as a plugin. Its configuration holds the zoo law's and adds D; its rows are
// the zoo law's (zeroWrenchParamRows) plus one, so every parameter of pd_l is
// accepted, listed and swept here under the same name, with the same default.
#include <fitbench/controllers/plugin.h>
#include <fitbench/controllers/zero_wrench.h>

namespace {

namespace fc = fitbench::controllers;
using fitbench::Vector6;

struct PdDampingConfig {
  fc::ZeroWrenchConfig zw;  // gain set A, the paper's PD_l
  // Example value (assumed, not from a source): damping of the lateral and tilt
  // axes; none on the feed axis z or the held Tz.
  Vector6 damping = (Vector6() << 50, 50, 0, 2, 2, 0).finished();  // [N s/m, N m s/rad]
};

class PdDampingLaw final : public fc::TaskSpaceLaw {
 public:
  PdDampingLaw(const PdDampingConfig& c, double period_s) : zw_(c.zw, period_s), damping_(c.damping) {}
  void reset(const fc::TaskState& first) override { zw_.reset(first); }
  const Vector6& step(const fc::TaskState& s) noexcept override {
    F_ = zw_.step(s) - damping_.cwiseProduct(s.xdot_K);
    return F_;
  }
  const Vector6& sourceWrench() const override { return zw_.sourceWrench(); }
  const Vector6& disturbanceEstimate() const override { return zw_.disturbanceEstimate(); }

 private:
  fc::ZeroWrenchTaskLaw zw_;
  Vector6 damping_;
  Vector6 F_ = Vector6::Zero();
};

void registerControllers(fc::ControllerRegistry& registry) {
  using C = PdDampingConfig;
  fc::ParamRows<C> rows = fc::nested(&C::zw, fc::zeroWrenchParamRows());
  rows.push_back(fc::axis("damping", &C::damping, "task damping D [N s/m, N m s/rad] (example, assumed)", true));
  registry.addLaw(fc::makeLawInfo<C, PdDampingLaw>(
      "pd_damping", "the paper's zero-wrench PD (gain set A) plus task-space damping, F = F_zw - D x'", {}, rows));
}

}  // namespace

FITBENCH_PLUGIN(registerControllers)
