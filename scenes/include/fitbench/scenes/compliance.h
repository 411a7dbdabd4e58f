// Compliance between the motors and the part, as on the hardware: flexible joints
// (Spong's reduced model), the drive's current loop and bus delay, the F/T
// sensor's elastic element and the grasp. Each element is switched on or off on
// its own; all off is the rigid robot. Every default names its source or is
// marked assumed (docs/compliance.md has the table and the sweeps).
#pragma once

#include <array>
#include <string>

#include "fitbench/common/types.h"

namespace fitbench::scenes {


// Torque–torsion curve of a strain-wave gear as Harmonic Drive's catalogues give
// it: slope K1 up to the torque T1, K2 up to T2, K3 beyond, odd in the torque.
struct GearStiffness {
  double K1_Nm_rad = 0, K2_Nm_rad = 0, K3_Nm_rad = 0;
  double T1_Nm = 0, T2_Nm = 0;

  GearStiffness scaled(double s) const;          // every slope × s (the torques stay)
  double torque(double deflection_rad) const;     // elastic torque of a deflection
  double tangent(double deflection_rad) const;    // its slope there [N m/rad]
  double deflection(double torque_Nm) const;      // the inverse (the catalogue's formula)
  double energy(double deflection_rad) const;     // ∫ torque dφ from 0
  bool valid() const;
};

// Harmonic Drive LLC, "CSF & CSG Series Component Sets and Housed Units",
// Engineering Data, Torsional Stiffness, table for ratio 50 (CSF/CSG sizes 14
// and 25). K3 of that table is not in our copy: we continue with K2 (assumed).
GearStiffness harmonicDriveCsf14Ratio50();
GearStiffness harmonicDriveCsf25Ratio50();

enum class JointSide { kLink, kMotor };

struct JointCompliance {
  bool enabled = false;
  // The gear of each joint; our size choice (assumed; Franka does not publish its
  // gears): size 25 for joints 1-4 (87 N m), size 14 for joints 5-7 (12 N m).
  std::array<GearStiffness, 7> gear = {harmonicDriveCsf25Ratio50(), harmonicDriveCsf25Ratio50(),
                                       harmonicDriveCsf25Ratio50(), harmonicDriveCsf25Ratio50(),
                                       harmonicDriveCsf14Ratio50(), harmonicDriveCsf14Ratio50(),
                                       harmonicDriveCsf14Ratio50()};
  double stiffness_scale = 1.0;
  // Reflected rotor inertia B_i [kg m²]: Franka's figures for the FR3 (as quoted
  // in Drake's franka_description README). MuJoCo Menagerie's identified
  // `armature` for the FR3 is 0.195 / 0.074 (run with `--set`, docs).
  Vector7 rotor_inertia_kg_m2 =
      (Vector7() << 0.605721456, 0.605721456, 0.462474144, 0.462474144, 0.205544064, 0.205544064, 0.205544064)
          .finished();
  // Gear damping as a ratio of the clamped joint's √(K1 B) (assumed, swept).
  double damping_ratio = 0.05;
  JointSide friction_side = JointSide::kLink;  // Gaz et al.'s friction is link side (docs)
  JointSide encoder_side = JointSide::kLink;   // link side as on the Panda; motor side reads θ
  // Trapezoidal spring update (α = β = 1/4 conserves a linear spring's energy).
  double alpha = 0.25, beta = 0.25;
};

// The drive: the current/torque loop as a first-order lag, after a transport
// delay of whole control cycles (both assumed, docs).
struct DriveConfig {
  bool enabled = false;
  double bandwidth_hz = 1000.0;
  int delay_cycles = 0;
};

// A six-axis elastic element between two frames: diagonal stiffness in the
// element's frame [N/m ×3, N m/rad ×3], damping as a ratio of each axis's
// √(k m) with the mass or inertia it carries.
struct SpatialCompliance {
  bool enabled = false;
  Vector6 stiffness = Vector6::Zero();
  double stiffness_scale = 1.0;
  double damping_ratio = 0.0;
  // The sensor and the grasp ring at 0.3-1.5 kHz, above the 1 kHz step's Nyquist
  // frequency: the energy-conserving update (β = α = 1/4) would keep them ringing
  // at Nyquist, excited by every contact event (it blew up an RJ45 insertion). β =
  // 1/2 damps them within a few steps (|z| → 0.71 per step as ωh → ∞) and adds a
  // damper (β − α) K h, small against the resolvable modes (docs/compliance.md).
  double alpha = 0.25, beta = 0.5;
  Vector6 scaledStiffness() const { return stiffness * stiffness_scale; }
};

struct GraspCompliance : SpatialCompliance {
  double center_m = 0.01;  // the fingers' centre below the TCP along the tool z (assumed)
};

struct ComplianceConfig {
  JointCompliance joint;
  DriveConfig drive;
  SpatialCompliance sensor;
  GraspCompliance grasp;

  // Every element off (with the sourced values kept, so that enabling one
  // element gives it its sourced parameters): the rigid robot of the earlier
  // releases, exactly.
  static ComplianceConfig rigid();
  // Every element on with the sourced and assumed values (the scenes' default).
  static ComplianceConfig sourced();
  bool isRigid() const { return !joint.enabled && !drive.enabled && !sensor.enabled && !grasp.enabled; }
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

}  // namespace fitbench::scenes
