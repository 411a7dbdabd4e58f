#include "fitbench/meshes/profile.h"
#include "fitbench/common/input_error.h"

#include <limits>
#include <stdexcept>

namespace fitbench::meshes {

Profile::Profile(std::vector<Vector2> vertices, std::vector<bool> real) : v_(std::move(vertices)), real_(std::move(real)) {
  if (v_.size() < 3 || real_.size() != v_.size()) throw InputError("profile: need >= 3 vertices and one flag per edge");
  for (std::size_t i = 0; i < v_.size(); ++i) {
    const Vector2 ab = v_[(i + 1) % v_.size()] - v_[i];
    if (ab.squaredNorm() == 0.0) throw InputError("profile: repeated vertex");
    edges_.push_back({v_[i], v_[(i + 1) % v_.size()], ab, 1.0 / ab.squaredNorm(), real_[i]});
  }
}

bool Profile::contains(const Vector2& p) const {
  bool inside = false;  // crossing number, all edges (virtual ones close the polygon)
  for (std::size_t i = 0, j = v_.size() - 1; i < v_.size(); j = i++) {
    const Vector2& a = v_[i];
    const Vector2& b = v_[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

double Profile::signedDistance(const Vector2& p, Vector2* gradient) const {
  // One pass: the closest real edge, and the crossing number over all edges.
  double best2 = std::numeric_limits<double>::infinity();
  Vector2 best_delta = Vector2::Zero();
  const Edge* best_edge = nullptr;
  bool inside = false;
  for (const Edge& e : edges_) {
    const Vector2 ap = p - e.a;
    const double by = e.b.y();
    // Crossing test: does the edge cross the horizontal ray from p towards +u?
    // (p.x < x of the crossing, strictly, multiplied through by ab.y)
    if ((e.a.y() > p.y()) != (by > p.y())) {
      const double cross = ap.x() * e.ab.y() - ap.y() * e.ab.x();
      if (e.ab.y() > 0 ? cross < 0 : cross > 0) inside = !inside;
    }
    if (!e.real) continue;
    const double t = std::clamp(ap.dot(e.ab) * e.inv_len2, 0.0, 1.0);
    const Vector2 delta = ap - t * e.ab;
    const double d2 = delta.squaredNorm();
    if (d2 < best2) {
      best2 = d2;
      best_delta = delta;
      best_edge = &e;
    }
  }
  const double best = std::sqrt(best2);
  if (gradient) {
    if (best > 0) {
      *gradient = best_delta / best;
      if (inside) *gradient = -*gradient;
    } else if (best_edge) {
      *gradient = Vector2(best_edge->ab.y(), -best_edge->ab.x()).normalized();  // on the edge: its outward normal
    } else {
      *gradient = Vector2(0, 1);
    }
  }
  return inside ? -best : best;
}

}  // namespace fitbench::meshes
