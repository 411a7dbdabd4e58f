// Exact signed distance of 2-D polygonal profiles in a (u, z) half-plane, the
// building block of the parts' exact geometry: a round part is its profile
// revolved about z (u = radius), a square part the intersection of its profile
// placed on the four sides (u = ±x, ±y). Edges marked virtual close the polygon
// (the axis, far borders) but are not surfaces: distances ignore them.
#pragma once

#include <vector>

#include "fitbench/meshes/mesh.h"

namespace fitbench::meshes {

class Profile {
 public:
  // Vertices in order, counter-clockwise (material on the left); `real[i]` tells
  // whether edge i (vertex i -> i+1, cyclic) is a surface.
  Profile(std::vector<Vector2> vertices, std::vector<bool> real);
  // Signed distance (negative inside) and its gradient, the outward normal.
  double signedDistance(const Vector2& p, Vector2* gradient = nullptr) const;
  bool contains(const Vector2& p) const;
  const std::vector<Vector2>& vertices() const { return v_; }
  const std::vector<bool>& realEdges() const { return real_; }

 private:
  struct Edge {
    Vector2 a, b, ab;  // b stored, not a + ab: the crossing test needs exact vertices
    double inv_len2;
    bool real;
  };
  std::vector<Vector2> v_;
  std::vector<bool> real_;
  std::vector<Edge> edges_;
};

}  // namespace fitbench::meshes
