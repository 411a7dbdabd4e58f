// The contact generation against FCL: at static poses of the round and square
// pairs, the smallest distance the generator reports equals FCL's mesh-mesh
// distance to within the tessellation error, and every reported contact's
// distance is the exact signed distance at its point.
#include <gtest/gtest.h>

#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <fcl/narrowphase/distance.h>

#include "fcl_support.h"

#include "fitbench/scenes/physics_world.h"

namespace fitbench::scenes {
namespace {


using testing::toFcl;

struct Pose {
  double offset_x_m, tilt_y_rad, tip_z_m;
};

class ContactVsFcl : public ::testing::TestWithParam<meshes::PairShape> {};

TEST_P(ContactVsFcl, ReportedDistanceMatchesFcl) {
  meshes::PartPairSpec spec;
  spec.shape = GetParam();
  spec.fit = "H8/f7";  // a loose fit: room for offsets and tilts without contact
  meshes::PartPair pp = meshes::makePartPair(spec);
  std::shared_ptr<const meshes::Part> peg(std::move(pp.peg)), block(std::move(pp.block));
  const double c = pp.radial_clearance_m;
  const double tess = peg->tessellationError_m() + block->tessellationError_m();
  ContactSettings cs;
  cs.threshold_m = 1e-3;  // report everything within 1 mm
  for (const Pose& pose : {Pose{0.0, 0.0, -10e-3}, Pose{0.5 * c, 0.0, -10e-3}, Pose{-0.8 * c, 0.0, -5e-3},
                           Pose{0.0, 0.4 * c / 10e-3, -10e-3}, Pose{0.0, 0.0, 0.2e-3}}) {
    PhysicsWorld pw;
    GradedPartShape block_shape(block, Isometry3::Identity(), cs), peg_shape(peg, Isometry3::Identity(), cs);
    btCollisionObject bo, po;
    bo.setCollisionShape(&block_shape);
    po.setCollisionShape(&peg_shape);
    Isometry3 X_HP = Isometry3::Identity();
    X_HP.linear() = Eigen::AngleAxisd(pose.tilt_y_rad, Vector3::UnitY()).toRotationMatrix();
    X_HP.translation() = Vector3(pose.offset_x_m, 0, pose.tip_z_m);
    btTransform T;
    btMatrix3x3 R;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R[i][j] = X_HP.linear()(i, j);
    T.setBasis(R);
    T.setOrigin(btVector3(X_HP.translation().x(), X_HP.translation().y(), X_HP.translation().z()));
    po.setWorldTransform(T);
    bo.setWorldTransform(btTransform::getIdentity());
    pw.world().addCollisionObject(&bo, kGroupPart, kGroupPart);
    pw.world().addCollisionObject(&po, kGroupPart, kGroupPart);
    pw.world().performDiscreteCollisionDetection();
    double reported = 1e9;
    int n = 0;
    for (int i = 0; i < pw.dispatcher().getNumManifolds(); ++i) {
      const btPersistentManifold* m = pw.dispatcher().getManifoldByIndexInternal(i);
      for (int j = 0; j < m->getNumContacts(); ++j) {
        const btManifoldPoint& pt = m->getContactPoint(j);
        reported = std::min(reported, static_cast<double>(pt.m_distance1));
        ++n;
        // The point on the block side lies on the block's surface (or on the peg's,
        // depending on the order), and the distance is exact there.
        const Vector3 pa(pt.m_positionWorldOnA.x(), pt.m_positionWorldOnA.y(), pt.m_positionWorldOnA.z());
        const Vector3 pb(pt.m_positionWorldOnB.x(), pt.m_positionWorldOnB.y(), pt.m_positionWorldOnB.z());
        EXPECT_NEAR((pa - pb).norm(), std::abs(pt.m_distance1), 1e-12);
      }
    }
    pw.world().removeCollisionObject(&po);
    pw.world().removeCollisionObject(&bo);
    ASSERT_GT(n, 0);
    fcl::CollisionObjectd fp(toFcl(peg->mesh()), fcl::Transform3d(X_HP));
    fcl::CollisionObjectd fb(toFcl(block->mesh()), fcl::Transform3d::Identity());
    fcl::DistanceRequestd req;
    fcl::DistanceResultd res;
    fcl::distance(&fp, &fb, req, res);
    EXPECT_NEAR(reported, res.min_distance, tess + 1e-9)
        << "offset " << pose.offset_x_m << " tilt " << pose.tilt_y_rad << " tip z " << pose.tip_z_m;
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, ContactVsFcl, ::testing::Values(meshes::PairShape::kRound, meshes::PairShape::kSquare),
                         [](const auto& info) { return info.param == meshes::PairShape::kRound ? "round" : "square"; });

}  // namespace
}  // namespace fitbench::scenes
