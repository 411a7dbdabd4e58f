#include "my_controller.h"

#include <algorithm>

namespace my {

using fitbench::Vector6;

RampedFeedLaw::RampedFeedLaw(const RampedFeedConfig& c) : cfg_(c) {
  if (!(c.ramp_s > 0)) throw fitbench::controllers::ConfigError("controller parameter 'ramp_s': must be > 0");
}

const Vector6& RampedFeedLaw::step(const fitbench::controllers::TaskState& s) noexcept {
  feed_now_ = std::min(s.t_s / cfg_.ramp_s, 1.0) * cfg_.feed;
  F_ = cfg_.stiffness.cwiseProduct(s.error_K) - cfg_.damping.cwiseProduct(s.xdot_K) + feed_now_;
  return F_;
}

void registerControllers(fitbench::controllers::ControllerRegistry& registry) {
  namespace fc = fitbench::controllers;
  using C = RampedFeedConfig;
  // Each parameter once: its row lists it, accepts it and reads it.
  const fc::ParamRows<C> rows = {
      fc::axis("stiffness", &C::stiffness, "K per task axis [N/m, N m/rad]", true),
      fc::axis("damping", &C::damping, "D per task axis [N s/m, N m s/rad]", true),
      fc::axis("feed", &C::feed, "feed wrench once ramped up [N, N m]"),
      fc::scalar("ramp_s", &C::ramp_s, "duration of the ramp [s]"),
  };
  // A controller, and a law tdpc can wrap.
  registry.addLaw(fc::makeLawInfo<C, RampedFeedLaw>(
      "ramped_feed", "example user controller: impedance whose feed ramps up over ramp_s", {}, rows));
}

}  // namespace my
