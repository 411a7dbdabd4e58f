// An example controller from outside fitbench: a task-space law on fitbench's
// layer (fitbench/controllers/task_space.h). It is the impedance of the zoo with
// a soft start: the feed along the insertion axis ramps up over `ramp_s`,
//   F = K (x_d − x) − D ẋ + min(t / ramp_s, 1) F_feed.
#pragma once

#include <fitbench/controllers/task_space.h>

namespace my {

struct RampedFeedConfig {
  fitbench::Vector6 stiffness = (fitbench::Vector6() << 150, 150, 0, 10, 10, 10).finished();
  fitbench::Vector6 damping = (fitbench::Vector6() << 25, 25, 25, 6, 6, 6).finished();
  fitbench::Vector6 feed = (fitbench::Vector6() << 0, 0, -20, 0, 0, 0).finished();
  double ramp_s = 0.5;
};

class RampedFeedLaw final : public fitbench::controllers::TaskSpaceLaw {
 public:
  explicit RampedFeedLaw(const RampedFeedConfig& c);  // throws ConfigError
  void reset(const fitbench::controllers::TaskState&) override {}
  const fitbench::Vector6& step(const fitbench::controllers::TaskState& s) noexcept override;
  const fitbench::Vector6& sourceWrench() const override { return feed_now_; }

 private:
  RampedFeedConfig cfg_;
  fitbench::Vector6 F_ = fitbench::Vector6::Zero();
  fitbench::Vector6 feed_now_ = fitbench::Vector6::Zero();
};

// Adds "ramped_feed" to a controller registry: fitbench's own
// (ControllerRegistry::instance(), in a program of one's own) or the one a plugin
// is handed (plugin.cpp).
void registerControllers(fitbench::controllers::ControllerRegistry& registry);

}  // namespace my
