#include "fitbench/scenes/scene_ranges.h"

#include <stdexcept>

namespace fitbench::scenes {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

// Bounds are physical where physics gives one (restitution, ERP, a tilt below
// 90 degrees) and otherwise generous sanity bounds: a typo by orders of magnitude
// is refused, any value a real cell could have is accepted.
const std::vector<Range>& sceneRanges() {
  static const std::vector<Range> ranges = {
      {"robot.base_xyz", -10, 10, false, "m", "each component"},
      {"robot.base_rpy", -kPi, kPi, false, "rad", "each component"},
      {"fixture.hole_xyz", -2, 2, false, "m", "each component; the Panda reaches 0.855 m"},
      {"fixture.hole_rpy", -kPi, kPi, false, "rad", "each component"},
      {"parts.nominal_mm", 0, 500, true, "mm", "ISO 286 covers up to 500 mm"},
      {"parts.peg_length_m", 0, 1, true, "m", ""},
      {"parts.hole_depth_m", 0, 1, true, "m", ""},
      {"parts.peg_chamfer_m", 0, 0.05, true, "m", ""},
      {"parts.hole_chamfer_m", 0, 0.05, true, "m", ""},
      {"parts.block_width_m", 0, 1, true, "m", ""},
      {"parts.block_height_m", 0, 1, true, "m", ""},
      {"parts.peg_density_kg_m3", 0, 25000, true, "kg/m^3", "osmium, the densest metal, is 22 590"},
      {"parts.peg_offset_um", -1000, 1000, false, "um", "and inside the shaft's tolerance zone"},
      {"parts.hole_offset_um", -1000, 1000, false, "um", "and inside the hole's tolerance zone"},
      {"contact.friction", 0, 10, false, "", "Coulomb coefficient"},
      {"contact.restitution", 0, 1, false, "", "0: plastic, 1: elastic"},
      {"contact.threshold_m", 0, 0.01, true, "m", ""},
      {"contact.max_contacts", 1, 100000, false, "", "", true},
      {"contact.sample_spacing_around_m", 0, 0.01, true, "m", ""},
      {"contact.sample_spacing_along_m", 0, 0.01, true, "m", ""},
      {"start.approach_m", -1, 1, false, "m", "above the entry; below it only to the hole's floor"},
      {"start.offset_m", -0.05, 0.05, false, "m", "each component: within the block's face"},
      {"start.misalign_rad", -0.35, 0.35, false, "rad", "each component: the tip must start at the entry"},
      {"start.yaw_rad", -2 * kPi, 2 * kPi, false, "rad", ""},
      {"start.handover_s", 0, 1, false, "s", "blend of the pusher into the controller; 0: a step"},
      {"start.rest_window_s", 0, 1, true, "s", "at rest for this long hands over"},
      {"start.rest_speed_m_s", 0, 1, true, "m/s", "at rest: the tip slower than this"},
      {"start.rest_band_N", 0, 100, true, "N", "at rest: |F| within a band this wide"},
      {"start.slide_m", 0, 0.1, false, "m", "past both chamfers still sliding hands over"},
      {"physics.substeps", 1, 1000, false, "", "per 1 ms control cycle", true},
      {"physics.solver_iterations", 1, 100000, false, "", "", true},
      {"physics.erp", 0, 1, true, "", "error reduction per step: above 1 overshoots"},
      {"sensor.sample_rate_hz", 0, 100000, true, "Hz", ""},
      {"sensor.lowpass_cutoff_hz", 0, 50000, false, "Hz", "0: no filter; below the Nyquist rate"},
      {"sensor.noise_sigma", 0, 1000, false, "N, N m", "each component"},
      {"sensor.bias", -10000, 10000, false, "N, N m", "each component"},
      {"sensor.resolution", 0, 1000, false, "N, N m", "each component; 0: continuous"},
      {"sensor.seed", 0, 18446744073709551615.0, false, "", "the noise's", true, "18446744073709551615"},
      {"parts.seed", 0, 18446744073709551615.0, false, "", "for realization: sampled", true, "18446744073709551615"},
      {"encoders.counts_per_rev", 0, 4294967296.0, false, "", "0: exact angles", true},
      {"spindle.rotor_mass_kg", 0, 100, true, "kg", ""},
      {"spindle.rotor_radius_m", 0, 1, true, "m", ""},
      {"spindle.rotor_length_m", 0, 1, true, "m", ""},
      {"spindle.reflected_inertia_kg_m2", 0, 10, false, "kg m^2", ""},
      {"drive.turns", 0, 1000, true, "", "after the thread engages"},
      {"drive.rate_rad_s", -1000, 1000, false, "rad/s", "non-zero; the sign is the direction"},
      {"drive.torque_limit_Nm", 0, 1000, true, "N m", "the clutch"},
      {"drive.advance_tolerance", 0, 10, true, "", "of one pitch per turn"},
      {"drive.max_tilt_rad", 0, kPi / 2, true, "rad", "below 90 degrees"},
      {"drive.max_start_turns", 0, 1000, true, "", ""},
      {"drive.jam_cycles", 1, 10000000, false, "", "control cycles", true},
      {"compliance.joint.friction.coulomb_Nm", 0, 100, false, "N m", "each joint: the sliding level"},
      {"compliance.joint.link_damping_Nm_s_rad", 0, 1000, false, "N m s/rad", "each joint: links to ground"},
      {"compliance.joint.friction.breakaway_Nm", 0, 100, false, "N m", "each joint: the level at rest, >= coulomb_Nm"},
      {"compliance.joint.friction.stribeck_rad_s", 0, 100, true, "rad/s", "each joint: break-away to Coulomb over this"},
      {"compliance.joint.friction.viscous_Nm_s_rad", 0, 1000, false, "N m s/rad", "each joint"},
      {"compliance.joint.stiffness_scale", 0, 100, true, "", "of the sourced gear stiffness"},
      {"compliance.joint.damping_ratio", 0, 10, false, "", "of sqrt(K1 B)"},
      {"compliance.joint.rotor_inertia_kg_m2", 0, 100, true, "kg m^2", "each joint, reflected through the gear"},
      {"compliance.joint.K1_Nm_rad", 0, 1e8, true, "N m/rad", "each joint"},
      {"compliance.joint.K2_Nm_rad", 0, 1e8, true, "N m/rad", "each joint"},
      {"compliance.joint.K3_Nm_rad", 0, 1e8, true, "N m/rad", "each joint"},
      {"compliance.joint.T1_Nm", 0, 1e5, true, "N m", "each joint; T1 < T2"},
      {"compliance.joint.T2_Nm", 0, 1e5, true, "N m", "each joint"},
      {"compliance.drive.bandwidth_hz", 0, 100000, true, "Hz", "the current loop"},
      {"compliance.drive.delay_cycles", 0, 100, false, "", "control cycles", true},
      {"compliance.sensor.stiffness", 0, 1e12, true, "N/m, N m/rad", "each component (x, y, z, rx, ry, rz)"},
      {"compliance.sensor.stiffness_scale", 0, 100, true, "", ""},
      {"compliance.sensor.damping_ratio", 0, 10, false, "", ""},
      {"compliance.grasp.stiffness", 0, 1e12, true, "N/m, N m/rad", "each component (x, y, z, rx, ry, rz)"},
      {"compliance.grasp.stiffness_scale", 0, 100, true, "", ""},
      {"compliance.grasp.damping_ratio", 0, 10, false, "", ""},
      {"compliance.grasp.center_m", -0.5, 0.5, false, "m", "below the top of the part"},
      {"tool.adapter.diameter_m", 0, 0.2, true, "m", "tool.mount: bolted; a solid steel cylinder"},
      {"tool.adapter.length_m", 0, 0.5, true, "m", "from the tool to the part's top"},
      {"tool.adapter.youngs_modulus_Pa", 0, 1e12, true, "Pa", "steel: 2.1e11 (EN 1993-1-1)"},
      {"tool.adapter.poisson_ratio", 0, 0.5, false, "", "below 0.5"},
      {"tool.adapter.damping_ratio", 0, 10, false, "", ""},
  };
  return ranges;
}

const Range& sceneRangeOf(const std::string& key) {
  if (const Range* r = findRange(sceneRanges(), key)) return *r;
  throw std::logic_error("no range for scene field '" + key + "'");
}

}  // namespace fitbench::scenes
