// A connector's spring latch as a massless compliant element (issue #7), acting
// between the plug and the receptacle's lip outside Bullet's contact:
// - deflection δ: how far the catch (undeflected, meshes::LatchSpec) must be
//   pushed towards the plug's −y to clear the lip, from points along its top
//   profile placed by the plug's pose in the receptacle (tilt and turn included);
// - the lip pushes the catch with a force whose −y part is the spring's k·δ
//   (stiffer, `bottom_stiffness`, beyond the travel) and whose axial part follows
//   from the surface it touches: on the front ramp (slope s) k·δ·(s + σμ)/(1 − σμs),
//   on the flat top σμ·k·δ, σ the sign of the sliding; the massless catch passes
//   all of it to the plug;
// - latched: the catch has passed the lip and sprung back; pulled back, its square
//   back face meets the lip's inner face (penalty `hold_stiffness`, ours).
#pragma once

#include "fitbench/common/types.h"
#include "fitbench/meshes/connector.h"

namespace fitbench::scenes {


struct LatchOutput {
  Vector3 f_H = Vector3::Zero();  // force on the plug, receptacle frame H [N]
  Vector3 p_H = Vector3::Zero();  // where it acts
  double deflection_m = 0;        // δ (0: at rest)
  bool latched = false;           // passed the lip and sprung back behind it
};

class SpringLatch {
 public:
  SpringLatch(const meshes::LatchSpec& spec, double friction, double hold_stiffness_N_m = 1e5,
              double bottom_stiffness_N_m = 1e5);
  // X_HP: plug in the receptacle frame; v_H: velocity of the plug along H's axes.
  const LatchOutput& update(const Isometry3& X_HP, const Vector3& v_H);
  const LatchOutput& output() const { return out_; }
  const meshes::LatchSpec& spec() const { return spec_; }

 private:
  double topAt(double z_P) const;  // undeflected catch top at z along the plug
  meshes::LatchSpec spec_;
  double mu_, k_hold_, k_bottom_;
  LatchOutput out_;
  bool behind_lip_ = false;  // the catch's back face has passed the lip's inner face
};

}  // namespace fitbench::scenes
