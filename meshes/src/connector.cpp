#include "fitbench/meshes/connector.h"

#include <array>
#include <cmath>

namespace fitbench::meshes {

namespace {

struct Box {
  Vector3 lo = Vector3::Zero(), hi = Vector3::Zero();
  Vector3 c = Vector3::Zero(), h = Vector3::Zero();  // centre and half-extents: once, not per query
  Box() = default;
  Box(const Vector3& lo_in, const Vector3& hi_in)
      : lo(lo_in), hi(hi_in), c(0.5 * (lo_in + hi_in)), h(0.5 * (hi_in - lo_in)) {}
  double distance(const Vector3& p, Vector3* g) const {
    const Vector3 rel = p - c;
    const Vector3 q = rel.cwiseAbs() - h;
    const Vector3 qp = q.cwiseMax(0.0);
    const double out = qp.norm();
    if (out > 0) {
      if (g) *g = Vector3(qp.x() * (rel.x() < 0 ? -1 : 1), qp.y() * (rel.y() < 0 ? -1 : 1), qp.z() * (rel.z() < 0 ? -1 : 1)) / out;
      return out;
    }
    int axis;
    const double in = q.maxCoeff(&axis);
    if (g) {
      *g = Vector3::Zero();
      (*g)(axis) = rel(axis) < 0 ? -1 : 1;
    }
    return in;
  }
};

// A solid box with a box-shaped pocket open through one face (or none): the pocket
// box extends past the open face. distance = max(d_outer, −d_pocket).
struct Solid {
  Box outer;
  bool has_pocket = false;
  Box pocket;
  double distance(const Vector3& p, Vector3* g) const {
    Vector3 go, gp;
    const double d_o = outer.distance(p, g ? &go : nullptr);
    if (!has_pocket) {
      if (g) *g = go;
      return d_o;
    }
    const double d_p = -pocket.distance(p, g ? &gp : nullptr);
    if (d_o >= d_p) {
      if (g) *g = go;
      return d_o;
    }
    if (g) *g = -gp;
    return d_p;
  }
};

// Corners of the rectangle [lo, hi] in x, y at height z, counter-clockwise.
std::array<Vector3, 4> rect(const Vector3& lo, const Vector3& hi, double z) {
  return {Vector3(lo.x(), lo.y(), z), Vector3(hi.x(), lo.y(), z), Vector3(hi.x(), hi.y(), z), Vector3(lo.x(), hi.y(), z)};
}

// Closed surface of a solid: a box, or a box with a pocket open through its top
// (z = hi.z) or bottom (z = lo.z) face, as a stack of rectangles.
void appendMesh(TriangleMesh& m, const Solid& s) {
  const int base = static_cast<int>(m.vertices.size());
  TriangleMesh part;
  std::vector<std::array<Vector3, 4>> rings;
  Vector3 first_cap, last_cap;
  if (!s.has_pocket) {
    rings = {rect(s.outer.lo, s.outer.hi, s.outer.lo.z()), rect(s.outer.lo, s.outer.hi, s.outer.hi.z())};
    first_cap = Vector3(0.5 * (s.outer.lo.x() + s.outer.hi.x()), 0.5 * (s.outer.lo.y() + s.outer.hi.y()), s.outer.lo.z());
    last_cap = Vector3(first_cap.x(), first_cap.y(), s.outer.hi.z());
  } else {
    const bool open_top = s.pocket.hi.z() >= s.outer.hi.z();
    const double z_open = open_top ? s.outer.hi.z() : s.outer.lo.z();
    const double z_floor = open_top ? s.pocket.lo.z() : s.pocket.hi.z();
    const double z_back = open_top ? s.outer.lo.z() : s.outer.hi.z();
    rings = {rect(s.pocket.lo, s.pocket.hi, z_floor), rect(s.pocket.lo, s.pocket.hi, z_open),
             rect(s.outer.lo, s.outer.hi, z_open), rect(s.outer.lo, s.outer.hi, z_back)};
    first_cap = Vector3(0.5 * (s.pocket.lo.x() + s.pocket.hi.x()), 0.5 * (s.pocket.lo.y() + s.pocket.hi.y()), z_floor);
    last_cap = Vector3(0.5 * (s.outer.lo.x() + s.outer.hi.x()), 0.5 * (s.outer.lo.y() + s.outer.hi.y()), z_back);
  }
  // Rings of 4 corners joined by quads, caps fanned from their centres.
  const int c0 = part.addVertex(first_cap);
  std::vector<int> prev;
  for (std::size_t i = 0; i < rings.size(); ++i) {
    std::vector<int> cur;
    for (const auto& v : rings[i]) cur.push_back(part.addVertex(v));
    for (int k = 0; k < 4; ++k) {
      const int k1 = (k + 1) % 4;
      if (i == 0)
        part.addTriangle(c0, cur[k1], cur[k]);
      else
        part.addQuad(prev[k], prev[k1], cur[k1], cur[k]);
    }
    prev = cur;
  }
  const int c1 = part.addVertex(last_cap);
  for (int k = 0; k < 4; ++k) part.addTriangle(c1, prev[k], prev[(k + 1) % 4]);
  if (part.volume() < 0)
    for (auto& t : part.triangles) std::swap(t[1], t[2]);
  for (const auto& v : part.vertices) m.vertices.push_back(v);
  for (const auto& t : part.triangles) m.addTriangle(base + t[0], base + t[1], base + t[2]);
}

// Samples on a box face grid; kept by the caller if on the union's surface.
void boxSamples(const Box& b, double spacing, std::vector<Vector3>& out) {
  const Vector3 e = b.hi - b.lo;
  for (int axis = 0; axis < 3; ++axis)
    for (double side : {0.0, 1.0}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int nu = std::max(1, static_cast<int>(std::ceil(e(u) / spacing)));
      const int nv = std::max(1, static_cast<int>(std::ceil(e(v) / spacing)));
      for (int i = 0; i <= nu; ++i)
        for (int j = 0; j <= nv; ++j) {
          Vector3 p = b.lo;
          p(axis) += side * e(axis);
          p(u) += e(u) * i / nu;
          p(v) += e(v) * j / nv;
          out.push_back(p);
        }
    }
}

// A union of solids.
class BoxPart final : public Part {
 public:
  BoxPart(std::string kind, std::vector<Solid> solids) : kind_(std::move(kind)), solids_(std::move(solids)) {}
  std::string kind() const override { return kind_; }
  double signedDistance(const Vector3& p, Vector3* g) const override {
    double best = 1e300;
    for (const auto& s : solids_) {
      Vector3 gi;
      const double d = s.distance(p, g ? &gi : nullptr);
      if (d < best) {
        best = d;
        if (g) *g = gi;
      }
    }
    return best;
  }
  // A set of closed shells, one per solid (they may touch or overlap).
  TriangleMesh mesh() const override {
    TriangleMesh m;
    for (const auto& s : solids_) appendMesh(m, s);
    return m;
  }
  std::vector<SurfacePoint> surfaceSamples(double around, double) const override {
    std::vector<Vector3> pts;
    for (const auto& s : solids_) {
      boxSamples(s.outer, around, pts);
      if (s.has_pocket) boxSamples(s.pocket, around, pts);
    }
    std::vector<SurfacePoint> out;
    for (const auto& p : pts) {
      Vector3 n;
      if (std::abs(signedDistance(p, &n)) < 1e-12) out.push_back({p, n, false});
    }
    return out;
  }
  double tessellationError_m() const override { return 0.0; }
  Eigen::AlignedBox3d bounds() const override {
    Eigen::AlignedBox3d b;
    for (const auto& s : solids_) {
      b.extend(s.outer.lo);
      b.extend(s.outer.hi);
    }
    return b;
  }

