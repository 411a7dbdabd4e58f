#include "fitbench/meshes/thread.h"
#include "fitbench/common/input_error.h"
#include "thread_detail.h"

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace fitbench::meshes {

namespace detail {
bool g_thread_full_scan = false;
}

namespace {

constexpr double kSqrt3 = 1.7320508075688772;

// The thread profile in the axial section: the boundary radius as a function of
// ζ = z − P θ / 2π (periodic in P), a tooth of the screw (or the space of the nut)
// centred on ζ = 0: r(ζ) = clamp(r2 − √3 (|ζ| − P/4), r_lo, r_hi).
struct Profile1D {
  double P, r2, r_lo, r_hi;
  bool external;  // screw: material inside r(ζ); nut: material outside
  double z0() const { return std::max(0.0, P / 4 + (r2 - r_hi) / kSqrt3); }  // half-width of the crest flat
  double z1() const { return std::min(P / 2, P / 4 + (r2 - r_lo) / kSqrt3); }  // where the root flat starts
  static double wrap(double zeta, double P) { return zeta - P * std::floor(zeta / P + 0.5); }
  double radius(double zeta) const {
    const double z = std::abs(wrap(zeta, P));
    return std::clamp(r2 - kSqrt3 * (z - P / 4), r_lo, r_hi);
  }
  // Signed distance in the (ζ, r) half-plane (negative in material), gradient (dζ, dr).
  double distance(double zeta, double r, Vector2* g) const {
    const double zw = wrap(zeta, P);
    const double a = z0(), b = z1();
    auto corners = [&](int k, Vector2 (&v)[6]) {
      const double s = k * P;
      v[0] = {s - P / 2, r_lo}, v[1] = {s - b, r_lo}, v[2] = {s - a, r_hi};
      v[3] = {s + a, r_hi}, v[4] = {s + b, r_lo}, v[5] = {s + P / 2, r_lo};
    };
    auto squared = [&](const Vector2& v0, const Vector2& v1, Vector2& delta) {
      const Vector2 ab = v1 - v0;
      const Vector2 ap = Vector2(zw, r) - v0;
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0 ? std::clamp(ap.dot(ab) / len2, 0.0, 1.0) : 0.0;
      delta = ap - t * ab;
      return delta.squaredNorm();
    };
    // The nearest of 15 segments (three periods of five), first in order among
    // equals. The segment of the central period over zw bounds the nearest from
    // above; a neighbouring period lies at least its ζ-gap away, and when that
    // gap, less a margin far above rounding, exceeds the bound, none of its
    // segments can be the nearest and the period is skipped: the result is that
    // of the full scan, to the bit.
    Vector2 v[6], delta_c;
    corners(0, v);
    int c = 0;
    while (c < 4 && zw > v[c + 1].x()) ++c;
    const double upper = squared(v[c], v[c + 1], delta_c);
    const double margin = 1e-9 * P;
    auto far = [&](double gap) { return gap - margin > 0 && (gap - margin) * (gap - margin) > upper; };
    const bool full = detail::g_thread_full_scan;
    double best2 = 1e300;
    Vector2 best_delta(0, 1);
    for (int k = -1; k <= 1; ++k) {
      if (!full && k != 0 && far(k < 0 ? zw + P / 2 : P / 2 - zw)) continue;
      corners(k, v);
      for (int i = 0; i < 5; ++i) {
        Vector2 delta;
        const double d2 = !full && k == 0 && i == c ? (delta = delta_c, upper) : squared(v[i], v[i + 1], delta);
        if (d2 < best2) {
          best2 = d2;
          best_delta = delta;
        }
      }
    }
    const double d = std::sqrt(best2);
    const bool inside = external ? r < radius(zw) : r > radius(zw);
    if (g) {
      Vector2 n = d > 0 ? Vector2(best_delta / d) : Vector2(0, external ? 1 : -1);
      *g = inside ? Vector2(-n) : n;
    }
    return inside ? -d : d;
  }
};

// Vertices of a helical surface on a grid (column k: angle θ_k; row j: a helix at
// a profile corner), clamped to z_lo <= z <= z_hi (rows beyond collapse onto the
// end planes with the profile radius there), with r overridden when outer_r > 0.
struct HelicalGrid {
  int N = 0, J = 0;
  std::vector<int> idx;  // [k * J + j]
  int at(int k, int j) const { return idx[static_cast<std::size_t>(k) * J + j]; }
};

HelicalGrid helicalGrid(TriangleMesh& m, const Profile1D& f, int N, double z_lo, double z_hi, double outer_r) {
  const double b[4] = {-f.z1(), -f.z0(), f.z0(), f.z1()};
  const int first = static_cast<int>(std::floor((z_lo - f.P) / f.P)) - 1;
  const int last = static_cast<int>(std::ceil(z_hi / f.P)) + 1;
  HelicalGrid g;
  g.N = N;
  g.J = 4 * (last - first);
  g.idx.resize(static_cast<std::size_t>(N) * g.J);
  for (int k = 0; k < N; ++k) {
    const double th = 2 * M_PI * k / N;
    for (int j = 0; j < g.J; ++j) {
      const double base = b[j % 4] + (first + j / 4) * f.P;
      double z = base + f.P * th / (2 * M_PI);
      double r = f.radius(base);
      if (z < z_lo || z > z_hi) {
        z = std::clamp(z, z_lo, z_hi);
        r = f.radius(z - f.P * th / (2 * M_PI));
      }
      if (outer_r > 0) r = outer_r;
      g.idx[static_cast<std::size_t>(k) * g.J + j] = m.addVertex(Vector3(r * std::cos(th), r * std::sin(th), z));
    }
  }
  return g;
}

// Quads of the grid; the column after the last is column 0 four rows up (one turn).
void gridQuads(TriangleMesh& m, const HelicalGrid& g, bool flip) {
  for (int k = 0; k < g.N; ++k) {
    const int kk = (k + 1) % g.N, s = (k + 1 == g.N) ? 4 : 0;
    for (int j = 0; j + 1 + s < g.J; ++j) {
      const int a = g.at(k, j), b = g.at(kk, j + s), c = g.at(kk, j + 1 + s), d = g.at(k, j + 1);
      if (flip)
        m.addQuad(a, d, c, b);
      else
        m.addQuad(a, b, c, d);
    }
  }
}

// Directed edges used once (the open boundary of a surface).
std::vector<std::pair<int, int>> boundaryEdges(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> count;
  for (const auto& t : m.triangles)
    for (int e = 0; e < 3; ++e) ++count[{t[e], t[(e + 1) % 3]}];
  std::vector<std::pair<int, int>> out;
  for (const auto& [e, c] : count)
    if (!count.count({e.second, e.first})) out.push_back(e);
  return out;
}

class ThreadedPart final : public Part {
 public:
  // Screw: a 45° lead-in chamfer from the root radius at the tip face, r <= r_root + (z − z_lo).
  // Nut: a 90° countersink reaching radius 1.05·d/2 at the top face, r >= r_cs + z (z <= 0).
  ThreadedPart(const Profile1D& f, bool screw, double z_lo, double z_hi, double outer_r, int segments, double cone_r0)
      : f_(f), screw_(screw), z_lo_(z_lo), z_hi_(z_hi), outer_r_(outer_r), segments_(segments), cone_r0_(cone_r0) {}

  // Radius of the chamfer (screw) or countersink (nut) cone at height z.
  double coneRadius(double z) const { return screw_ ? cone_r0_ + (z - z_lo_) : cone_r0_ + (z - z_hi_); }
  // The surface radius at (θ, z): the thread, cut by the cone.
  double surfaceRadius(double th, double z) const {
    const double r = f_.radius(z - f_.P * th / (2 * M_PI));
    return screw_ ? std::min(r, coneRadius(z)) : std::max(r, coneRadius(z));
  }

  std::string kind() const override { return screw_ ? "screw" : "nut"; }

  double signedDistance(const Vector3& p, Vector3* grad) const override {
    const double r = std::sqrt(p.x() * p.x() + p.y() * p.y());
    const double th = std::atan2(p.y(), p.x());
    Vector2 g2;
    const double d_thread = f_.distance(p.z() - f_.P * th / (2 * M_PI), r, &g2);
    const double cx = r > 0 ? p.x() / r : 1.0, cy = r > 0 ? p.y() / r : 0.0;
    double d = d_thread;
    Vector3 g(g2.y() * cx, g2.y() * cy, g2.x());
    auto take = [&](double v, const Vector3& n) {
      if (v > d) {
        d = v;
        g = n;
      }
    };
    take(z_lo_ - p.z(), Vector3(0, 0, -1));
    take(p.z() - z_hi_, Vector3(0, 0, 1));
    const double s2 = 1 / std::sqrt(2.0);
    if (screw_)
      take((r - coneRadius(p.z())) * s2, Vector3(cx * s2, cy * s2, -s2));
    else
      take((coneRadius(p.z()) - r) * s2, Vector3(-cx * s2, -cy * s2, s2));
    if (!screw_) take(r - outer_r_, Vector3(cx, cy, 0));
    if (grad) *grad = g;
    return d;
  }

  // The thread's term is a distance in (ζ, r) with ζ = z − P θ / 2π, so a step s
  // around the axis at radius r moves ζ by P s / 2π r: the distance's Lipschitz
  // constant is √(1 + (P / 2π r)²) at the ball's smallest radius (the end planes
  // and cones are 1-Lipschitz). No bound for a ball that reaches the axis.
  double distanceLowerBound(const Vector3& c, double radius_m) const override {
    const double r_min = std::sqrt(c.x() * c.x() + c.y() * c.y()) - radius_m;
    if (!(r_min > 0)) return -std::numeric_limits<double>::infinity();
    const double k = f_.P / (2 * M_PI * r_min);
    return signedDistance(c, nullptr) - std::sqrt(1 + k * k) * radius_m;
  }

  TriangleMesh mesh() const override {
    TriangleMesh m;
    const HelicalGrid in = helicalGrid(m, f_, segments_, z_lo_, z_hi_, 0.0);
    for (int v : in.idx) {  // cut by the cone (between rows the cut is linear: see tessellationError_m)
      Vector3& p = m.vertices[v];
      const double r = std::hypot(p.x(), p.y()), rc = coneRadius(p.z());
      if (r > 0 && (screw_ ? r > rc : r < rc)) p.head<2>() *= rc / r;
    }
    gridQuads(m, in, !screw_);
    if (screw_) {
      const int c_lo = m.addVertex(Vector3(0, 0, z_lo_)), c_hi = m.addVertex(Vector3(0, 0, z_hi_));
      for (const auto& [a, b] : boundaryEdges(m)) {
        const bool low = std::abs(m.vertices[a].z() - z_lo_) < 1e-12;
        m.addTriangle(low ? c_lo : c_hi, b, a);
      }
    } else {
      const HelicalGrid out = helicalGrid(m, f_, segments_, z_lo_, z_hi_, outer_r_);
      gridQuads(m, out, false);
      // Annular end faces: join corresponding boundary edges of the two surfaces.
      std::map<int, int> to_outer;
      for (std::size_t i = 0; i < in.idx.size(); ++i) to_outer[in.idx[i]] = out.idx[i];
      for (const auto& [a, b] : boundaryEdges(m)) {
        auto ia = to_outer.find(a), ib = to_outer.find(b);
        if (ia == to_outer.end() || ib == to_outer.end()) continue;  // an outer edge: paired from the inner side
        m.addQuad(b, a, ia->second, ib->second);
      }
    }
    if (m.volume() < 0)
      for (auto& t : m.triangles) std::swap(t[1], t[2]);
    return weld(m);
  }

  // Rows clamped onto the end planes coincide: merge equal vertices and drop the
  // triangles that become degenerate, leaving a clean 2-manifold.
  static TriangleMesh weld(const TriangleMesh& m) {
    TriangleMesh out;
    std::map<std::array<double, 3>, int> index;
    std::vector<int> remap(m.vertices.size());
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
      const auto& v = m.vertices[i];
      auto [it, inserted] = index.emplace(std::array<double, 3>{v.x(), v.y(), v.z()}, static_cast<int>(out.vertices.size()));
      if (inserted) out.vertices.push_back(v);
      remap[i] = it->second;
    }
    for (const auto& t : m.triangles) {
      const int a = remap[t[0]], b = remap[t[1]], c = remap[t[2]];
      if (a != b && b != c && a != c) out.addTriangle(a, b, c);
    }
    return out;
  }

  std::vector<SurfacePoint> surfaceSamples(double around, double along) const override {
    std::vector<SurfacePoint> out;
    auto add = [&](const Vector3& p) {
      Vector3 n;
      signedDistance(p, &n);
      out.push_back({p, n, false});
    };
    // The helical surface: points along the profile (in ζ), each swept around.
    const double b[6] = {-f_.P / 2, -f_.z1(), -f_.z0(), f_.z0(), f_.z1(), f_.P / 2};
    for (int s = 0; s < 5; ++s) {
      const Vector2 A(b[s], f_.radius(b[s])), B(b[s + 1], f_.radius(b[s + 1]));
      const int n_t = std::max(1, static_cast<int>(std::ceil((B - A).norm() / along)));
      for (int it = 0; it < n_t; ++it) {
        const Vector2 q = A + (B - A) * (static_cast<double>(it) / n_t);
        const int n_th = std::max(8, static_cast<int>(std::ceil(2 * M_PI * q.y() / around)));
        for (int ith = 0; ith < n_th; ++ith) {
          const double th = 2 * M_PI * ith / n_th;
          for (double z = q.x() + f_.P * th / (2 * M_PI) + f_.P * std::floor((z_lo_ - f_.P) / f_.P); z <= z_hi_;
               z += f_.P)
            if (z >= z_lo_ && std::abs(surfaceRadius(th, z) - q.y()) < 1e-15)
              add(Vector3(q.y() * std::cos(th), q.y() * std::sin(th), z));
        }
      }
    }
    // The cone where it cuts the thread.
    for (double z = z_lo_; z <= z_hi_ + 1e-12; z += along) {
      const double rc = coneRadius(z);
      if (rc <= 0) continue;
      const int n_th = std::max(8, static_cast<int>(std::ceil(2 * M_PI * rc / around)));
      for (int ith = 0; ith < n_th; ++ith) {
        const double th = 2 * M_PI * ith / n_th;
        if (std::abs(surfaceRadius(th, z) - rc) < 1e-15 && rc >= f_.r_lo - 1e-15 && rc <= f_.r_hi + 1e-15)
          add(Vector3(rc * std::cos(th), rc * std::sin(th), z));
      }
    }
    // End faces: discs (screw) or annuli (nut) in rings, bounded by the thread's
    // radius where the helix meets the end plane.
    for (double zc : {z_lo_, z_hi_}) {
      const double r_start = screw_ ? 0.0 : f_.r_lo, r_end = screw_ ? f_.r_hi : outer_r_;
      for (double r = r_start; r <= r_end + 1e-12; r += around) {
        const int n_th = r > 0 ? std::max(8, static_cast<int>(std::ceil(2 * M_PI * r / around))) : 1;
        for (int ith = 0; ith < n_th; ++ith) {
          const double th = 2 * M_PI * ith / n_th;
          const double edge = surfaceRadius(th, zc);
          if (screw_ ? r <= edge : r >= edge) add(Vector3(r * std::cos(th), r * std::sin(th), zc));
        }
      }
    }
    if (!screw_) {  // the outer cylinder
      for (double z = z_lo_; z <= z_hi_ + 1e-12; z += along) {
        const int n_th = std::max(8, static_cast<int>(std::ceil(2 * M_PI * outer_r_ / around)));
        for (int ith = 0; ith < n_th; ++ith) {
          const double th = 2 * M_PI * ith / n_th;
          add(Vector3(outer_r_ * std::cos(th), outer_r_ * std::sin(th), z));
        }
      }
    }
    return out;
  }

  // Chord sagitta around; where the cone cuts the thread, the cut is linear
  // between helical rows (up to P/4 apart), which can deviate by up to P/8 there.
  double tessellationError_m() const override {
    return (screw_ ? f_.r_hi : outer_r_) * (1 - std::cos(M_PI / segments_));
  }
  double coneTessellationError_m() const { return f_.P / 8; }

  Eigen::AlignedBox3d bounds() const override {
    const double R = screw_ ? f_.r_hi : outer_r_;
    return {Vector3(-R, -R, z_lo_), Vector3(R, R, z_hi_)};
  }

 private:
  Profile1D f_;
  bool screw_;
  double z_lo_, z_hi_, outer_r_;
  int segments_;
  double cone_r0_;
};

// Geometric mean of the ISO 965-1 diameter range holding d (mm).
double rangeMean(double d) {
  const double bounds[] = {0.99, 1.4, 2.8, 5.6, 11.2, 22.4, 45, 90, 180, 355};
  for (int i = 0; i + 1 < 10; ++i)
    if (d > bounds[i] && d <= bounds[i + 1]) return std::sqrt(bounds[i] * bounds[i + 1]);
  throw FitError("thread diameter out of the ISO 965-1 ranges");
}

}  // namespace

