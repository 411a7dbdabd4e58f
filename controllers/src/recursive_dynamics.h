// Fixed-size recursive kinematics and dynamics of the 7-joint chain, the default
// backend of RobotModel (docs/robot.md, "Controller model"). All
// quantities in the base frame B with spatial vectors [ω; v_Bo] (Plücker, at B's
// origin), so every joint's motion axis is S_i = [z_i; o_i × z_i]:
//   forward kinematics  one fixed transform and one rotation about z per joint
//   Jacobian            J_i = [z_i × (p_T − o_i); z_i]
//   mass matrix         composite-rigid-body algorithm: M_ij = S_iᵀ Iᶜ_j S_j, i <= j
//   gravity             g_i = −z_i · ((hᶜ_i − mᶜ_i o_i) × g_B), hᶜ the subtree's first moment
//   Coriolis, J̇q̇        one recursive Newton–Euler pass with q̈ = 0 and no gravity
// No allocation; the model is built once from KDL's chain (fixed segments merged).
#pragma once

#include <array>
#include <string>

#include <kdl/chain.hpp>

#include "fitbench/common/types.h"

namespace fitbench::controllers::detail {

struct RecursiveChain {
  // Joint i's frame has its rotation axis along z. With Q_i = J_i Rz(q_i) the
  // frame after the rotation, J_i = Q_{i-1} C_i (Q_{-1} = base): one fixed
  // transform and one rotation about z per joint.
  struct Joint {
    Matrix3 R_C;       // C_i: joint frame in the previous rotated frame
    Vector3 p_C;
    // Most arms' fixed rotations are signed axis permutations (URDF rpy in
    // multiples of π/2): then column k of R R_C is sign[k] R.col(perm[k]), no
    // multiplication needed.
    bool R_C_is_permutation = false;
    std::array<int, 3> perm{0, 1, 2};
    Vector3 sign = Vector3::Ones();
    double mass = 0;   // the body (and every fixed segment riding on it)
    Vector3 com;       // in Q_i
    Matrix3 I_com;     // about the centre of mass, Q_i axes
  };
  std::array<Joint, kNumJoints> joints;
  Matrix3 R_7T, R_7S;  // tool centre point and sensor in Q_6
  Vector3 p_7T, p_7S;
  Vector3 gravity_B;
  // The bodies' constants one lane per joint, lane 7 an empty body: for the lane kernel.
  struct Lanes {
    std::array<double, 8> mass{};
    std::array<std::array<double, 8>, 3> com{};
    std::array<std::array<double, 8>, 6> I_com{};  // xx, yy, zz, xy, xz, yz
  } lanes;

  // Throws std::runtime_error if the chain has a joint other than revolute.
  static RecursiveChain fromKdl(const KDL::Chain& chain, int sensor_segment, const Vector3& gravity_B);
  // The chain base -> tool of a URDF's text, with the sensor at sensor_link
  // (tests and benchmarks of the kernels; RobotModel builds its own). Throws
  // std::runtime_error on a bad URDF or missing links.
  static RecursiveChain fromUrdf(const std::string& xml, const std::string& base_link, const std::string& tool_link,
                                 const std::string& sensor_link, const Vector3& gravity_B);
};

struct RecursiveOutput {
  Matrix7* M = nullptr;
  Vector7* c = nullptr;
  Vector7* g = nullptr;
  Jacobian* J = nullptr;
  Vector6* Jdot_qdot = nullptr;
  Isometry3* X_BT = nullptr;
  Isometry3* X_BS = nullptr;
};

// Fill the non-null outputs. The scalar kernel runs the chains joint after
// joint; the lane kernel (x86-64-v3 only) runs one lane per joint
// (recursive_lanes.cpp). Both compute the same quantities and differ by rounding.
void computeRecursiveScalar(const RecursiveChain& chain, const Vector7& q, const Vector7& qd,
                            const RecursiveOutput& out);
#if defined(__AVX2__) && defined(__FMA__)
#define FITBENCH_RECURSIVE_LANES 1
void computeRecursiveLanes(const RecursiveChain& chain, const Vector7& q, const Vector7& qd,
                           const RecursiveOutput& out);
#else
#define FITBENCH_RECURSIVE_LANES 0
#endif

// The kernel of this build: the lane kernel where the ISA has it.
inline void computeRecursive(const RecursiveChain& chain, const Vector7& q, const Vector7& qd,
                             const RecursiveOutput& out) {
#if FITBENCH_RECURSIVE_LANES
  computeRecursiveLanes(chain, q, qd, out);
#else
  computeRecursiveScalar(chain, q, qd, out);
#endif
}

}  // namespace fitbench::controllers::detail
