// A bounding-volume tree over a part's surface samples (points in the part
// frame), for contact generation and the penetration probe.
//
// Each node has a box and a bounding sphere. forEachIn() visits the samples inside
// a box, always in the same order, and skips every node whose sphere the caller's
// test rejects. With a bound of the mate's distance (meshes::Part::mayBeInside,
// distanceLowerBound) that test prunes, without evaluating them, samples that
// cannot come closer than a level: the samples visited and their order are those
// of the plain box query minus samples provably beyond the level, so callers'
// results do not change.
#pragma once

#include <utility>
#include <vector>

#include "fitbench/common/types.h"
#include "fitbench/meshes/part.h"

#include <Eigen/Geometry>

namespace fitbench::scenes {

class SampleTree {
 public:
  SampleTree() = default;
  // Takes the points and reorders them (samples() is the tree's order).
  explicit SampleTree(std::vector<Vector3> points, int leaf_size = 16);

  const std::vector<Vector3>& samples() const { return samples_; }
  int nodeCount() const { return static_cast<int>(nodes_.size()); }

  // visit(i) for every sample i inside `box`, in the tree's order, except those in
  // nodes for which keep(centre, radius) is false (their samples all lie within
  // `radius` of `centre`).
  template <class Keep, class Visit>
  void forEachIn(const Eigen::AlignedBox3d& box, Keep&& keep, Visit&& visit) const {
    if (nodes_.empty()) return;
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (!n.box.intersects(box) || !keep(n.centre, n.radius)) continue;
      if (n.left < 0) {
        for (int i = n.begin; i < n.end; ++i)
          if (box.contains(samples_[i])) visit(i);
      } else {
        stack[top++] = n.left;
        stack[top++] = n.right;
      }
    }
  }

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    Vector3 centre;
    double radius;  // every sample of the node lies within it of the centre
    int begin, end;  // sample range
    int left = -1, right = -1;
  };
  int build(int begin, int end, int leaf_size);

  std::vector<Vector3> samples_;
  std::vector<Node> nodes_;
};

// The positions of surface samples.
std::vector<Vector3> positions(const std::vector<meshes::SurfacePoint>& samples);

}  // namespace fitbench::scenes
