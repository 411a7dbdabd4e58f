#include "fitbench/meshes/profile.h"

#include <limits>
#include <stdexcept>

namespace fitbench::meshes {

Profile::Profile(std::vector<Vector2> vertices, std::vector<bool> real) : v_(std::move(vertices)), real_(std::move(real)) {
  if (v_.size() < 3 || real_.size() != v_.size()) throw std::invalid_argument("profile: need >= 3 vertices and one flag per edge");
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
  double best = std::numeric_limits<double>::infinity();
  Vector2 best_delta = Vector2::Zero();
  const std::size_t n = v_.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!real_[i]) continue;
    const Vector2& a = v_[i];
    const Vector2& b = v_[(i + 1) % n];
    const Vector2 ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const Vector2 delta = p - (a + t * ab);
    const double d = delta.norm();
    if (d < best) {
      best = d;
      best_delta = delta;
      if (d == 0.0) best_delta = Vector2(ab.y(), -ab.x());  // on the edge: outward edge normal
    }
  }
  const bool inside = contains(p);
  if (gradient) {
    const double len = best_delta.norm();
    *gradient = len > 0 ? Vector2(best_delta / len) : Vector2(0, 1);
    if (inside && best > 0) *gradient = -*gradient;
  }
  return inside ? -best : best;
}

}  // namespace fitbench::meshes
