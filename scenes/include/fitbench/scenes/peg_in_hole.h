// The peg-in-hole scene: the arm holds a graded peg over a graded block fixed on
// the table; contact between them comes from graded_contact.h.
//
// Frames: H is the hole frame (centre of the entry, z out of the block) at X_WH;
// P the peg frame (centre of the tip, z towards the top). The peg is grasped with
// its top at the tool centre point T and its axis along T's z: X_TP = (Rx(π), [0, 0, L]).
// The arm starts (by inverse kinematics) with the tip at `approach_m` above the
// entry plus a lateral offset, the peg axis tilted by (wx, wy) about the world x
// and y axes through the tip.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "fitbench/meshes/part.h"
#include "fitbench/scenes/force_elements.h"
#include "fitbench/scenes/graded_contact.h"
#include "fitbench/scenes/latch.h"
#include "fitbench/scenes/mating_pair.h"
#include "fitbench/scenes/simulation.h"
#include "fitbench/scenes/threading_monitor.h"

namespace fitbench::scenes {

namespace detail {
struct PartAssets;
}

// The screw-driving task (issue #7): the spindle turns the screw at `rate_rad_s`
// (positive: clockwise seen from behind the tool, driving a right-hand thread
// in) with its clutch at `torque_limit_Nm`; success is `turns` driven once the
// thread has engaged, judged by the threading monitor with `limits`.
struct ScrewDrive {
  bool enabled = false;
  double turns = 3.0;
  double rate_rad_s = 2 * M_PI;    // 60 rpm (ours: a slow thread-start speed)
  double torque_limit_Nm = 0.1;    // 12x the free run-down torque of M6 measured here (docs/scenes.md)
  ThreadingLimits limits;
};

// What the cell knows of the hole (scene section `localization:`): the true pose
// plus an error drawn per episode, N(0, σ²) on each of the hole's lateral axes and
// tilts. The defaults are assumed, as the start perturbation's: σ = 33 µm, a third
// of the Panda's ±0.1 mm ISO 9283 pose repeatability (Franka datasheet) as a
// touch-probing error, and 0.1 mrad, 0.1 mm over the 0.85 m reach.
struct LocalizationConfig {
  double position_sigma_m = 33e-6;
  double tilt_sigma_rad = 1e-4;
  std::uint64_t seed = 0;  // the episode's (bench: from its seed)
};
// The estimated hole pose: X_WH with the error of `loc`'s seed (the same seed, the
// same error).
Isometry3 estimateHolePose(const Isometry3& X_WH, const LocalizationConfig& loc);

struct PegInHoleConfig {
  PegInHoleConfig() {
    sim.loop.substeps = 1;         // 1 ms physics steps: docs/contact.md, "Faster settings"
    sim.solver.iterations = 30;
    sim.solver.erp = 0.5;          // measured: halves interference penetration vs 0.2 (docs/contact.md)
  }
  SimulationConfig sim;
  meshes::PartPairSpec parts;
  ContactSettings contact;
  Isometry3 X_WH = Isometry3(Eigen::Translation3d(-0.216, -0.340, 0.20));  // paper table I: x, y
  double approach_m = 1e-3;         // initial tip height above the entry (negative: inside the hole)
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();   // initial lateral tip offset (world x, y)
  Eigen::Vector2d misalign_rad = Eigen::Vector2d::Zero();  // initial tilt about world x, y
  double yaw_rad = 0;               // initial rotation of the part about its own axis
  LocalizationConfig localization;  // the estimate of X_WH controllers receive
  // The seating phase's driver (docs/scenes.md, "Start of an episode"): the scripted stiff
  // hold (rigid joints), or an impedance hold of the start pose feeding the push
  // (the task-space layer: x, y and the rotations on hold), which flexible joints
  // need; auto picks by the joints; none: no seating, the controller under test
  // from the first cycle (the paper's protocol, with start.approach_m > 0).
  enum class Seating { kAuto, kScripted, kImpedance, kNone } seating = Seating::kAuto;
  bool impedanceSeating() const {
    return seating == Seating::kImpedance || (seating == Seating::kAuto && sim.arm.compliance.joint.enabled);
  }
  // When the seating hands over, and how (start.*): once the part rests (its tip
  // slower than rest_speed_m_s and the sensed |F| within a band of rest_band_N,
  // for rest_window_s) carrying at least half the push, on the entry or jammed
  // in the bore. A part that slides on slide_m past both chamfers (flexible
  // joints; not a screw) is braked there instead (the push withdrawn, its
  // velocity held at zero) and handed over once at rest. Then the pusher's
  // command is blended into the controller's over handover_s.
  struct HandOverRule {
    double handover_s = 0.02;       // 20 cycles: per cycle at most 1.5/20 of the difference
    double rest_window_s = 0.02;
    double rest_speed_m_s = 0.5e-3;
    double rest_band_N = 0.5;
    double slide_m = 1e-3;
  } handover;
  // A keyed connector pair (meshes/connector.h: "usb_a", "rj45") instead of the
  // graded peg: the plug is the peg, the receptacle the block, the mating depth
  // the target. Empty: the peg-in-hole pair of `parts`.
  std::string connector;
  bool latch = true;                // a latching connector's spring latch (false: no catch at all)
  // An ISO metric screw and tapped nut block (meshes/thread.h: "M4" ... "M12")
  // instead: the screw is the peg, the nut the block, its height the target.
  std::string thread;
  ScrewDrive drive;                 // needs `thread` and sim.arm.spindle.enabled
  double peg_density_kg_m3 = 7850;  // steel
  Vector7 q_seed = (Vector7() << -2.136, 0.2, 0, -2.0, 0, 2.2, -1.35).finished();
  // Steps of one unit in the last place on each initial joint angle after the
  // inverse kinematics (−1, 0, +1): a perturbation at rounding level.
  Eigen::Matrix<int, 7, 1> q0_ulp = Eigen::Matrix<int, 7, 1>::Zero();
  int penetration_every = 10;       // cycles between geometric penetration measurements
  double penetration_spacing_m = 0.5e-3;
  // Share the parts' meshes, samples and probes with earlier episodes of this
  // process that had the same parts (the same bits; false builds them anew).
  bool share_part_assets = true;
};

// How the seating phase ended (PegInHoleScene::seat).
struct Seating {
  enum class End { kNone, kRest, kBraked, kPhaseEnd } end = End::kNone;
  long cycles = 0;
  double time_s = 0;
  double force_N = 0;  // sensed |F| at the hand-over
  // The pusher, to be blended out (Simulation::handOver); null without seating.
  std::unique_ptr<controllers::Controller> pusher;
  const char* endName() const;  // none | rest | braked | phase_end
};

// The insertion state, measured geometrically from the poses (not from contacts).
struct InsertionState {
  double depth_m = 0;        // depth of the peg tip below the entry, along the hole axis
  double lateral_m = 0;      // distance of the tip from the hole axis
  double tilt_rad = 0;       // angle between the peg and hole axes
  double twist_rad = 0;      // rotation of the part about the hole axis since the start (unwrapped)
  int contacts = 0;          // contact points between peg and block in the last step
  double penetration_m = 0;  // deepest penetration at the last measurement (>= 0)
  Vector3 contact_force_W = Vector3::Zero();  // sum of contact forces on the peg, last step
  double latch_deflection_m = 0;  // a latching connector's catch (scenes/latch.h)
  bool latched = false;
};

// One contact point on the part at the end of the last step: where, the normal
// onto the part, and the normal force (the solver's impulse over the substep).
struct ContactSample {
  Vector3 p_W;
  Vector3 n_W;
  double force_N;
};

// A connector's latch (latch.h) as a force element on the part: it computes its
// force from the part's pose and velocity at the start of each substep.
class LatchElement final : public BodyForceElement {
 public:
  LatchElement(const Arm& arm, SpringLatch& latch, const Isometry3& X_WH, const std::string& part_link,
               const Isometry3& X_LP)
      : BodyForceElement("latch", arm, arm.bodyOf(part_link)), latch_(latch), X_WH_(X_WH), part_link_(part_link),
        X_LP_(X_LP) {}

