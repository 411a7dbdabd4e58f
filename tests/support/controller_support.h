// Shared by the controller tests: the robot model of the shipped URDF (built
// once) and a deterministic, varied input sequence around a nominal configuration.
#pragma once

#include <cmath>
#include <memory>

#include "fitbench/controllers/controller.h"
#include "test_support.h"

namespace fitbench::testing {

inline std::shared_ptr<const controllers::RobotModel> pandaModel() {
  static auto m = std::make_shared<const controllers::RobotModel>(controllers::RobotModel::fromUrdfFile(pandaUrdf()));
  return m;
}

inline controllers::ControllerInput variedInput(int k) {
  controllers::ControllerInput in;
  in.t_s = k * 1e-3;
  in.q_rad << 0, -0.3, 0, -2.2, 0, 2.0, M_PI / 4;
  for (int i = 0; i < 7; ++i) in.q_rad(i) += 0.05 * std::sin(0.002 * k * (i + 1));
  for (int i = 0; i < 6; ++i) in.F_ext_S(i) = (i < 3 ? 2.0 : 0.1) * std::sin(0.01 * k + i);
  return in;
}

}  // namespace fitbench::testing
