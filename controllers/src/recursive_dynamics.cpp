#include "recursive_dynamics.h"

#include "sincos.h"
#include "spatial_inertia.h"

#include <kdl_parser/kdl_parser.hpp>

#include <cmath>
#include <stdexcept>

namespace fitbench::controllers::detail {

namespace {

Matrix3 toEigen(const KDL::Rotation& R) {
  Matrix3 M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = R(r, c);
  return M;
}
Vector3 toEigen(const KDL::Vector& v) { return Vector3(v.x(), v.y(), v.z()); }

Matrix3 skew(const Vector3& v) {
  Matrix3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

}  // namespace

RecursiveChain RecursiveChain::fromKdl(const KDL::Chain& chain, int sensor_segment, const Vector3& gravity_B) {
  // First as KDL has it: per joint, pre (previous body -> joint axis line
  // origin), axis, post (-> body frame), the body inertia in the body frame.
  struct Raw {
    Isometry3 pre, post;
    Vector3 axis;
    KDL::RigidBodyInertia inertia = KDL::RigidBodyInertia::Zero();
  };
  std::array<Raw, kNumJoints> raw;
  KDL::Frame pending = KDL::Frame::Identity();  // last body frame -> current segment tip
  int j = -1;
  KDL::Frame X_7S = KDL::Frame::Identity();
  bool have_sensor = false;
  auto iso = [](const KDL::Frame& f) {
    Isometry3 X = Isometry3::Identity();
    X.linear() = toEigen(f.M);
    X.translation() = toEigen(f.p);
    return X;
  };
  for (std::size_t s = 0; s < chain.segments.size(); ++s) {
    const KDL::Segment& seg = chain.segments[s];
    const KDL::Joint& joint = seg.getJoint();
    if (joint.getType() == KDL::Joint::None) {
      const KDL::Frame X_body_seg = pending * seg.getFrameToTip();
      if (j >= 0) raw[j].inertia = raw[j].inertia + X_body_seg * seg.getInertia();  // rides on the body
      pending = X_body_seg;
    } else {
      if (joint.getType() != KDL::Joint::RotAxis && joint.getType() != KDL::Joint::RotX &&
          joint.getType() != KDL::Joint::RotY && joint.getType() != KDL::Joint::RotZ)
        throw std::runtime_error("recursive dynamics: joint '" + joint.getName() + "' is not revolute");
      if (++j >= kNumJoints) throw std::runtime_error("recursive dynamics: more than 7 joints");
      // KDL: segment pose = Tr(o) Rot(a, q) Tr(-o) f_tip, in the segment's base frame.
      const KDL::Vector o = joint.JointOrigin();
      raw[j].pre = iso(pending * KDL::Frame(o));
      raw[j].post = iso(KDL::Frame(-o) * seg.getFrameToTip());
      raw[j].axis = toEigen(joint.JointAxis()).normalized();
      raw[j].inertia = seg.getInertia();
      pending = KDL::Frame::Identity();
    }
    if (static_cast<int>(s) == sensor_segment) {
      X_7S = pending;
      have_sensor = j == kNumJoints - 1;
    }
  }
  if (j != kNumJoints - 1) throw std::runtime_error("recursive dynamics: fewer than 7 joints");
  if (!have_sensor) throw std::runtime_error("recursive dynamics: the sensor lies before the last joint");

  // Then in joint frames with z along the axis: Rot(a, q) = R_a Rz(q) R_aᵀ.
  RecursiveChain rc;
  rc.gravity_B = gravity_B;
  Isometry3 prev_body_in_Q = Isometry3::Identity();  // previous body frame in Q_{i-1}
  for (int i = 0; i < kNumJoints; ++i) {
    const Matrix3 R_a = Eigen::Quaterniond::FromTwoVectors(Vector3::UnitZ(), raw[i].axis).toRotationMatrix();
    Isometry3 A = Isometry3::Identity();
    A.linear() = R_a;
    const Isometry3 C = prev_body_in_Q * raw[i].pre * A;
    Joint& jt = rc.joints[i];
    jt.R_C = C.linear();
    jt.p_C = C.translation();
    jt.R_C_is_permutation = true;
    for (int k = 0; k < 3; ++k) {
      int n_big = 0;
      for (int r = 0; r < 3; ++r) {
        const double v = jt.R_C(r, k);
        if (std::fabs(std::fabs(v) - 1.0) < 1e-12) {
          jt.perm[k] = r;
          jt.sign(k) = v > 0 ? 1.0 : -1.0;
          ++n_big;
        } else if (std::fabs(v) > 1e-12) {
          n_big = -1;
          break;
        }
      }
      if (n_big != 1) jt.R_C_is_permutation = false;
    }
    if (jt.R_C_is_permutation) {  // snap: the 1e-17 residues of cos(π/2) are rounding noise
      jt.R_C.setZero();
      for (int k = 0; k < 3; ++k) jt.R_C(jt.perm[k], k) = jt.sign(k);
    }
    const Isometry3 body_in_Q = A.inverse() * raw[i].post;
    jt.mass = raw[i].inertia.getMass();
    const Vector3 com_b = jt.mass > 0 ? toEigen(raw[i].inertia.getCOG()) : Vector3::Zero();
    Matrix3 I_o;  // about the body origin
    const KDL::RotationalInertia& Io = raw[i].inertia.getRotationalInertia();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) I_o(r, c) = Io.data[3 * r + c];
    const Matrix3 I_com_b = I_o + jt.mass * skew(com_b) * skew(com_b);  // parallel axes
    jt.com = body_in_Q * com_b;
    jt.I_com = body_in_Q.linear() * I_com_b * body_in_Q.linear().transpose();
    prev_body_in_Q = body_in_Q;
  }
  const Isometry3 X_QT = prev_body_in_Q * iso(pending), X_QS = prev_body_in_Q * iso(X_7S);
  rc.R_7T = X_QT.linear();
  rc.p_7T = X_QT.translation();
  rc.R_7S = X_QS.linear();
  rc.p_7S = X_QS.translation();
  for (int i = 0; i < kNumJoints; ++i) {
    const Joint& jt = rc.joints[i];
    rc.lanes.mass[i] = jt.mass;
    for (int k = 0; k < 3; ++k) rc.lanes.com[k][i] = jt.com(k);
    const double I6[6] = {jt.I_com(0, 0), jt.I_com(1, 1), jt.I_com(2, 2),
                          jt.I_com(0, 1), jt.I_com(0, 2), jt.I_com(1, 2)};
    for (int k = 0; k < 6; ++k) rc.lanes.I_com[k][i] = I6[k];
  }
  return rc;
}

RecursiveChain RecursiveChain::fromUrdf(const std::string& xml, const std::string& base_link,
                                        const std::string& tool_link, const std::string& sensor_link,
                                        const Vector3& gravity_B) {
  KDL::Tree tree;
  KDL::Chain chain;
  if (!kdl_parser::treeFromString(xml, tree)) throw std::runtime_error("recursive dynamics: not a valid URDF");
  if (!tree.getChain(base_link, tool_link, chain))
    throw std::runtime_error("recursive dynamics: no chain " + base_link + " -> " + tool_link);
  int sensor = -1;
  for (std::size_t i = 0; i < chain.segments.size(); ++i)
    if (chain.segments[i].getName() == sensor_link) sensor = static_cast<int>(i);
  return fromKdl(chain, sensor, gravity_B);
}

namespace {

// Plain 3-vectors and matrices for the kernel: Eigen's fixed 3-vectors under
// SSE2 spend more instructions shuffling half-filled registers than computing
// (callgrind: 2.3 instructions per flop against 1.3 here).
struct V3 {
  double x, y, z;
};
inline V3 operator+(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(double s, const V3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline V3& operator+=(V3& a, const V3& b) { return a = a + b; }
inline double dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline V3 v3(const Vector3& v) { return {v.x(), v.y(), v.z()}; }

struct M3 {  // by columns
  V3 c[3];
  V3 operator*(const V3& v) const { return v.x * c[0] + v.y * c[1] + v.z * c[2]; }
};
inline M3 m3(const Matrix3& A) { return {{v3(A.col(0)), v3(A.col(1)), v3(A.col(2))}}; }

struct S3 {  // symmetric: xx, yy, zz, xy, xz, yz
  double xx, yy, zz, xy, xz, yz;
  V3 operator*(const V3& v) const {
    return {xx * v.x + xy * v.y + xz * v.z, xy * v.x + yy * v.y + yz * v.z, xz * v.x + yz * v.y + zz * v.z};
  }
  S3& operator+=(const S3& o) {
    xx += o.xx, yy += o.yy, zz += o.zz, xy += o.xy, xz += o.xz, yz += o.yz;
    return *this;
  }
};

using Body = SpatialInertia<double, V3, S3>;
inline void add(Body& a, const Body& b) {
  a.m += b.m;
  a.h += b.h;
  a.I += b.I;
}

}  // namespace

void computeRecursiveScalar(const RecursiveChain& ch, const Vector7& q, const Vector7& qd, const RecursiveOutput& out) {
  // Forward kinematics: joint axes z_i, origins o_i, motion axes' linear parts
  // sv_i = o_i × z_i, and the bodies' inertias in B.
  V3 z[kNumJoints], o[kNumJoints], sv[kNumJoints];
  Body I[kNumJoints];
  M3 R{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  V3 p{0, 0, 0};
  const bool need_inertia = out.M || out.g || out.c;
  for (int i = 0; i < kNumJoints; ++i) {
    const auto& jt = ch.joints[i];
    p += R * v3(jt.p_C);
    o[i] = p;
    double s, c;
    sinCos(q(i), s, c);
    // R <- R C_i Rz(q_i)
    V3 x, y;
    if (jt.R_C_is_permutation) {
      x = jt.sign(0) * R.c[jt.perm[0]];
      y = jt.sign(1) * R.c[jt.perm[1]];
      R.c[2] = jt.sign(2) * R.c[jt.perm[2]];
    } else {
      const M3 C = m3(jt.R_C);
      x = R * C.c[0];
      y = R * C.c[1];
      R.c[2] = R * C.c[2];
    }
    R.c[0] = c * x + s * y;
    R.c[1] = c * y - s * x;
    z[i] = R.c[2];
    sv[i] = cross(o[i], z[i]);
    if (need_inertia) {
      const double m = jt.mass;
      const V3 cm = p + R * v3(jt.com);
      // I_O = R I_com Rᵀ + m (|c|² 1 − c cᵀ)
      const M3 Ic = m3(jt.I_com);
      const M3 RI{{R * Ic.c[0], R * Ic.c[1], R * Ic.c[2]}};  // R I_com; (R I_com Rᵀ)_rk = row_r(RI) · row_k(R)
      auto row = [](const M3& A, int r) {
        return r == 0 ? V3{A.c[0].x, A.c[1].x, A.c[2].x}
                      : r == 1 ? V3{A.c[0].y, A.c[1].y, A.c[2].y} : V3{A.c[0].z, A.c[1].z, A.c[2].z};
      };
      const V3 a0 = row(RI, 0), a1 = row(RI, 1), a2 = row(RI, 2);
      const V3 r0 = row(R, 0), r1 = row(R, 1), r2 = row(R, 2);
      const double cc = dot(cm, cm);
      Body& b = I[i];
      b.m = m;
      b.h = m * cm;
      b.I.xx = dot(a0, r0) + m * (cc - cm.x * cm.x);
      b.I.yy = dot(a1, r1) + m * (cc - cm.y * cm.y);
      b.I.zz = dot(a2, r2) + m * (cc - cm.z * cm.z);
      b.I.xy = dot(a0, r1) - m * cm.x * cm.y;
      b.I.xz = dot(a0, r2) - m * cm.x * cm.z;
      b.I.yz = dot(a1, r2) - m * cm.y * cm.z;
    }
  }
  const V3 p_T = p + R * v3(ch.p_7T);
  auto toEigen3 = [](const V3& v) { return Vector3(v.x, v.y, v.z); };
  auto rotation = [&](const Matrix3& R_7X) {
    Matrix3 out_R;
    for (int k = 0; k < 3; ++k) out_R.col(k) = toEigen3(R * v3(R_7X.col(k)));
    return out_R;
  };
  if (out.X_BT) {
    out.X_BT->linear() = rotation(ch.R_7T);
    out.X_BT->translation() = toEigen3(p_T);
    out.X_BT->makeAffine();
  }
  if (out.X_BS) {
    out.X_BS->linear() = rotation(ch.R_7S);
    out.X_BS->translation() = toEigen3(p + R * v3(ch.p_7S));
    out.X_BS->makeAffine();
  }
  if (out.J)
    for (int i = 0; i < kNumJoints; ++i) {
      const V3 l = cross(z[i], p_T - o[i]);
      double* col = out.J->col(i).data();
      col[0] = l.x, col[1] = l.y, col[2] = l.z, col[3] = z[i].x, col[4] = z[i].y, col[5] = z[i].z;
    }

  if (out.M || out.g) {
    // Composite inertias from the tip: Iᶜ_j = Σ_{k >= j} I_k.
    Body Ic{0, {0, 0, 0}, {0, 0, 0, 0, 0, 0}};
    const V3 g_B = v3(ch.gravity_B);
    for (int j = kNumJoints - 1; j >= 0; --j) {
      add(Ic, I[j]);
      if (out.g) (*out.g)(j) = -dot(z[j], cross(Ic.h - Ic.m * o[j], g_B));
      if (out.M) {
        V3 n, f;
        Ic.apply(z[j], sv[j], n, f);  // F_j = Iᶜ_j S_j
        double* Mj = out.M->col(j).data();
#pragma GCC unroll 8
        for (int i = 0; i <= j; ++i) {
          const double Mij = dot(z[i], n) + dot(sv[i], f);
          Mj[i] = Mij;
          (*out.M)(j, i) = Mij;
        }
      }
    }
  }
  if (out.c || out.Jdot_qdot) {
    // Newton–Euler with q̈ = 0, no gravity: velocities and bias accelerations out,
    // forces back.
    V3 w[kNumJoints], v[kNumJoints], aw[kNumJoints], av[kNumJoints];
    V3 wi{0, 0, 0}, vi{0, 0, 0}, awi{0, 0, 0}, avi{0, 0, 0};
    for (int i = 0; i < kNumJoints; ++i) {
      const V3 sw = qd(i) * z[i], sl = qd(i) * sv[i];
      wi += sw;
      vi += sl;
      // A_i = A_{i-1} + V_i × S_i q̇_i
      awi += cross(wi, sw);
      avi += cross(wi, sl) + cross(vi, sw);
      w[i] = wi;
      v[i] = vi;
      aw[i] = awi;
      av[i] = avi;
    }
    if (out.Jdot_qdot) {
      // Classical acceleration of T's origin from the spatial one at B's origin.
      const V3 v_T = v[6] + cross(w[6], p_T);
      const V3 a = av[6] + cross(aw[6], p_T) + cross(w[6], v_T);
      *out.Jdot_qdot << a.x, a.y, a.z, aw[6].x, aw[6].y, aw[6].z;
    }
    if (out.c) {
      V3 Fn{0, 0, 0}, Ff{0, 0, 0};
      for (int i = kNumJoints - 1; i >= 0; --i) {
        V3 n, f, hn, hf;
        I[i].apply(aw[i], av[i], n, f);  // I A
        I[i].apply(w[i], v[i], hn, hf);  // momentum I V
        // + V ×* (I V): [w × hn + v × hf; w × hf]
        Fn += n + cross(w[i], hn) + cross(v[i], hf);
        Ff += f + cross(w[i], hf);
        (*out.c)(i) = dot(z[i], Fn) + dot(sv[i], Ff);
      }
    }
  }
}

}  // namespace fitbench::controllers::detail
