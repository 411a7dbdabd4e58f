// Triangle meshes of parts, in metres, with outward-facing counter-clockwise
// triangles. Used for display, export and FCL distance checks; contact uses the
// parts' exact geometry (part.h), not these meshes.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace fitbench::meshes {

using Vector2 = Eigen::Vector2d;
using Vector3 = Eigen::Vector3d;

struct TriangleMesh {
  std::vector<Vector3> vertices;
  std::vector<std::array<int, 3>> triangles;

  int addVertex(const Vector3& v) {
    vertices.push_back(v);
    return static_cast<int>(vertices.size()) - 1;
  }
  void addTriangle(int a, int b, int c) { triangles.push_back({a, b, c}); }
  // A planar quad a-b-c-d, counter-clockwise seen from outside.
  void addQuad(int a, int b, int c, int d) {
    addTriangle(a, b, c);
    addTriangle(a, c, d);
  }
  // Signed volume (positive when triangles face outward).
  double volume() const;
  // Centre of the enclosed volume (uniform density).
  Vector3 centroid() const;
  // Every edge shared by exactly two triangles, traversed once in each direction.
  bool isWatertight() const;
};

// Unsigned distance from p to the mesh, by brute force over all triangles.
double distanceToMesh(const TriangleMesh& mesh, const Vector3& p);
// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vector3 closestPointOnTriangle(const Vector3& p, const Vector3& a, const Vector3& b, const Vector3& c);

}  // namespace fitbench::meshes
