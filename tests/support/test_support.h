// Shared helpers for the tests.
#pragma once

#include <string>

#include "fitbench/common/random.h"
#include "fitbench/controllers/robot_model.h"

namespace fitbench::testing {

inline std::string pandaUrdf() { return std::string(FITBENCH_DATA_DIR) + "/scenes/robots/panda_ft.urdf"; }

// A random configuration inside the joint limits, kept 0.1 rad away from them.
inline Vector7 randomConfiguration(Rng& rng, const controllers::JointLimits& lim) {
  Vector7 q;
  for (int i = 0; i < kNumJoints; ++i) q(i) = rng.uniform(lim.q_min_rad(i) + 0.1, lim.q_max_rad(i) - 0.1);
  return q;
}

}  // namespace fitbench::testing
