// Fixed-size Eigen types shared by every module (controllers, scenes, bench).
//
// Notation (Drake's monogram notation): X_AB is the pose of frame B in frame A,
// p_AoBo_A the position of B's origin from A's origin expressed in A, F_S a wrench
// [force; moment] at the origin of S expressed in S. Units are SI: m, rad, s, N,
// N·m. Frames: W world, B robot base, S wrist F/T sensor measuring frame (origin of
// URDF link "tool"), T tool centre point (URDF link "tool_tcp").
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fitbench {

inline constexpr int kNumJoints = 7;

using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;   // twist [v; ω] or wrench [f; τ]
using Vector7 = Eigen::Matrix<double, kNumJoints, 1>;
using Matrix3 = Eigen::Matrix3d;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Matrix7 = Eigen::Matrix<double, kNumJoints, kNumJoints>;
using Jacobian = Eigen::Matrix<double, 6, kNumJoints>;
using Isometry3 = Eigen::Isometry3d;

}  // namespace fitbench
