// The exsler preset against its lab's own fits. MCL-DGIST/Dual_arm_robot_FRF_Identification,
// FRF_data/SysID_Mtor_to_Lang.m (commit f4a5765): the plant parameters (Jm, K,
// Bm, the listed link inertias Jl) and, per pose, the fitted resonances Wn and
// damping ratios zeta of the motor-torque -> link-angle responses. The preset's
// joint is a two-mass oscillator (rotor B = Jm N², spring K, link Jl, viscous
// b_m on the rotor and B_l on the link); its mode is compared with the range the
// lab fitted for that joint over its poses.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <Eigen/Eigenvalues>

#include "fitbench/scenes/compliance.h"

namespace fitbench::scenes {
namespace {

struct LabJoint {
  double Jl;              // listed link inertia [kg m²] (the file's "Plant parameter")
  double f_lo, f_hi;      // fitted resonances over the poses [Hz]
  double zeta_lo, zeta_hi;  // fitted damping ratios of those resonances
};
// Per joint, from the file's per-pose cases (Wn, zeta).
const LabJoint kLab[6] = {
    {2.0045, 15.3, 51.9, 0.05, 0.25}, {2.08, 16.1, 43.9, 0.05, 0.3}, {0.3519, 5.7, 66.1, 0.03, 0.7},
    {0.6, 13.5, 56.7, 0.05, 0.2},     {0.049, 41.9, 63.1, 0.045, 0.1}, {0.07, 51.9, 51.9, 0.1, 0.1}};

// The mode of B θ̈m = −K(θm − θl) − b_m θ̇m, Jl θ̈l = K(θm − θl) − B_l θ̇l.
void twoMassMode(double B, double Jl, double K, double bm, double bl, double& f_hz, double& zeta) {
  Eigen::Matrix4d A;
  A << 0, 0, 1, 0, 0, 0, 0, 1, -K / B, K / B, -bm / B, 0, K / Jl, -K / Jl, 0, -bl / Jl;
  const Eigen::Vector4cd ev = Eigen::EigenSolver<Eigen::Matrix4d>(A).eigenvalues();
  for (int i = 0; i < 4; ++i)
    if (ev(i).imag() > 0) {
      f_hz = std::abs(ev(i)) / (2 * M_PI);
      zeta = -ev(i).real() / std::abs(ev(i));
      return;
    }
  f_hz = zeta = 0;
}

TEST(ExslerPreset, TheTwoMassModelOfAStiffLinkIsTheClampedJoint) {
  // The oracle itself: a link of 1e9 kg m² is clamped, f = √(K/B)/2π, ζ = b/(2√(KB)).
  double f, z;
  twoMassMode(0.685, 1e9, 4000, 1.2, 0, f, z);
  EXPECT_NEAR(f, std::sqrt(4000 / 0.685) / (2 * M_PI), 1e-3);
  EXPECT_NEAR(z, 1.2 / (2 * std::sqrt(4000 * 0.685)), 1e-6);
}

// Each joint's mode at the lab's listed link inertia, inside or outside the
// lab's fitted range. The preset's values are the lab's own; where they miss the
// lab's fits, the source disagrees with itself (docs/robot.md, "The exsler
// preset"): this test records which, so a change of the preset that moves a joint
// across its range fails here and the table in the docs is rewritten.
TEST(ExslerPreset, ModesAgainstTheLabsFittedRanges) {
  const ComplianceConfig c = ComplianceConfig::exsler();
  const JointFriction fr = exslerFriction();
  // The lab's plant parameters, as the preset must carry them.
  const double Jm[6] = {6.85e-5, 14e-5, 7.05e-5, 3.1e-5, 4.42e-5, 3.39e-5}, N[6] = {100, 100, 50, 50, 50, 50};
  const double K[6] = {4.0e3, 10e3, 5.2e3, 4.0e3, 2.6e3, 3.7e3};
  // Outside the fitted range, measured: J1 and J6 below it in frequency; every
  // joint's ζ below its range, J2's by 0.4 % (the two-mass model's dissipation is the
  // lab's Bm and Bl alone; its fits carry more).
  const bool f_outside[6] = {true, false, false, false, false, true};
  const bool zeta_outside[6] = {true, true, true, true, true, true};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(c.joint.rotor_inertia_kg_m2(i), Jm[i] * N[i] * N[i], 1e-12) << "joint " << i + 1;
    EXPECT_EQ(c.joint.gear[i].K1_Nm_rad, K[i]) << "joint " << i + 1;
    double f, z;
    twoMassMode(c.joint.rotor_inertia_kg_m2(i), kLab[i].Jl, c.joint.gear[i].K1_Nm_rad, fr.viscous_Nms_rad(i),
                c.joint.link_damping_Nms_rad(i), f, z);
    const bool f_in = f >= kLab[i].f_lo && f <= kLab[i].f_hi;
    const bool z_in = z >= kLab[i].zeta_lo && z <= kLab[i].zeta_hi;
    std::printf("J%d: %.1f Hz (lab %.1f-%.1f) %s, zeta %.4f (lab %.3f-%.2f) %s\n", i + 1, f, kLab[i].f_lo,
                kLab[i].f_hi, f_in ? "in" : "OUT", z, kLab[i].zeta_lo, kLab[i].zeta_hi, z_in ? "in" : "OUT");
    EXPECT_EQ(!f_in, f_outside[i]) << "joint " << i + 1 << ": " << f << " Hz";
    EXPECT_EQ(!z_in, zeta_outside[i]) << "joint " << i + 1 << ": zeta " << z;
  }
}

}  // namespace
}  // namespace fitbench::scenes