MetricThread metricCoarseThread(const std::string& name) {
  // ISO 261, coarse series.
  static const std::map<std::string, std::pair<double, double>> k = {
      {"M4", {4, 0.7}}, {"M5", {5, 0.8}}, {"M6", {6, 1.0}}, {"M8", {8, 1.25}}, {"M10", {10, 1.5}}, {"M12", {12, 1.75}}};
  auto it = k.find(name);
  if (it == k.end()) throw FitError("unknown metric thread '" + name + "' (M4, M5, M6, M8, M10, M12)");
  return {name, it->second.first, it->second.second};
}

ThreadDiameters threadDiameters(const MetricThread& t) {
  const double P = t.P_mm, d = t.d_mm, H = kSqrt3 / 2 * P;
  const double d2_basic = d - 0.75 * H, d1_basic = d - 1.25 * H;  // ISO 68-1: d − 0.6495 P, d − 1.0825 P
  const double es = -(15 + 11 * P) * 1e-3;                          // g, mm
  const double Td = (180 * std::pow(P, 2.0 / 3.0) - 3.15 / std::sqrt(P)) * 1e-3;
  const double Td2 = 90 * std::pow(P, 0.4) * std::pow(rangeMean(d), 0.1) * 1e-3;
  const double TD2 = 1.32 * Td2;
  const double TD1 = (P < 1 ? 433 * P - 190 * std::pow(P, 1.22) : 230 * std::pow(P, 0.7)) * 1e-3;
  ThreadDiameters r;
  r.screw_major = d + es - Td / 2;
  r.screw_pitch = d2_basic + es - Td2 / 2;
  r.screw_root = d1_basic + (r.screw_pitch - d2_basic);  // the root flat moves with the flanks
  r.nut_pitch = d2_basic + TD2 / 2;
  r.nut_minor = d1_basic + TD1 / 2;
  r.nut_root = d + (r.nut_pitch - d2_basic);
  return r;
}

