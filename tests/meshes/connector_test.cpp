// Keyed connectors: meshes, exact distances, and the keying itself — the upright
// plug seats with clearance, the plug turned 180° meets the receptacle's key —
// confirmed by FCL.
#include <gtest/gtest.h>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "fcl_support.h"
#include "fitbench/meshes/connector.h"

namespace fitbench::meshes {
namespace {

Eigen::Isometry3d plugAt(double tip_z_m, double turn_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(turn_rad, Vector3::UnitZ()).toRotationMatrix();
  X.translation() = Vector3(0, 0, tip_z_m);
  return X;
}

double minDistance(const ConnectorPair& c, const Eigen::Isometry3d& X_RP) {
  double d = 1e9;
  for (const auto& s : c.plug->surfaceSamples(0.1e-3)) d = std::min(d, c.receptacle->signedDistance(X_RP * s.p));
  for (const auto& s : c.receptacle->surfaceSamples(0.1e-3))
    d = std::min(d, c.plug->signedDistance(X_RP.inverse() * s.p));
  return d;
}

class EveryConnector : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryConnector, MeshesAreClosedShellsAndDistancesExact) {
  const ConnectorPair c = makeConnectorPair(GetParam());
  Rng rng(5);
  for (const Part* part : {c.plug.get(), c.receptacle.get()}) {
    const TriangleMesh m = part->mesh();
    EXPECT_TRUE(m.isWatertight()) << part->kind();
    EXPECT_GT(m.volume(), 0.0);
    EXPECT_GT(part->surfaceSamples(0.5e-3).size(), 100u);
    const auto box = part->bounds();
    int checked = 0;
    for (int i = 0; i < 300; ++i) {
      Vector3 p;
      for (int k = 0; k < 3; ++k) p(k) = rng.uniform(box.min()(k) - 2e-3, box.max()(k) + 2e-3);
      const double d = part->signedDistance(p);
      const double dm = distanceToMesh(m, p);
      // Outside the material and outside the openings the distance is exact (inside,
      // the receptacle's overlapping shells make the mesh distance no reference).
      const bool in_opening = std::abs(p.x()) < 6.3e-3 && p.y() > -3.5e-3 && p.y() < 4.9e-3;
      if (d > 0 && !in_opening) {
        EXPECT_NEAR(d, dm, 1e-12) << part->kind() << " " << p.transpose();
        ++checked;
      }
    }
    EXPECT_GT(checked, 50);
  }
}

TEST_P(EveryConnector, IsKeyed) {
  const ConnectorPair c = makeConnectorPair(GetParam());
  // Upright, 0.2 mm short of seated: no contact; the smallest gap is the stated
  // lateral clearance. Seated, the tip rests on the floor (distance 0).
  EXPECT_NEAR(minDistance(c, plugAt(-c.mating_depth_m, 0.0)), 0.0, 1e-12);
  const Eigen::Isometry3d seated = plugAt(-c.mating_depth_m + 0.2e-3, 0.0);
  EXPECT_NEAR(minDistance(c, seated), c.side_clearance_m, 1e-9);
  fcl::CollisionObjectd plug(testing::toFcl(c.plug->mesh()), fcl::Transform3d(seated));
  fcl::CollisionObjectd rec(testing::toFcl(c.receptacle->mesh()), fcl::Transform3d::Identity());
  fcl::DistanceRequestd req;
  fcl::DistanceResultd res;
  fcl::distance(&plug, &rec, req, res);
  EXPECT_NEAR(res.min_distance, c.side_clearance_m, 1e-9);
  // Turned 180°: the key (carrier against tongue, tab against wall) meets the
  // receptacle once the tip is a few mm in.
  for (double depth : {4e-3, 8e-3, c.mating_depth_m}) {
    const Eigen::Isometry3d turned = plugAt(-depth, M_PI);
    EXPECT_LT(minDistance(c, turned), -0.1e-3) << "depth " << depth;
    fcl::CollisionObjectd p2(testing::toFcl(c.plug->mesh()), fcl::Transform3d(turned));
    fcl::CollisionRequestd creq;
    fcl::CollisionResultd cres;
    fcl::collide(&p2, &rec, creq, cres);
    EXPECT_TRUE(cres.isCollision()) << "depth " << depth;
  }
  // Turned 180° but short of the key: still free.
  EXPECT_GT(minDistance(c, plugAt(-0.5e-3, M_PI)), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Pairs, EveryConnector, ::testing::Values("usb_a", "rj45"));

TEST(Connector, UnknownNameIsRejected) { EXPECT_THROW(makeConnectorPair("hdmi"), FitError); }

}  // namespace
}  // namespace fitbench::meshes
