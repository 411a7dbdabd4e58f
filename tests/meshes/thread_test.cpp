// ISO metric threads: diameters against ISO 965-2 limits, watertight helical
// meshes, exact samples, and FCL confirming the thread clearance.
#include <gtest/gtest.h>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "fcl_support.h"
#include <filesystem>

#include "fitbench/meshes/mesh_io.h"
#include "fitbench/meshes/thread.h"
#include "temp_support.h"
#include "thread_detail.h"

#include <vector>

namespace fitbench::meshes {
namespace {

// ISO 965-2 limits of sizes for M6 (6g / 6H), mm: the realization is the middle of
// each zone, and the ISO 965-1 formulas reproduce the tables to within their
// rounding (a few µm).
TEST(Thread, M6DiametersLieInTheIso965Zones) {
  const ThreadDiameters d = threadDiameters(metricCoarseThread("M6"));
  EXPECT_NEAR(d.screw_major, 0.5 * (5.974 + 5.794), 0.003);  // d: 5.794 .. 5.974
  EXPECT_NEAR(d.screw_pitch, 0.5 * (5.324 + 5.212), 0.003);  // d2: 5.212 .. 5.324
  EXPECT_NEAR(d.nut_pitch, 0.5 * (5.350 + 5.500), 0.003);    // D2: 5.350 .. 5.500
  EXPECT_NEAR(d.nut_minor, 0.5 * (4.917 + 5.153), 0.004);    // D1: 4.917 .. 5.153
  EXPECT_GT(d.nut_pitch, d.screw_pitch);
  EXPECT_THROW(metricCoarseThread("M7"), FitError);
}

class EveryThread : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryThread, MeshesAreWatertightAndSamplesExact) {
  const ThreadedPair tp = makeThreadedPair(GetParam());
  for (const Part* part : {tp.screw.get(), tp.nut.get()}) {
    const TriangleMesh m = part->mesh();
    EXPECT_TRUE(m.isWatertight()) << part->kind();
    EXPECT_GT(m.volume(), 0.0) << part->kind();
    for (const auto& s : part->surfaceSamples(0.3e-3, 0.05e-3)) {
      ASSERT_LT(std::abs(part->signedDistance(s.p)), 1e-12) << part->kind() << " " << s.p.transpose();
      ASSERT_NEAR(s.n.norm(), 1.0, 1e-9);
    }
  }
  // Screw volume: between the root cylinder and the major cylinder, the tooth
  // fills half of each pitch at the pitch diameter (a check on the helical mesh).
  const double L = 0.012, r2 = 0.5e-3 * tp.diameters.screw_pitch;
  const double v_pitch_cylinder = M_PI * r2 * r2 * L;
  EXPECT_NEAR(tp.screw->mesh().volume(), v_pitch_cylinder, 0.05 * v_pitch_cylinder);
}

// Screw centred in the nut (axially and radially): FCL's mesh distance equals the
// analytic flank clearance within the tessellation error, and so does the nut's
// exact distance at the screw's samples.
TEST_P(EveryThread, FclConfirmsTheThreadClearance) {
  const ThreadedPair tp = makeThreadedPair(GetParam());
  Eigen::Isometry3d X_NS = Eigen::Isometry3d::Identity();
  X_NS.translation() = Vector3(0, 0, -4 * tp.pitch_m * std::ceil(0.010 / (4 * tp.pitch_m)));  // through the nut
  fcl::CollisionObjectd screw(testing::toFcl(tp.screw->mesh()), fcl::Transform3d(X_NS));
  fcl::CollisionObjectd nut(testing::toFcl(tp.nut->mesh()), fcl::Transform3d::Identity());
  fcl::DistanceRequestd req;
  fcl::DistanceResultd res;
  fcl::distance(&screw, &nut, req, res);
  const double tess = tp.screw->tessellationError_m() + tp.nut->tessellationError_m();
  EXPECT_NEAR(res.min_distance, tp.flank_clearance_m, tess + 0.2e-6) << GetParam();
  double sdf_min = 1e9;
  for (const auto& s : tp.screw->surfaceSamples(0.2e-3, 0.02e-3)) sdf_min = std::min(sdf_min, tp.nut->signedDistance(X_NS * s.p));
  EXPECT_NEAR(sdf_min, tp.flank_clearance_m, 0.01 * tp.flank_clearance_m) << GetParam();
  // Shifted axially by more than the play, the flanks interfere.
  Eigen::Isometry3d X_shift = X_NS;
  X_shift.translation().z() += 3 * tp.flank_clearance_m;
  fcl::CollisionObjectd shifted(testing::toFcl(tp.screw->mesh()), fcl::Transform3d(X_shift));
  fcl::CollisionRequestd creq;
  fcl::CollisionResultd cres;
  fcl::collide(&shifted, &nut, creq, cres);
  EXPECT_TRUE(cres.isCollision()) << GetParam();
}

// The screw's distance against brute-force distances to its own mesh, away from
// the chamfer: the axial-section distance may exceed the true 3-D distance by the
// factor 1/cos λ of the lead angle, never fall below it by more than the mesh error.
TEST(Thread, SignedDistanceMatchesItsMesh) {
  const ThreadedPair tp = makeThreadedPair("M6");
  const TriangleMesh m = tp.screw->mesh();
  const double lambda = std::atan(tp.pitch_m / (M_PI * 1e-3 * tp.diameters.screw_pitch));
  Rng rng(9);
  for (int i = 0; i < 150; ++i) {
    const double r = rng.uniform(2.0e-3, 3.5e-3), th = rng.uniform(0, 2 * M_PI), z = rng.uniform(2e-3, 10e-3);
    const Vector3 p(r * std::cos(th), r * std::sin(th), z);
    const double d = std::abs(tp.screw->signedDistance(p));
    const double dm = distanceToMesh(m, p);
    EXPECT_GE(d, dm - tp.screw->tessellationError_m() - 1e-9) << p.transpose();
    EXPECT_LE(d, dm / std::cos(lambda) + tp.screw->tessellationError_m() + 1e-9) << p.transpose();
  }
}

// The profile distance skips segments that provably cannot be the nearest; over
// points on, near and far from both parts' surfaces it returns the full scan's
// distance and gradient to the bit.
TEST_P(EveryThread, PrunedDistanceIsTheFullScansToTheBit) {
  const ThreadedPair tp = makeThreadedPair(GetParam());
  Rng rng(31);
  int differ = 0, n = 0;
  for (const Part* part : {tp.screw.get(), tp.nut.get()}) {
    const auto box = part->bounds();
    std::vector<Vector3> points;
    for (const auto& s : part->surfaceSamples(0.3e-3, 0.05e-3)) {
      points.push_back(s.p);
      points.push_back(s.p + rng.uniform(-60e-6, 60e-6) * s.n);  // within the contact threshold
    }
    for (int i = 0; i < 4000; ++i)
      points.emplace_back(rng.uniform(box.min().x(), box.max().x()), rng.uniform(box.min().y(), box.max().y()),
                          rng.uniform(box.min().z() - 1e-3, box.max().z() + 1e-3));
    for (const Vector3& p : points) {
      Vector3 g_pruned, g_full;
      detail::g_thread_full_scan = false;
      const double d_pruned = part->signedDistance(p, &g_pruned);
      detail::g_thread_full_scan = true;
      const double d_full = part->signedDistance(p, &g_full);
      detail::g_thread_full_scan = false;
      differ += !(d_pruned == d_full && g_pruned == g_full);
      ++n;
    }
  }
  EXPECT_EQ(differ, 0) << "of " << n << " points";
  EXPECT_GT(n, 10000);
}

TEST(Thread, ScrewMeshLoadsBackWatertight) {
  const ThreadedPair tp = makeThreadedPair("M6");
  const auto path = testing::freshTempPath("screw.stl").string();
  exportMesh(tp.screw->mesh(), path, "stlb");
  const TriangleMesh back = importMesh(path);
  EXPECT_TRUE(back.isWatertight());
  EXPECT_NEAR(back.volume(), tp.screw->mesh().volume(), 1e-5 * back.volume());
  std::filesystem::remove(path);
}

INSTANTIATE_TEST_SUITE_P(Iso261, EveryThread, ::testing::Values("M4", "M6", "M8"));

}  // namespace
}  // namespace fitbench::meshes
