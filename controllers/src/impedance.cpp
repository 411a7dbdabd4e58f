#include "fitbench/controllers/impedance.h"

#include "builtin.h"

namespace fitbench::controllers {

const std::set<std::string>& impedanceParamKeys() {
  static const std::set<std::string> keys = {"stiffness", "damping", "feed"};
  return keys;
}

ImpedanceConfig impedanceConfigFrom(const Params& p, ImpedanceConfig c) {
  c.stiffness = axisParam(p, "stiffness", c.stiffness, true);
  c.damping = axisParam(p, "damping", c.damping, true);
  c.feed = axisParam(p, "feed", c.feed, false);
  return c;
}

std::vector<ParamInfo> impedanceParamInfos(const ImpedanceConfig& c) {
  return {{"stiffness", axisText(c.stiffness), "K per task axis [N/m, N m/rad] (libfranka example; z: 0, the feed axis)"},
          {"damping", axisText(c.damping), "D per task axis [N s/m, N m s/rad] (libfranka example: 2 sqrt(K))"},
          {"feed", axisText(c.feed), "constant feed wrench [N, N m] (-20 N along z: the paper controllers' feed)"}};
}

ImpedanceLaw::ImpedanceLaw(const ImpedanceConfig& c) : cfg_(c) {
  if (!c.stiffness.allFinite() || (c.stiffness.array() < 0).any())
    throw ConfigError("controller parameter 'stiffness': values must be finite and >= 0");
  if (!c.damping.allFinite()) throw ConfigError("controller parameter 'damping': values must be finite");
  if (!c.feed.allFinite()) throw ConfigError("controller parameter 'feed': values must be finite");
}

const Vector6& ImpedanceLaw::step(const TaskState& s) noexcept {
  F_ = cfg_.stiffness.cwiseProduct(s.error_K) - cfg_.damping.cwiseProduct(s.xdot_K) + cfg_.feed;
  return F_;
}

const Vector6& ImpedanceLaw::stepAbout(const TaskState& s, const Vector6& offset_K) noexcept {
  F_ = cfg_.stiffness.cwiseProduct(s.error_K + offset_K) - cfg_.damping.cwiseProduct(s.xdot_K) + cfg_.feed;
  return F_;
}

namespace builtin {

TaskLawInfo impedanceLaw() {
  const ImpedanceConfig d;
  return {"impedance", "Cartesian impedance (Hogan 1985), F = K (x_d - x) - D x' + feed, x_d the pose at reset",
          impedanceParamInfos(d), impedanceParamKeys(),
          [d](const Params& p, double) -> std::unique_ptr<TaskSpaceLaw> {
            return std::make_unique<ImpedanceLaw>(impedanceConfigFrom(p, d));
          },
          TaskSpaceOptions{}};
}

}  // namespace builtin
}  // namespace fitbench::controllers
