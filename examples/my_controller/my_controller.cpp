#include "my_controller.h"

#include <algorithm>

namespace my {

using fitbench::Vector6;

const Vector6& RampedFeedLaw::step(const fitbench::controllers::TaskState& s) noexcept {
  feed_now_ = std::min(s.t_s / cfg_.ramp_s, 1.0) * cfg_.feed;
  F_ = cfg_.stiffness.cwiseProduct(s.error_K) - cfg_.damping.cwiseProduct(s.xdot_K) + feed_now_;
  return F_;
}

void registerControllers() {
  namespace fc = fitbench::controllers;
  const RampedFeedConfig d;
  fc::TaskLawInfo law;
  law.name = "ramped_feed";
  law.description = "example user controller: impedance whose feed ramps up over ramp_s";
  law.params = {{"stiffness", fc::axisText(d.stiffness), "K per task axis [N/m, N m/rad]"},
                {"damping", fc::axisText(d.damping), "D per task axis [N s/m, N m s/rad]"},
                {"feed", fc::axisText(d.feed), "feed wrench once ramped up [N, N m]"},
                {"ramp_s", fc::numberText(d.ramp_s), "duration of the ramp [s]"}};
  law.keys = {"stiffness", "damping", "feed", "ramp_s"};
  law.create = [d](const fc::Params& p, double) -> std::unique_ptr<fc::TaskSpaceLaw> {
    RampedFeedConfig c = d;
    c.stiffness = fc::axisParam(p, "stiffness", c.stiffness, true);
    c.damping = fc::axisParam(p, "damping", c.damping, true);
    c.feed = fc::axisParam(p, "feed", c.feed, false);
    c.ramp_s = p.scalar("ramp_s", c.ramp_s);
    if (!(c.ramp_s > 0)) throw fc::ConfigError("controller parameter 'ramp_s': must be > 0");
    return std::make_unique<RampedFeedLaw>(c);
  };
  fc::ControllerRegistry::instance().addLaw(law);  // a controller, and a law tdpc can wrap
}

}  // namespace my
