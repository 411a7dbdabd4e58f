// A rigid body's spatial inertia about B's origin in B's axes, (m, h = m c, I_O),
// shared by both kernels of the recursive model: Scalar is a double per body
// (recursive_dynamics.cpp) or one lane per body (recursive_lanes.cpp); Vec and
// Sym supply +, −, Scalar * Vec, Sym * Vec and cross (found by argument lookup).
#pragma once

namespace fitbench::controllers::detail {

template <class Scalar, class Vec, class Sym>
struct SpatialInertia {
  Scalar m;
  Vec h;
  Sym I;
  // Momentum [n; p] of the motion [w; v].
  void apply(const Vec& w, const Vec& v, Vec& n, Vec& f) const {
    n = I * w + cross(h, v);
    f = m * v - cross(h, w);
  }
};

}  // namespace fitbench::controllers::detail
