// Side-by-side baseline: the same free-peg insertion with stock Bullet contact (a
// bore built as a compound of convex wedges, the best stock set-up we found) and
// with fitbench's graded contact, in one run. Wall penetration is measured
// geometrically against the ideal bore (the block's exact signed distance at dense
// peg samples), independently of either contact generator.
//
// Rig: a 20 mm H7/h6 (mid) steel peg, 0.2 kg, free, pushed down with 20 N; weak
// springs pull it towards 0.1 mm lateral offset and 0.02 rad tilt (5 N/m,
// 0.02 N m/rad); friction 0.1; 1 s.
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <chrono>
#include <cstdio>
#include <memory>

#include "fitbench/meshes/part.h"
#include "fitbench/scenes/physics_world.h"

using namespace fitbench;

namespace {

struct Outcome {
  double depth_m, max_penetration_m, rtf;
};

Outcome run(bool stock, double dt, int wedges) {
  meshes::PartPairSpec spec;
  meshes::PartPair pp = meshes::makePartPair(spec);
  std::shared_ptr<const meshes::Part> peg(std::move(pp.peg)), block(std::move(pp.block));
  const double Rh = pp.hole_geometry.size_m / 2, Rp = pp.peg_geometry.size_m / 2, L = pp.peg_geometry.length_m;
  const double D = pp.hole_geometry.depth_m;
  scenes::PhysicsWorld pw;
  pw.world().getSolverInfo().m_numIterations = 50;
  scenes::ContactSettings cs;
  cs.friction = 0.1;
  std::vector<std::unique_ptr<btCollisionShape>> keep;
  btCollisionShape* block_shape;
  btCollisionShape* peg_shape;
  std::unique_ptr<btCompoundShape> compound;
  if (stock) {
    compound = std::make_unique<btCompoundShape>();
    const double Ro = 0.03;
    for (int i = 0; i < wedges; ++i) {
      const double a0 = 2 * M_PI * i / wedges, a1 = 2 * M_PI * (i + 1) / wedges;
      auto hull = std::make_unique<btConvexHullShape>();
      for (double z : {-D, 0.0})
        for (double r : {Rh / std::cos(M_PI / wedges), Ro})
          for (double a : {a0, a1}) hull->addPoint(btVector3(r * std::cos(a), r * std::sin(a), z), false);
      hull->recalcLocalAabb();
      hull->setMargin(0);
      compound->addChildShape(btTransform::getIdentity(), hull.get());
      keep.push_back(std::move(hull));
    }
    auto floor = std::make_unique<btBoxShape>(btVector3(0.03, 0.03, 0.005));
    compound->addChildShape(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -D - 0.005)), floor.get());
    keep.push_back(std::move(floor));
    block_shape = compound.get();
    auto cyl = std::make_unique<btCylinderShapeZ>(btVector3(Rp, Rp, L / 2));
    cyl->setMargin(0.04 * Rp);  // Bullet puts a cylinder's margin inside its dimensions
    peg_shape = cyl.get();
    keep.push_back(std::move(cyl));
  } else {
    keep.push_back(std::make_unique<scenes::GradedPartShape>(block, Isometry3::Identity(), cs));
    block_shape = keep.back().get();
    Isometry3 X_CP = Isometry3::Identity();
    X_CP.translation() = Vector3(0, 0, -L / 2);
    keep.push_back(std::make_unique<scenes::GradedPartShape>(peg, X_CP, cs));
    peg_shape = keep.back().get();
  }
  btCollisionObject bo;
  bo.setCollisionShape(block_shape);
  bo.setFriction(0.1);
  pw.world().addCollisionObject(&bo, scenes::kGroupPart, scenes::kGroupPart);
  const double m = 0.2;
  btVector3 I(m * (3 * Rp * Rp + L * L) / 12, m * (3 * Rp * Rp + L * L) / 12, m * Rp * Rp / 2);
  btRigidBody::btRigidBodyConstructionInfo ci(m, nullptr, peg_shape, I);
  btRigidBody body(ci);
  body.setFriction(0.1);
  body.setActivationState(DISABLE_DEACTIVATION);
  body.setDamping(0, 0);
  btTransform T = btTransform::getIdentity();
  T.setOrigin(btVector3(0, 0, L / 2 - 2e-3));  // tip 2 mm inside the bore
  body.setWorldTransform(T);
  pw.world().addRigidBody(&body, scenes::kGroupPart, scenes::kGroupPart);

  const auto probe = peg->surfaceSamples(0.5e-3);
  double max_pen = 0, depth = 0;
  const int n = static_cast<int>(1.0 / dt);
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < n; ++k) {
    const btTransform& X = body.getWorldTransform();
    const btVector3 p = X.getOrigin();
    const btVector3 axis = X.getBasis().getColumn(2);
    body.applyCentralForce(btVector3(-5.0 * (p.x() - 1e-4), -5.0 * p.y(), -20.0));
    body.applyTorque(btVector3(0.02 * axis.y(), -0.02 * (axis.x() - 0.02), 0));
    pw.step(dt);
    if (k % 10 == 0) {
      Isometry3 X_WP = Isometry3::Identity();
      const btMatrix3x3& B = body.getWorldTransform().getBasis();
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) X_WP.linear()(i, j) = B[i][j];
      const btVector3 o = body.getWorldTransform().getOrigin();
      X_WP.translation() = Vector3(o.x(), o.y(), o.z()) + X_WP.linear() * Vector3(0, 0, -L / 2);
      depth = -X_WP.translation().z();
      // Wall penetration only (below the chamfer, above the floor region).
      for (const auto& s : probe) {
        const Vector3 q = X_WP * s.p;
        if (q.z() > -D + 1e-3 && q.z() < -1e-3) max_pen = std::max(max_pen, -block->signedDistance(q));
      }
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  pw.world().removeRigidBody(&body);
  pw.world().removeCollisionObject(&bo);
  return {depth, max_pen, 1.0 / wall};
}

}  // namespace

int main() {
  std::printf("free 20 mm H7/h6 peg (8.5 um radial clearance), 20 N push, 1 s, friction 0.1\n");
  std::printf("%-40s %10s %14s %8s\n", "contact", "depth mm", "wall pen. um", "rtf");
  for (int wedges : {64, 128}) {
    const Outcome o = run(true, 0.25e-3, wedges);
    std::printf("stock: compound of %3d wedges, 0.25 ms   %10.3f %14.2f %8.2f\n", wedges, o.depth_m * 1e3,
                o.max_penetration_m * 1e6, o.rtf);
  }
  for (double dt : {1e-3, 0.25e-3}) {
    const Outcome o = run(false, dt, 0);
    std::printf("fitbench graded contact, %.2f ms          %10.3f %14.2f %8.2f\n", dt * 1e3, o.depth_m * 1e3,
                o.max_penetration_m * 1e6, o.rtf);
  }
  return 0;
}
