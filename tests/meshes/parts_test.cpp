// Parametric parts: meshes, exact signed distances, surface samples, realization
// inside the tolerance zone, FCL clearance checks, and mesh I/O.
#include <gtest/gtest.h>

#include <cstdio>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "fcl_support.h"
#include <filesystem>

#include "fitbench/meshes/mesh_io.h"
#include "fitbench/meshes/part.h"
#include "temp_support.h"

namespace fitbench::meshes {
namespace {

PartPair pair(PairShape shape, const std::string& fit, Realization r = Realization::kMid) {
  PartPairSpec s;
  s.shape = shape;
  s.fit = fit;
  s.realization = r;
  return makePartPair(s);
}

using testing::toFcl;

// The peg, coaxial, its tip half-way down the hole: pose of P in H.
Eigen::Isometry3d halfInserted(const PartPair& pp) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Vector3(0, 0, -pp.hole_geometry.depth_m / 2);
  return X;
}

class EveryPair : public ::testing::TestWithParam<PairShape> {};

TEST_P(EveryPair, MeshesAreWatertightAndOutwardFacing) {
  const PartPair pp = pair(GetParam(), "H7/h6");
  for (const Part* part : {pp.peg.get(), pp.block.get()}) {
    const TriangleMesh m = part->mesh();
    EXPECT_TRUE(m.isWatertight()) << part->kind();
    EXPECT_GT(m.volume(), 0.0) << part->kind();
  }
  // Round peg volume against the analytic solid (cylinder minus the chamfer ring).
  const auto& g = pp.peg_geometry;
  const double R = g.size_m / 2, c = g.chamfer_m;
  const double a = g.size_m, b = a - 2 * c;  // square: prism on a frustum of height c
  const double exact = GetParam() == PairShape::kRound
                           ? M_PI * R * R * g.length_m - M_PI * c * c * (R - c / 3)
                           : a * a * (g.length_m - c) + c / 3 * (a * a + b * b + a * b);
  const double tess = 2 * pp.peg->tessellationError_m() / R;  // relative area loss of a chord polygon
  EXPECT_NEAR(pp.peg->mesh().volume(), exact, exact * (tess + 1e-9));
}

TEST_P(EveryPair, SignedDistanceMatchesBruteForceMeshDistance) {
  const PartPair pp = pair(GetParam(), "H7/h6");
  Rng rng(11);
  for (const Part* part : {pp.peg.get(), pp.block.get()}) {
    const TriangleMesh m = part->mesh();
    const auto box = part->bounds();
    const double tess = part->tessellationError_m();
    int checked = 0;
    for (int i = 0; i < 400; ++i) {
      Vector3 p;
      for (int k = 0; k < 3; ++k) p(k) = rng.uniform(box.min()(k) - 3e-3, box.max()(k) + 3e-3);
      Vector3 grad;
      const double d = part->signedDistance(p, &grad);
      const double dm = distanceToMesh(m, p);
      EXPECT_NEAR(grad.norm(), 1.0, 1e-9);
      const bool block = part == pp.block.get();
      // Where the geometry is exact: round parts everywhere except above a hole's
      // entry; square parts inside the material and inside the cavity.
      const bool above_entry = block && p.z() > 0;
      // (square: where the closest point lies on a face, not near a vertical edge)
      const double h = (block ? pp.hole_geometry.size_m : pp.peg_geometry.size_m) / 2 - pp.peg_geometry.chamfer_m;
      const bool square_exact = (!block && d < 0) || std::abs(p.x()) < h || std::abs(p.y()) < h;
      if (above_entry || (GetParam() == PairShape::kSquare && !square_exact)) {
        EXPECT_LE(std::abs(d), dm + tess + 1e-9) << part->kind() << " lower bound at " << p.transpose();
        continue;
      }
      EXPECT_NEAR(std::abs(d), dm, tess + 1e-9) << part->kind() << " at " << p.transpose();
      ++checked;
    }
    EXPECT_GT(checked, 100);
  }
}

TEST_P(EveryPair, SurfaceSamplesLieOnTheSurfaceAndCoverIt) {
  const PartPair pp = pair(GetParam(), "H7/h6");
  const double spacing = 1e-3;
  for (const Part* part : {pp.peg.get(), pp.block.get()}) {
    const auto samples = part->surfaceSamples(spacing);
    ASSERT_GT(samples.size(), 100u);
    for (const auto& s : samples) {
      Vector3 g;
      ASSERT_LT(std::abs(part->signedDistance(s.p, &g)), 1e-12) << part->kind();
      ASSERT_NEAR(s.n.norm(), 1.0, 1e-9);
    }
    // Every mesh vertex (on the exact surface) has a sample within the spacing.
    const TriangleMesh m = part->mesh();
    double worst = 0.0;
    for (std::size_t i = 0; i < m.vertices.size(); i += 7) {
      double best = 1e9;
      for (const auto& s : samples) best = std::min(best, (s.p - m.vertices[i]).norm());
      worst = std::max(worst, best);
    }
    EXPECT_LE(worst, spacing) << part->kind();
  }
}

// FCL's distance between the coaxial meshes is the realized radial clearance to
// within the tessellation error, and the block's exact SDF at the peg's samples
// agrees.
TEST_P(EveryPair, FclConfirmsTheClearance) {
  for (const char* fit : {"H7/h6", "H7/g6", "H8/f7"}) {
    for (Realization r : {Realization::kMid, Realization::kMinMaterial}) {
      const PartPair pp = pair(GetParam(), fit, r);
      const Eigen::Isometry3d X_HP = halfInserted(pp);
      fcl::CollisionObjectd peg(toFcl(pp.peg->mesh()), fcl::Transform3d(X_HP));
      fcl::CollisionObjectd block(toFcl(pp.block->mesh()), fcl::Transform3d::Identity());
      fcl::DistanceRequestd req;
      fcl::DistanceResultd res;
      fcl::distance(&peg, &block, req, res);
      const double tess = pp.peg->tessellationError_m() + pp.block->tessellationError_m();
      EXPECT_NEAR(res.min_distance, pp.radial_clearance_m, tess + 1e-9) << fit;
      double sdf_min = 1e9;
      for (const auto& s : pp.peg->surfaceSamples(1e-3)) sdf_min = std::min(sdf_min, pp.block->signedDistance(X_HP * s.p));
      EXPECT_NEAR(sdf_min, pp.radial_clearance_m, 1e-12) << fit;
    }
  }
}

TEST_P(EveryPair, InterferenceIsReportedColliding) {
  for (const char* fit : {"H7/p6", "H7/s6"}) {
    const PartPair pp = pair(GetParam(), fit);
    ASSERT_LT(pp.radial_clearance_m, 0);
    const Eigen::Isometry3d X_HP = halfInserted(pp);
    fcl::CollisionObjectd peg(toFcl(pp.peg->mesh()), fcl::Transform3d(X_HP));
    fcl::CollisionObjectd block(toFcl(pp.block->mesh()), fcl::Transform3d::Identity());
    fcl::CollisionRequestd req(1000, true);
    fcl::CollisionResultd res;
    fcl::collide(&peg, &block, req, res);
    EXPECT_TRUE(res.isCollision()) << fit;
    // The exact penetration is the radial interference.
    double sdf_min = 1e9;
    for (const auto& s : pp.peg->surfaceSamples(1e-3)) sdf_min = std::min(sdf_min, pp.block->signedDistance(X_HP * s.p));
    EXPECT_NEAR(sdf_min, pp.radial_clearance_m, 1e-12) << fit;
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, EveryPair, ::testing::Values(PairShape::kRound, PairShape::kSquare),
                         [](const auto& info) { return info.param == PairShape::kRound ? "round" : "square"; });

TEST(Parts, RealizationSpansTheToleranceZone) {
  const Fit f = evaluateFit("H7/h6", 20);
  EXPECT_NEAR(pair(PairShape::kRound, "H7/h6", Realization::kMaxMaterial).radial_clearance_m,
              0.5e-6 * f.min_clearance_um, 1e-15);
  EXPECT_NEAR(pair(PairShape::kRound, "H7/h6", Realization::kMinMaterial).radial_clearance_m,
              0.5e-6 * f.max_clearance_um, 1e-15);
  EXPECT_NEAR(pair(PairShape::kRound, "H7/h6", Realization::kMid).radial_clearance_m,
              0.25e-6 * (f.min_clearance_um + f.max_clearance_um), 1e-15);
  PartPairSpec s;
  s.realization = Realization::kSampled;
  double lo = 1, hi = -1;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    s.seed = seed;
    const PartPair pp = makePartPair(s);
    EXPECT_GE(pp.peg_geometry.size_m, 0.020 - 13e-6 - 1e-15);
    EXPECT_LE(pp.peg_geometry.size_m, 0.020 + 1e-15);
    EXPECT_GE(pp.hole_geometry.size_m, 0.020 - 1e-15);
    EXPECT_LE(pp.hole_geometry.size_m, 0.020 + 21e-6 + 1e-15);
    lo = std::min(lo, pp.radial_clearance_m);
    hi = std::max(hi, pp.radial_clearance_m);
  }
  EXPECT_LT(lo, 4e-6);
  EXPECT_GT(hi, 13e-6);
  s.seed = 5;
  EXPECT_EQ(makePartPair(s).peg_geometry.size_m, makePartPair(s).peg_geometry.size_m);
  EXPECT_THROW(parseRealization("tightest"), FitError);
  s.peg_length_m = -1;
  EXPECT_THROW(makePartPair(s), std::invalid_argument);
}

TEST(Parts, TessellationErrorIsBelowOneMicrometre) {
  const PartPair pp = pair(PairShape::kRound, "H7/h6");
  EXPECT_LT(pp.peg->tessellationError_m(), 1e-6);
  EXPECT_LT(pp.block->tessellationError_m(), 1e-6);
  EXPECT_EQ(pair(PairShape::kSquare, "H7/h6").peg->tessellationError_m(), 0.0);
}

TEST(MeshIo, ExportedMeshesLoadBack) {
  const PartPair pp = pair(PairShape::kRound, "H7/h6");
  const TriangleMesh m = pp.peg->mesh();
  const auto dir = testing::testTempDir();
  for (const auto& [format, ext] : {std::pair{"stlb", ".stl"}, std::pair{"obj", ".obj"}, std::pair{"glb2", ".glb"}}) {
    const std::string path = (dir / (std::string("peg") + ext)).string();
    exportMesh(m, path, format);
    const TriangleMesh back = importMesh(path);
    EXPECT_EQ(back.triangles.size(), m.triangles.size()) << format;
    EXPECT_NEAR(back.volume(), m.volume(), 1e-6 * m.volume()) << format;
    EXPECT_TRUE(back.isWatertight()) << format;
  }
  EXPECT_THROW(importMesh((dir / "missing.stl").string()), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fitbench::meshes
