#include "fitbench/scenes/latch.h"
#include "fitbench/common/input_error.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fitbench::scenes {

SpringLatch::SpringLatch(const meshes::LatchSpec& spec, double friction, double hold_stiffness_N_m,
                         double bottom_stiffness_N_m)
    : spec_(spec), mu_(friction), k_hold_(hold_stiffness_N_m), k_bottom_(bottom_stiffness_N_m) {
  if (!spec.present) throw InputError("SpringLatch: the connector has no latch");
  if (!(spec.stiffness_N_m > 0) || !(spec.travel_m > 0) || !(spec.z_back_m > spec.z_front_m) ||
      !(spec.ramp_length_m > 0) || spec.ramp_length_m > spec.z_back_m - spec.z_front_m)
    throw InputError("SpringLatch: bad latch geometry or stiffness");
  if (!(friction >= 0) || mu_ * spec.ramp_rise_m / spec.ramp_length_m >= 1.0)
    throw InputError("SpringLatch: friction must be >= 0 and below the ramp's self-locking limit");
}

double SpringLatch::topAt(double z) const {
  const double ramp_end = spec_.z_front_m + spec_.ramp_length_m;
  if (z >= ramp_end) return spec_.y_top_m;
  return spec_.y_top_m - spec_.ramp_rise_m * (ramp_end - z) / spec_.ramp_length_m;
}

const LatchOutput& SpringLatch::update(const Isometry3& X_HP, const Vector3& v_H) {
  out_ = LatchOutput{};
  const meshes::LatchSpec& s = spec_;
  const double slope = s.ramp_rise_m / s.ramp_length_m;
  // The plug's axes in H: y (the catch's travel, reversed) and z (along the plug).
  const Vector3 y_H = X_HP.linear().col(1), z_H = X_HP.linear().col(2);
  // Deflection: the deepest overlap of the catch's top profile with the lip.
  constexpr int kAlong = 96;
  double delta = 0, z_contact = 0;
  for (int i = 0; i <= kAlong; ++i) {
    const double z = s.z_front_m + (s.z_back_m - s.z_front_m) * i / kAlong;
    for (double x : {-s.half_width_m, 0.0, s.half_width_m}) {
      const Vector3 p = X_HP * Vector3(x, topAt(z), z);
      if (std::abs(p.x()) > s.lip_half_width_m || p.z() > 0 || p.z() < s.lip_z_inner_m) continue;
      const double d = (p.y() - s.lip_bottom_y_m) / std::max(y_H.y(), 1e-3);  // along the catch's travel
      if (d > delta) {
        delta = d;
        z_contact = z;
      }
    }
  }
  // Where the catch's back face is: behind the lip's inner face once passed.
  const Vector3 back_H = X_HP * Vector3(0, s.y_top_m, s.z_back_m);
  if (back_H.z() < s.lip_z_inner_m && delta <= 0) behind_lip_ = true;
  if (back_H.z() > 0) behind_lip_ = false;  // out of the jack (released by hand, say)
  const bool catch_up = back_H.y() > s.lip_bottom_y_m;
  if (behind_lip_ && catch_up && back_H.z() > s.lip_z_inner_m) {
    // Pulled back while latched: the square back face bears on the lip's inner
    // face; nothing pushes the catch down (releasing it takes a finger).
    const double overlap = back_H.z() - s.lip_z_inner_m;
    out_.f_H = -k_hold_ * overlap * z_H;
    out_.p_H = back_H;
    out_.latched = true;
    return out_;
  }
  out_.deflection_m = std::max(delta, 0.0);
  if (delta > 0) {
    const double k = s.stiffness_N_m;
    const double n = k * std::min(delta, s.travel_m) + k_bottom_ * std::max(0.0, delta - s.travel_m);
    // Sliding of the lip along the plug's z, relative to the plug: σ = +1 while
    // inserting (the lip moves towards the catch's back); regularised at 1 mm/s.
    const double sigma = std::tanh(-v_H.dot(z_H) / 1e-3);
    const bool on_ramp = z_contact < s.z_front_m + s.ramp_length_m - 1e-9;
    const double axial = on_ramp ? n * (slope + sigma * mu_) / (1 - sigma * mu_ * slope) : sigma * mu_ * n;
    out_.f_H = -n * y_H + axial * z_H;  // pushes the catch (and the plug) down and back out
    out_.p_H = X_HP * Vector3(0, s.lip_bottom_y_m, z_contact);
  }
  out_.latched = behind_lip_ && catch_up && delta <= 0;
  return out_;
}

}  // namespace fitbench::scenes