 protected:
  void update() override;

 private:
  SpringLatch& latch_;
  Isometry3 X_WH_;
  std::string part_link_;
  Isometry3 X_LP_;
};

class PegInHoleScene {
 public:
  explicit PegInHoleScene(const PegInHoleConfig& config);  // throws naming the bad field
  ~PegInHoleScene();

  Simulation& sim() { return *sim_; }
  const Simulation& sim() const { return *sim_; }
  const PegInHoleConfig& config() const { return config_; }
  const meshes::PartPair& parts() const { return parts_; }  // the pair's geometry (its meshes: the parts)
  const MatingPair& pair() const { return *pair_; }          // what the pair is and does
  const meshes::Part& part() const { return *peg_; }         // in its frame P
  const meshes::Part& holder() const { return *block_; }     // in the hole frame H
  double targetDepth_m() const { return parts_.hole_geometry.depth_m; }  // mating depth for connectors
  // A connector's specified maximum insertion force (0: none or not a connector),
  // and whether it latches (its latch is then a SpringLatch).
  double maxInsertionForce_N() const { return max_insertion_force_N_; }
  const SpringLatch* latch() const { return latch_.get(); }
  double pegMass_kg() const { return peg_mass_; }

  // One control cycle, then the insertion state (penetration every N cycles).
  controllers::UpdateStatus cycle(controllers::Controller& controller);
  // The seating phase (docs/scenes.md, "Start of an episode"): a pusher brings the
  // part onto the entry with push_N along the hole's axis, for at most max_s, until
  // it rests there or slides on (config().handover); `after_cycle` runs after each
  // of its cycles. A screw's spindle stays locked. Without seating (max_s = 0 or
  // start.seating: none) nothing runs and the result has no pusher.
  Seating seat(double max_s, double push_N, const std::function<void()>& after_cycle = {});
  // Both chamfers' depth: past it the part is in the bore.
  double chamfersDepth_m() const { return parts_.peg_geometry.chamfer_m + parts_.hole_geometry.chamfer_m; }
  const InsertionState& state() const { return state_; }
  double maxPenetration_m() const { return max_penetration_; }
  // Deepest penetration now, measured with dense samples of both parts.
  double measurePenetration() const;
  Isometry3 X_WP() const;
  Isometry3 X_HP() const;
  // The part's contact points of the last step with a normal force (replaces `out`).
  void contacts(std::vector<ContactSample>& out) const;

 private:
  void updateState(bool measure);

  PegInHoleConfig config_;
  std::unique_ptr<MatingPair> pair_;
  meshes::PartPair parts_;
  std::shared_ptr<const meshes::Part> peg_, block_;
  double peg_mass_ = 0;
  Isometry3 X_SP_;
  std::string part_link_;  // the link that carries the part: its own body, the spindle rotor or the sensor link
  Isometry3 X_LP_;         // the part in that link's frame
  std::unique_ptr<Simulation> sim_;
  std::unique_ptr<GradedPartShape> block_shape_;
  std::unique_ptr<btCollisionObject> block_object_;
  std::shared_ptr<const detail::PartAssets> assets_;  // the parts, their samples and probes (shared)
  InsertionState state_;
  double max_penetration_ = 0;
  double max_insertion_force_N_ = 0;
  std::unique_ptr<SpringLatch> latch_;
  double yaw_prev_ = 0;
  bool yaw_started_ = false;
};

}  // namespace fitbench::scenes
