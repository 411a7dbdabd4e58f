// Robot model quantities for controllers, on the same URDF the simulation loads.
// No Bullet here: the same code can run on a real robot. Two backends compute the
// same quantities: fixed-size recursive algorithms of our own (the default;
// CRBA, Newton–Euler, composite gravity) and orocos KDL (the reference they are
// tested against, and the peer of the latency benchmarks).
//
//   RobotModel      immutable: kinematic chain base -> tool, limits, inertias
//   RobotModelData  mutable workspace for one thread; create with createData()
//
// compute(q, qd, data) fills, for the chain base B -> tool centre point T:
//   M       7x7 joint-space inertia (symmetric positive definite)
//   c       Coriolis/centrifugal torques C(q, qd) qd
//   g       gravity torques (τ = g holds the arm still)
//   J       6x7 tool Jacobian, rows [v; ω] of T's origin, expressed in B
//   Jdot_qdot  6-vector J̇ q̇ (same reference point and frame as J)
//   X_BT, X_BS  poses of the tool centre point and of the F/T sensor frame
//   Lambda  6x6 task-space inertia (J M⁻¹ Jᵀ)⁻¹, by Cholesky solves (no M⁻¹)
// compute() does not allocate.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "fitbench/common/types.h"

namespace fitbench::controllers {

// A deliberate model error for robustness studies: the controller's model differs
// from the simulated robot. Every link's mass and rotational inertia is scaled by
// mass_scale * (1 + link_sigma * n_i), n_i ~ N(0, 1) drawn from `seed`, per link.
struct ModelError {
  double mass_scale = 1.0;   // [-] common factor on all link masses and inertias
  double link_sigma = 0.0;   // [-] relative standard deviation per link
  std::uint64_t seed = 0;
  bool isZero() const { return mass_scale == 1.0 && link_sigma == 0.0; }
};

// A rigid payload fixed to the sensor's tool side (e.g. a grasped peg), in frame S.
struct Payload {
  double mass_kg = 0.0;
  Vector3 p_SoPcm_S = Vector3::Zero();   // [m] centre of mass
  Matrix3 I_Pcm_S = Matrix3::Zero();     // [kg m²] inertia about the centre of mass
};

enum class ModelBackend { kRecursive, kKdl };

struct RobotModelOptions {
  ModelBackend backend = ModelBackend::kRecursive;
  std::string base_link = "panda_link0";
  std::string sensor_link = "tool";      // F/T measuring frame S
  std::string tool_link = "tool_tcp";    // tool centre point T
  Vector3 gravity_B = Vector3(0, 0, -9.81);  // [m/s²] in the base frame
  Payload payload;                       // attached to sensor_link
  ModelError error;
};

struct JointLimits {
  Vector7 q_min_rad, q_max_rad, qd_max_rad_s, tau_max_Nm;
};

class RobotModelData;

class RobotModel {
 public:
  // Throws std::runtime_error naming the file and what is wrong.
  static RobotModel fromUrdfFile(const std::string& path, const RobotModelOptions& options = {});
  static RobotModel fromUrdfString(const std::string& xml, const RobotModelOptions& options = {},
                                   const std::string& source_name = "<string>");

  RobotModel(RobotModel&&) noexcept;
  RobotModel& operator=(RobotModel&&) noexcept;
  ~RobotModel();

  std::unique_ptr<RobotModelData> createData() const;

  // What compute() evaluates; the others are left as they were.
  enum Quantities : unsigned {
    kPoses = 1u << 0,        // X_BT, X_BS
    kJacobian = 1u << 1,     // J
    kJdotQdot = 1u << 2,     // Jdot_qdot
    kMass = 1u << 3,         // M
    kCoriolis = 1u << 4,     // c
    kGravity = 1u << 5,      // g
    kLambda = kMass | kJacobian | (1u << 6),
    kMinvJt = kLambda | (1u << 7),  // M⁻¹Jᵀ as a matrix (J M⁻¹ v is available with kLambda)
    kAll = 0xFFu,
    kTaskSpace = kAll & ~(1u << 7),  // all but the M⁻¹Jᵀ matrix: what a task-space controller needs
  };
  // Fills the selected quantities. Returns false (and leaves data unspecified)
  // only if KDL reports a failure (KDL backend). Real-time safe.
  bool compute(const Vector7& q_rad, const Vector7& qd_rad_s, RobotModelData& data, unsigned what = kAll) const;

  const JointLimits& limits() const;
  const RobotModelOptions& options() const;
  // Mass and centre of mass of everything the F/T sensor carries (tool, payload),
  // as this model believes it: what tool-gravity compensation subtracts.
  double sensedMass_kg() const;
  Vector3 sensedCom_S() const;

 private:
  struct Impl;
  explicit RobotModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  friend class RobotModelData;
};

class RobotModelData {
 public:
  ~RobotModelData();
  Matrix7 M;
  Vector7 c;
  Vector7 g;
  Jacobian J;
  Vector6 Jdot_qdot;
  Isometry3 X_BT;
  Isometry3 X_BS;
  Matrix6 Lambda;
  Eigen::Matrix<double, kNumJoints, 6> Minv_Jt;  // M⁻¹ Jᵀ (kMinvJt)
  // J M⁻¹ v from the factors kept by Λ (kLambda): one triangular solve and a 6×7
  // product, e.g. for the null-space torque Nᵀτ₀ = τ₀ − Jᵀ Λ J M⁻¹ τ₀.
  Vector6 jacobianMinv(const Vector7& v) const;
  Matrix7 L_M;                                   // M = L D Lᵀ: L strictly below the diagonal, 1/D on it; kLambda
  Eigen::Matrix<double, 6, kNumJoints> Yt;       // (L⁻¹ Jᵀ)ᵀ with L unit lower, kLambda

 private:
  friend class RobotModel;
  struct Work;
  explicit RobotModelData(const RobotModel::Impl& impl);
  std::unique_ptr<Work> work_;
};

// Λ = (J M⁻¹ Jᵀ)⁻¹ by two Cholesky factorisations; never forms M⁻¹. Optionally
// returns M⁻¹ Jᵀ.
Matrix6 taskSpaceInertia(const Matrix7& M, const Jacobian& J, Eigen::Matrix<double, kNumJoints, 6>* Minv_Jt = nullptr);
// The same, also returning M's LDLᵀ factors (as RobotModelData::L_M) and Y = L⁻¹ Jᵀ (transposed).
Matrix6 taskSpaceInertia(const Matrix7& M, const Jacobian& J, Eigen::Matrix<double, kNumJoints, 6>* Minv_Jt,
                         Matrix7* L_M, Eigen::Matrix<double, 6, kNumJoints>* Yt);

}  // namespace fitbench::controllers