 private:
  std::string kind_;
  std::vector<Solid> solids_;
};

}  // namespace

namespace {

Solid box(double x0, double y0, double z0, double x1, double y1, double z1) {
  constexpr double mm = 1e-3;
  Solid s;
  s.outer = {Vector3(x0 * mm, y0 * mm, z0 * mm), Vector3(x1 * mm, y1 * mm, z1 * mm)};
  return s;
}

// RJ45 (8P8C): plug body 11.68 × 6.6 mm with its latch tab (3.2 mm wide) on top;
// the jack's opening 11.94 × 6.86 mm with a slot for the tab (3.6 × 1.37 mm), 15 mm
// deep, and a lip across the slot's entry. The rigid tab (top 0.5 mm above the
// body) clears the lip by 0.2 mm; its catch, 2.4 mm long near the tab's back, is
// the spring latch (LatchSpec): it stands 0.6 mm above the lip's underside, so it
// is pushed down while it passes the 2.5 mm lip and springs up behind it 0.3 mm
// before the plug bottoms (geometry ours, simplified from IEC 60603-7).
ConnectorPair rj45() {
  ConnectorPair c;
  c.name = "rj45";
  c.mating_depth_m = 15e-3;
  std::vector<Solid> plug = {box(-5.84, -3.3, 0, 5.84, 3.3, 20), box(-1.6, 3.2, 2, 1.6, 3.8, 14)};
  std::vector<Solid> jack = {
      box(-8, -5.5, -15, 8, -3.43, 0),      // bottom wall
      box(-8, -3.5, -15, -5.97, 6.5, 0),    // left wall
      box(5.97, -3.5, -15, 8, 6.5, 0),      // right wall
      box(-6.0, 3.43, -15, -1.8, 6.5, 0),   // roof, left of the slot
      box(1.8, 3.43, -15, 6.0, 6.5, 0),     // roof, right of the slot
      box(-1.9, 4.8, -15, 1.9, 6.5, 0),     // the slot's roof
      box(-1.9, 4.0, -2.5, 1.9, 4.8, 0),    // the lip across the slot's entry
      box(-8, -5.5, -17, 8, 6.5, -15),      // back wall
  };
  c.plug = std::make_unique<BoxPart>("rj45_plug", plug);
  c.receptacle = std::make_unique<BoxPart>("rj45_jack", jack);
  c.side_clearance_m = 0.13e-3;  // body to opening, each side; tab to slot 0.2 mm
  // IEC 60512-13-1 as given by a cabling vendor's page (heathertechnologies.com,
  // "Keystone Jack Insertion Force"): at most 30 N to insert an 8P8C plug.
  c.max_insertion_force_N = 30.0;
  LatchSpec& l = c.latch;
  l.present = true;
  l.half_width_m = 1.6e-3;
  l.z_front_m = 9.8e-3;
  l.z_back_m = 12.2e-3;
  l.y_top_m = 4.6e-3;
  l.ramp_length_m = 1.0e-3;   // 39° ramp, from the tab's top
  l.ramp_rise_m = 0.8e-3;
  // The tab as a polycarbonate cantilever, k = 3EI/L³ (Euler–Bernoulli): E = 2.4
  // GPa (polycarbonate's typical tensile modulus on moulding-grade datasheets),
  // 3.2 mm wide, 1.0 mm thick, 8 mm free length (dimensions ours): 3.75 N/mm.
  const double E = 2.4e9, b = 3.2e-3, t = 1.0e-3, L = 8e-3;
  l.stiffness_N_m = 3 * E * (b * t * t * t / 12) / (L * L * L);
  l.travel_m = 1.0e-3;        // down to the tab's underside gap (ours)
  l.lip_half_width_m = 1.9e-3;
  l.lip_z_inner_m = -2.5e-3;
  l.lip_bottom_y_m = 4.0e-3;
  return c;
}

}  // namespace

ConnectorPair makeConnectorPair(const std::string& name) {
  if (name == "rj45") return rj45();
  if (name != "usb_a") throw FitError("unknown connector '" + name + "' (usb_a, rj45)");
  constexpr double mm = 1e-3, open = 1.0 * mm;  // pockets run past their open face
  ConnectorPair c;
  c.name = name;
  c.mating_depth_m = 10.0 * mm;
  // Plug: shell 12.0 × 4.5, 15 long; cavity above the carrier, 9 deep.
  Solid plug;
  plug.outer = {Vector3(-6.0 * mm, -2.25 * mm, 0), Vector3(6.0 * mm, 2.25 * mm, 15.0 * mm)};
  plug.has_pocket = true;
  plug.pocket = {Vector3(-5.6 * mm, -0.6 * mm, -open), Vector3(5.6 * mm, 1.95 * mm, 9.0 * mm)};
  // Receptacle: block 16 × 10, 14 deep; opening 12.5 × 5.12, 10 deep; tongue
  // 11.1 × 1.84 on the upper side, from the back wall to 1.2 mm inside the opening.
  Solid block;
  block.outer = {Vector3(-8.0 * mm, -5.0 * mm, -14.0 * mm), Vector3(8.0 * mm, 5.0 * mm, 0)};
  block.has_pocket = true;
  block.pocket = {Vector3(-6.25 * mm, -2.56 * mm, -10.0 * mm), Vector3(6.25 * mm, 2.56 * mm, open)};
  Solid tongue;
  tongue.outer = {Vector3(-5.55 * mm, -0.4 * mm, -10.5 * mm), Vector3(5.55 * mm, 1.44 * mm, -1.2 * mm)};
  c.plug = std::make_unique<BoxPart>("usb_a_plug", std::vector<Solid>{plug});
  c.receptacle = std::make_unique<BoxPart>("usb_a_receptacle", std::vector<Solid>{block, tongue});
  // Centred: shell to opening 0.25 mm (sides) and 0.31 mm (top, bottom); tongue
  // to carrier 0.2 mm, to the cavity roof 0.51 mm, to the cavity's side walls
  // 0.05 mm — the smallest gap. Seated, the tip rests on the opening's floor.
  c.side_clearance_m = 0.05 * mm;
  // USB 2.0 specification, table 6-7 (insertion force by EIA 364-13): 35 N at
  // most. Recalled, not read: the stored copies of the table were cut before this
  // row; a micro-USB purchase specification found gives the same 35 N.
  c.max_insertion_force_N = 35.0;
  return c;
}

}  // namespace fitbench::meshes
