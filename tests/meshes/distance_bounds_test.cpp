// The distance bounds that let the contact generator and the penetration probe
// skip samples (meshes::Part::distanceLowerBound, mayBeInside): for every part
// family, at random balls around the parts, no point of a ball is closer than
// the bound, and a ball said to miss the material has no point inside it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "fitbench/common/random.h"
#include "fitbench/meshes/connector.h"
#include "fitbench/meshes/part.h"
#include "fitbench/meshes/thread.h"

namespace fitbench::meshes {
namespace {

struct Named {
  std::string name;
  std::shared_ptr<const Part> part;
};

std::vector<Named> allParts() {
  std::vector<Named> out;
  for (PairShape shape : {PairShape::kRound, PairShape::kSquare}) {
    PartPairSpec spec;
    spec.shape = shape;
    PartPair pp = makePartPair(spec);
    const std::string s = shape == PairShape::kRound ? "round" : "square";
    out.push_back({s + " peg", std::move(pp.peg)});
    out.push_back({s + " block", std::move(pp.block)});
  }
  ThreadedPair t = makeThreadedPair("M6");
  out.push_back({"M6 screw", std::move(t.screw)});
  out.push_back({"M6 nut", std::move(t.nut)});
  for (const char* c : {"usb_a", "rj45"}) {
    ConnectorPair cp = makeConnectorPair(c);
    out.push_back({std::string(c) + " plug", std::move(cp.plug)});
    out.push_back({std::string(c) + " receptacle", std::move(cp.receptacle)});
  }
  return out;
}

Vector3 uniformIn(const Eigen::AlignedBox3d& b, Rng& rng) {
  return Vector3(rng.uniform(b.min().x(), b.max().x()), rng.uniform(b.min().y(), b.max().y()),
                 rng.uniform(b.min().z(), b.max().z()));
}

// A point of the ball: on its surface half of the time, else inside it.
Vector3 inBall(const Vector3& c, double r, Rng& rng) {
  Vector3 d(rng.normal(), rng.normal(), rng.normal());
  d.normalize();
  const double s = rng.uniform() < 0.5 ? 1.0 : std::cbrt(rng.uniform());
  return c + r * s * d;
}

TEST(DistanceBounds, HoldOverRandomBallsOfEveryPart) {
  Rng rng(7);
  for (const auto& [name, part] : allParts()) {
    Eigen::AlignedBox3d around = part->bounds();
    around.min().array() -= 2e-3;
    around.max().array() += 2e-3;
    int misses = 0, finite = 0, balls = 0;
    for (int k = 0; k < 3000; ++k) {
      const Vector3 c = uniformIn(around, rng);
      const double r = std::vector<double>{0.0, 1e-5, 1e-4, 1e-3, 3e-3}[k % 5];
      const double lb = part->distanceLowerBound(c, r);
      const bool may = part->mayBeInside(c, r);
      ++balls;
      misses += !may;
      finite += std::isfinite(lb);
      for (int j = 0; j < 20; ++j) {
        const Vector3 p = r > 0 ? inBall(c, r, rng) : c;
        const double d = part->signedDistance(p);
        ASSERT_GE(d, lb - 1e-12) << name << ": the bound at " << c.transpose() << " r " << r;
        if (!may) {
          ASSERT_GE(d, 0.0) << name << ": a point inside a ball said to miss the material";
        }
      }
    }
    // The bounds must also prune, or the test would pass on bounds that never do.
    EXPECT_GT(misses, balls / 20) << name;
    EXPECT_GT(finite, balls / 2) << name;
  }
}

}  // namespace
}  // namespace fitbench::meshes