ThreadedPair makeThreadedPair(const std::string& name, double length_m, double height_m, double outer_radius_m,
                              int segments) {
  ThreadedPair tp;
  tp.thread = metricCoarseThread(name);
  tp.diameters = threadDiameters(tp.thread);
  const auto& D = tp.diameters;
  if (!(length_m > 0) || !(height_m > 0)) throw InputError("thread length and nut height must be > 0");
  if (!(outer_radius_m > 0.5e-3 * D.nut_root + 1e-3))
    throw InputError("nut outer radius must exceed the thread's major radius by 1 mm");
  const double P = 1e-3 * tp.thread.P_mm;
  tp.pitch_m = P;
  if (segments <= 0) segments = segmentsFor(0.5e-3 * D.nut_root, 0.5e-6);
  const Profile1D screw{P, 0.5e-3 * D.screw_pitch, 0.5e-3 * D.screw_root, 0.5e-3 * D.screw_major, true};
  const Profile1D nut{P, 0.5e-3 * D.nut_pitch, 0.5e-3 * D.nut_minor, 0.5e-3 * D.nut_root, false};
  tp.pitch_radial_clearance_m = 0.5e-3 * (D.nut_pitch - D.screw_pitch);
  // Flanks are parallel and offset axially by 2Δr2/√3 in total: Δr2/2 apart along
  // their normal on each side when the screw is centred; crest and root gaps too.
  tp.flank_clearance_m = std::min({0.5 * tp.pitch_radial_clearance_m, 0.5e-3 * (D.nut_root - D.screw_major),
                                   0.5e-3 * (D.nut_minor - D.screw_root)});
  tp.screw = std::make_unique<ThreadedPart>(screw, true, 0.0, length_m, 0.0, segments, 0.5e-3 * D.screw_root);
  tp.nut = std::make_unique<ThreadedPart>(nut, false, -height_m, 0.0, outer_radius_m, segments,
                                          0.5e-3 * 1.05 * tp.thread.d_mm);
  return tp;
}

}  // namespace fitbench::meshes
