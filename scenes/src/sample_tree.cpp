#include "fitbench/scenes/sample_tree.h"

#include <algorithm>
#include <cmath>

namespace fitbench::scenes {

std::vector<Vector3> positions(const std::vector<meshes::SurfacePoint>& samples) {
  std::vector<Vector3> out;
  out.reserve(samples.size());
  for (const auto& s : samples) out.push_back(s.p);
  return out;
}

SampleTree::SampleTree(std::vector<Vector3> points, int leaf_size) : samples_(std::move(points)) {
  if (!samples_.empty()) build(0, static_cast<int>(samples_.size()), leaf_size);
}

int SampleTree::build(int begin, int end, int leaf_size) {
  Node node;
  node.begin = begin;
  node.end = end;
  for (int i = begin; i < end; ++i) node.box.extend(samples_[i]);
  node.centre = node.box.center();
  double r2 = 0;
  for (int i = begin; i < end; ++i) r2 = std::max(r2, (samples_[i] - node.centre).squaredNorm());
  node.radius = std::sqrt(r2);
  node.radius += 1e-9;  // 1 nm: the bound must hold through the callers' rounding of poses and distances
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back(node);
  if (end - begin > leaf_size) {
    int axis;
    (node.box.max() - node.box.min()).maxCoeff(&axis);
    const int mid = (begin + end) / 2;
    std::nth_element(samples_.begin() + begin, samples_.begin() + mid, samples_.begin() + end,
                     [axis](const Vector3& a, const Vector3& b) { return a(axis) < b(axis); });
    const int l = build(begin, mid, leaf_size);
    const int r = build(mid, end, leaf_size);
    nodes_[index].left = l;
    nodes_[index].right = r;
  }
  return index;
}

}  // namespace fitbench::scenes
