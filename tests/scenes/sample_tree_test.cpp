// The sample tree (scenes/sample_tree.h): a box query visits exactly the samples
// in the box, once each; a node test prunes only nodes whose samples all lie in
// the sphere it was given.
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "fitbench/common/random.h"
#include "fitbench/meshes/part.h"
#include "fitbench/scenes/sample_tree.h"

namespace fitbench::scenes {
namespace {

std::vector<Vector3> pegSamples() {
  meshes::PartPairSpec spec;
  return positions(meshes::makePartPair(spec).peg->surfaceSamples(0.5e-3));
}

TEST(SampleTree, VisitsExactlyTheSamplesInTheBoxOnceEach) {
  const SampleTree tree(pegSamples());
  ASSERT_GT(tree.samples().size(), 1000u);
  ASSERT_GT(tree.nodeCount(), 100);
  Rng rng(1);
  for (int k = 0; k < 50; ++k) {
    const Vector3 a(rng.uniform(-0.012, 0.012), rng.uniform(-0.012, 0.012), rng.uniform(-0.002, 0.042));
    const Vector3 b = a + Vector3(rng.uniform(0, 0.01), rng.uniform(0, 0.01), rng.uniform(0, 0.02));
    const Eigen::AlignedBox3d box(a, b);
    std::multiset<int> visited;
    tree.forEachIn(box, [](const Vector3&, double) { return true; }, [&](int i) { visited.insert(i); });
    std::multiset<int> expected;
    for (int i = 0; i < static_cast<int>(tree.samples().size()); ++i)
      if (box.contains(tree.samples()[i])) expected.insert(i);
    EXPECT_EQ(visited, expected);
  }
}

// Pruning by "can a sample of this node be within ε of q" (centre distance minus
// radius) must keep every sample within ε of q: the spheres enclose their samples.
TEST(SampleTree, PrunedNodesHoldNoSampleNearTheQuery) {
  const SampleTree tree(pegSamples());
  Eigen::AlignedBox3d all;
  for (const auto& p : tree.samples()) all.extend(p);
  Rng rng(2);
  int pruned = 0;
  for (int k = 0; k < 200; ++k) {
    const Vector3& q = tree.samples()[rng.next() % tree.samples().size()];
    const double eps = 1e-3;
    std::set<int> visited;
    tree.forEachIn(
        all,
        [&](const Vector3& c, double r) {
          const bool keep = (c - q).norm() - r < eps;
          pruned += !keep;
          return keep;
        },
        [&](int i) { visited.insert(i); });
    for (int i = 0; i < static_cast<int>(tree.samples().size()); ++i)
      if ((tree.samples()[i] - q).norm() < eps) {
        ASSERT_TRUE(visited.count(i)) << "sample " << i << " pruned";
      }
    EXPECT_LT(visited.size(), tree.samples().size() / 4);
  }
  EXPECT_GT(pruned, 0);
}

}  // namespace
}  // namespace fitbench::scenes
