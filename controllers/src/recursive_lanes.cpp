// The recursive model one lane per joint (AVX2 and FMA, x86-64-v3). Once the
// joint frames are known, each body's inertia in B, its composite-inertia
// column, its gravity and Newton–Euler terms are independent of the other
// bodies', so they run with joint i in lane i of two 4-wide registers (lanes
// 0-3 and 4-7; lane 7 is an empty body). The sums along the chain (composite
// inertias, velocities, forces) are prefix and suffix sums across the lanes.
// The forward kinematics stays a chain, with each 3-vector in one register
// [x, y, z, 0], and is transposed into lanes in registers: lanes filled by
// scalar stores and read back as vectors would stall store forwarding.
// Same equations as computeRecursiveScalar (recursive_dynamics.cpp); another
// order of summation, so the results differ from it in their last bits.
#include "recursive_dynamics.h"

#if FITBENCH_RECURSIVE_LANES

#include <immintrin.h>

#include <cmath>

#include "sincos.h"
#include "spatial_inertia.h"

namespace fitbench::controllers::detail {

namespace {

using d4 = __m256d;

inline d4 bc(double x) { return _mm256_set1_pd(x); }
inline d4 bc(const double* x) { return _mm256_broadcast_sd(x); }
inline d4 zero() { return _mm256_setzero_pd(); }

// Eight lanes: a = joints 0-3, b = joints 4-7.
struct L {
  d4 a, b;
};
inline L operator+(const L& x, const L& y) { return {x.a + y.a, x.b + y.b}; }
inline L operator-(const L& x, const L& y) { return {x.a - y.a, x.b - y.b}; }
inline L operator*(const L& x, const L& y) { return {x.a * y.a, x.b * y.b}; }
inline L load(const std::array<double, 8>& v) { return {_mm256_loadu_pd(v.data()), _mm256_loadu_pd(v.data() + 4)}; }
inline L load7(const double* v) {  // lane 7 zero, no read past v[6]
  return {_mm256_loadu_pd(v), _mm256_maskload_pd(v + 4, _mm256_setr_epi64x(-1, -1, -1, 0))};
}
inline void store(const L& x, double* out8) {
  _mm256_storeu_pd(out8, x.a);
  _mm256_storeu_pd(out8 + 4, x.b);
}
inline void store7(const L& x, double* out7) {
  _mm256_storeu_pd(out7, x.a);
  _mm256_maskstore_pd(out7 + 4, _mm256_setr_epi64x(-1, -1, -1, 0), x.b);
}

// Σ_{k <= i} x_k in lane i.
inline L prefixSum(const L& x) {
  auto step = [](d4 v) {
    v = v + _mm256_blend_pd(_mm256_permute4x64_pd(v, _MM_SHUFFLE(2, 1, 0, 0)), zero(), 0b0001);  // [0 v0 v1 v2]
    return v + _mm256_permute2f128_pd(v, v, 0x08);                                            // [0 0 v0 v1]
  };
  const d4 a = step(x.a);
  return {a, step(x.b) + _mm256_permute4x64_pd(a, _MM_SHUFFLE(3, 3, 3, 3))};
}
// Σ_{k >= i} x_k in lane i.
inline L suffixSum(const L& x) {
  auto step = [](d4 v) {
    v = v + _mm256_blend_pd(_mm256_permute4x64_pd(v, _MM_SHUFFLE(3, 3, 2, 1)), zero(), 0b1000);  // [v1 v2 v3 0]
    return v + _mm256_permute2f128_pd(v, v, 0x81);                                            // [v2 v3 0 0]
  };
  const d4 b = step(x.b);
  return {step(x.a) + _mm256_permute4x64_pd(b, _MM_SHUFFLE(0, 0, 0, 0)), b};
}

struct L3 {
  L x, y, z;
};
inline L3 operator+(const L3& u, const L3& v) { return {u.x + v.x, u.y + v.y, u.z + v.z}; }
inline L3 operator-(const L3& u, const L3& v) { return {u.x - v.x, u.y - v.y, u.z - v.z}; }
inline L3 operator*(const L& s, const L3& v) { return {s * v.x, s * v.y, s * v.z}; }
inline L dot(const L3& u, const L3& v) { return u.x * v.x + u.y * v.y + u.z * v.z; }
inline L3 cross(const L3& u, const L3& v) {
  return {u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
}
inline L3 prefixSum(const L3& v) { return {prefixSum(v.x), prefixSum(v.y), prefixSum(v.z)}; }
inline L3 suffixSum(const L3& v) { return {suffixSum(v.x), suffixSum(v.y), suffixSum(v.z)}; }

struct LS3 {  // symmetric: xx, yy, zz, xy, xz, yz
  L xx, yy, zz, xy, xz, yz;
  L3 operator*(const L3& v) const {
    return {xx * v.x + xy * v.y + xz * v.z, xy * v.x + yy * v.y + yz * v.z, xz * v.x + yz * v.y + zz * v.z};
  }
};
inline LS3 suffixSum(const LS3& s) {
  return {suffixSum(s.xx), suffixSum(s.yy), suffixSum(s.zz), suffixSum(s.xy), suffixSum(s.xz), suffixSum(s.yz)};
}

using LBody = SpatialInertia<L, L3, LS3>;  // one rigid body per lane

// A 3-vector in one register, lane 3 zero.
inline d4 rotate(const d4 c[3], const double* v) { return c[0] * bc(v) + c[1] * bc(v + 1) + c[2] * bc(v + 2); }
inline d4 yzx(d4 v) { return _mm256_permute4x64_pd(v, _MM_SHUFFLE(3, 0, 2, 1)); }
inline d4 cross4(d4 u, d4 v) { return yzx(u * yzx(v) - yzx(u) * v); }

// Four registers [x y z w] to the lanes of x, y and z.
inline void transpose(d4 r0, d4 r1, d4 r2, d4 r3, d4& x, d4& y, d4& z) {
  const d4 t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);  // [x0 x1 z0 z1], [y0 y1 w0 w1]
  const d4 t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  x = _mm256_permute2f128_pd(t0, t2, 0x20);
  y = _mm256_permute2f128_pd(t1, t3, 0x20);
  z = _mm256_permute2f128_pd(t0, t2, 0x31);
}
inline L3 lanes(const d4 r[8]) {
  L3 v;
  transpose(r[0], r[1], r[2], r[3], v.x.a, v.y.a, v.z.a);
  transpose(r[4], r[5], r[6], r[7], v.x.b, v.y.b, v.z.b);
  return v;
}

inline double lane6(const L& x) { return _mm_cvtsd_f64(_mm256_extractf128_pd(x.b, 1)); }

void sinCos8(const Vector7& q, double* s8, double* c8) {
  const L ql = load7(q.data());
  d4 s, c;
  bool ok = sinCos4(ql.a, s, c);
  _mm256_storeu_pd(s8, s);
  _mm256_storeu_pd(c8, c);
  ok = sinCos4(ql.b, s, c) && ok;
  _mm256_storeu_pd(s8 + 4, s);
  _mm256_storeu_pd(c8 + 4, c);
  if (!ok)  // beyond the reduction's range: the scalar function's library fallback
    for (int i = 0; i < kNumJoints; ++i) sinCos(q(i), s8[i], c8[i]);
}

}  // namespace

void computeRecursiveLanes(const RecursiveChain& ch, const Vector7& q, const Vector7& qd, const RecursiveOutput& out) {
  alignas(32) double sn[8], cs[8];
  sinCos8(q, sn, cs);

  // Forward kinematics, a chain: R's columns and the joint origin, one register each.
  d4 Rx[8], Ry[8], Rz[8], o[8];
  d4 R[3] = {d4{1, 0, 0, 0}, d4{0, 1, 0, 0}, d4{0, 0, 1, 0}};
  d4 p = zero();
  for (int i = 0; i < kNumJoints; ++i) {
    const auto& jt = ch.joints[i];
    p = p + rotate(R, jt.p_C.data());
    d4 x, y;
    if (jt.R_C_is_permutation) {
      const d4 cols[3] = {R[0], R[1], R[2]};
      x = bc(jt.sign(0)) * cols[jt.perm[0]];
      y = bc(jt.sign(1)) * cols[jt.perm[1]];
      R[2] = bc(jt.sign(2)) * cols[jt.perm[2]];
    } else {
      x = rotate(R, jt.R_C.col(0).data());
      y = rotate(R, jt.R_C.col(1).data());
      R[2] = rotate(R, jt.R_C.col(2).data());
    }
    const d4 s = bc(&sn[i]), c = bc(&cs[i]);
    R[0] = c * x + s * y;
    R[1] = c * y - s * x;
    Rx[i] = R[0];
    Ry[i] = R[1];
    Rz[i] = R[2];
    o[i] = p;
  }
  Rx[7] = Ry[7] = Rz[7] = o[7] = zero();
  const d4 p_T = p + rotate(R, ch.p_7T.data());
  auto pose = [&](const Matrix3& R_7X, const Vector3& p_7X, Isometry3& X) {
    double* m = X.matrix().data();  // column-major 4×4; lane 3 of R's columns is zero
    for (int k = 0; k < 3; ++k) _mm256_storeu_pd(m + 4 * k, rotate(R, R_7X.col(k).data()));
    _mm256_storeu_pd(m + 12, _mm256_blend_pd(p + rotate(R, p_7X.data()), bc(1.0), 0b1000));
  };
  if (out.X_BT) pose(ch.R_7T, ch.p_7T, *out.X_BT);
  if (out.X_BS) pose(ch.R_7S, ch.p_7S, *out.X_BS);
  if (out.J) {
    // Column i = [z_i × (p_T − o_i); z_i]; each store's fourth lane is overwritten by the next.
    double* J = out.J->data();
    for (int i = 0; i < kNumJoints; ++i) {
      _mm256_storeu_pd(J + 6 * i, cross4(Rz[i], p_T - o[i]));
      if (i + 1 < kNumJoints)
        _mm256_storeu_pd(J + 6 * i + 3, Rz[i]);
      else
        _mm256_maskstore_pd(J + 6 * i + 3, _mm256_setr_epi64x(-1, -1, -1, 0), Rz[i]);
    }
  }
  if (!(out.M || out.g || out.c || out.Jdot_qdot)) return;

  // From here on one lane per joint.
  const L3 z = lanes(Rz), org = lanes(o);
  const L3 sv = cross(org, z);  // motion axes' linear parts at B's origin

  LBody I{};
  const bool need_inertia = out.M || out.g || out.c;
  if (need_inertia) {
    const L3 cx = lanes(Rx), cy = lanes(Ry);  // R_i's columns (z is the third)
    const auto& lc = ch.lanes;
    const L m = load(lc.mass);
    const L3 com{load(lc.com[0]), load(lc.com[1]), load(lc.com[2])};
    const L3 cm = org + L3{cx.x * com.x + cy.x * com.y + z.x * com.z, cx.y * com.x + cy.y * com.y + z.y * com.z,
                           cx.z * com.x + cy.z * com.y + z.z * com.z};
    // I_O = R I_com Rᵀ + m (|c|² 1 − c cᵀ); RI = R I_com by columns.
    const L Ixx = load(lc.I_com[0]), Iyy = load(lc.I_com[1]), Izz = load(lc.I_com[2]);
    const L Ixy = load(lc.I_com[3]), Ixz = load(lc.I_com[4]), Iyz = load(lc.I_com[5]);
    auto R_times = [&](const L& a, const L& b, const L& c) {
      return L3{cx.x * a + cy.x * b + z.x * c, cx.y * a + cy.y * b + z.y * c, cx.z * a + cy.z * b + z.z * c};
    };
    const L3 RI0 = R_times(Ixx, Ixy, Ixz), RI1 = R_times(Ixy, Iyy, Iyz), RI2 = R_times(Ixz, Iyz, Izz);
    // (R I Rᵀ)_rk = row_r(RI) · row_k(R)
    const L3 a0{RI0.x, RI1.x, RI2.x}, a1{RI0.y, RI1.y, RI2.y}, a2{RI0.z, RI1.z, RI2.z};
    const L3 r0{cx.x, cy.x, z.x}, r1{cx.y, cy.y, z.y}, r2{cx.z, cy.z, z.z};
    const L cc = dot(cm, cm);
    I.m = m;
    I.h = m * cm;
    I.I.xx = dot(a0, r0) + m * (cc - cm.x * cm.x);
    I.I.yy = dot(a1, r1) + m * (cc - cm.y * cm.y);
    I.I.zz = dot(a2, r2) + m * (cc - cm.z * cm.z);
    I.I.xy = dot(a0, r1) - m * cm.x * cm.y;
    I.I.xz = dot(a0, r2) - m * cm.x * cm.z;
    I.I.yz = dot(a1, r2) - m * cm.y * cm.z;
  }

  if (out.M || out.g) {
    // Composite inertias Iᶜ_j = Σ_{k >= j} I_k.
    const L mc = suffixSum(I.m);
    const L3 hc = suffixSum(I.h);
    if (out.g) {
      const L3 g_B{{bc(ch.gravity_B.x()), bc(ch.gravity_B.x())},
                   {bc(ch.gravity_B.y()), bc(ch.gravity_B.y())},
                   {bc(ch.gravity_B.z()), bc(ch.gravity_B.z())}};
      const L g = dot(z, cross(hc - mc * org, g_B));
      store7({zero() - g.a, zero() - g.b}, out.g->data());
    }
    if (out.M) {
      const LS3 Ic = suffixSum(I.I);
      const L3 n = Ic * z + cross(hc, sv), f = mc * sv - cross(hc, z);  // F_j = Iᶜ_j S_j
      // Row i of M_ij = S_iᵀ F_j, valid for j >= i, from S_i's components broadcast.
      alignas(32) double S[6][8], T[kNumJoints][8];
      store(z.x, S[0]), store(z.y, S[1]), store(z.z, S[2]);
      store(sv.x, S[3]), store(sv.y, S[4]), store(sv.z, S[5]);
      for (int i = 0; i < kNumJoints; ++i) {
        const d4 zx = bc(&S[0][i]), zy = bc(&S[1][i]), zz = bc(&S[2][i]);
        const d4 vx = bc(&S[3][i]), vy = bc(&S[4][i]), vz = bc(&S[5][i]);
        auto row = [&](int h) {
          auto pick = [h](const L& x) { return h ? x.b : x.a; };
          return zx * pick(n.x) + zy * pick(n.y) + zz * pick(n.z) + vx * pick(f.x) + vy * pick(f.y) + vz * pick(f.z);
        };
        if (i < 4) _mm256_store_pd(T[i], row(0));
        _mm256_store_pd(T[i] + 4, row(1));
      }
      Matrix7& M = *out.M;
      for (int j = 0; j < kNumJoints; ++j)
        for (int i = 0; i <= j; ++i) M(i, j) = M(j, i) = T[i][j];
    }
  }

  if (out.c || out.Jdot_qdot) {
    // Newton–Euler with q̈ = 0, no gravity: A_i = A_{i-1} + V_i × S_i q̇_i.
    const L qdl = load7(qd.data());
    const L3 sw = qdl * z, sl = qdl * sv;
    const L3 w = prefixSum(sw), v = prefixSum(sl);
    const L3 aw = prefixSum(cross(w, sw)), av = prefixSum(cross(w, sl) + cross(v, sw));
    if (out.Jdot_qdot) {
      // Classical acceleration of T's origin from the spatial one at B's origin.
      auto at6 = [](const L3& x) { return d4{lane6(x.x), lane6(x.y), lane6(x.z), 0.0}; };
      const d4 w6 = at6(w), v6 = at6(v), aw6 = at6(aw), av6 = at6(av);
      const d4 v_T = v6 + cross4(w6, p_T);
      const d4 a = av6 + cross4(aw6, p_T) + cross4(w6, v_T);
      double* jd = out.Jdot_qdot->data();
      alignas(32) double t[4];
      _mm256_store_pd(t, a);
      jd[0] = t[0], jd[1] = t[1], jd[2] = t[2];
      _mm256_store_pd(t, aw6);
      jd[3] = t[0], jd[4] = t[1], jd[5] = t[2];
    }
    if (out.c) {
      L3 n, f, hn, hf;
      I.apply(aw, av, n, f);  // I A
      I.apply(w, v, hn, hf);  // momentum I V
      // + V ×* (I V) = [w × hn + v × hf; w × hf], summed from the tip
      const L3 Fn = suffixSum(n + cross(w, hn) + cross(v, hf)), Ff = suffixSum(f + cross(w, hf));
      store7(dot(z, Fn) + dot(sv, Ff), out.c->data());
    }
  }
}

}  // namespace fitbench::controllers::detail

#endif  // FITBENCH_RECURSIVE_LANES
