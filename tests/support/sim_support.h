// Simulation configurations shared by the scene tests.
#pragma once

#include "fitbench/scenes/simulation.h"
#include "test_support.h"

namespace fitbench::testing {

// The ideal arm for physics tests: no joint friction, no joint limits, no torque
// saturation, exact encoders, one physics step per 1 ms cycle.
inline scenes::SimulationConfig idealArmConfig() {
  scenes::SimulationConfig cfg;
  cfg.arm.urdf_path = pandaUrdf();
  cfg.arm.friction.enabled = false;
  cfg.arm.joint_limits = false;
  cfg.arm.clamp_torque = false;
  cfg.encoders.counts_per_rev = 0.0;
  cfg.loop.substeps = 1;
  return cfg;
}

}  // namespace fitbench::testing
