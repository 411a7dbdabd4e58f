// Inverse kinematics for setting up scenes (not for control): damped least
// squares on the controller model, with a pull towards a seed posture in the null
// space and joint limits respected.
#pragma once

#include "fitbench/controllers/robot_model.h"

namespace fitbench::scenes {

// Joint positions placing the tool centre point at X_BT_desired (base frame).
// Throws std::runtime_error if no solution within 1e-9 m / 1e-9 rad is found.
Vector7 solveIk(const controllers::RobotModel& model, const Isometry3& X_BT_desired,
                             const Vector7& q_seed);

}  // namespace fitbench::scenes
