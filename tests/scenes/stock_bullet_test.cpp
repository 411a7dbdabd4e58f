// Why the F/T sensor is not Bullet's joint feedback (docs/why-graded-contact.md):
// Bullet 3.24's btMultiBodyJointFeedback reads a payload's weight correctly
// when no joint carries torque, and wrongly once an upstream joint holds the
// chain with a motor torque, the case of every robot (the bug bullet3 pull
// request #4583 fixes after 3.24). The rig is that pull request's: a link held
// by a revolute joint, a payload fixed to its end through the sensed joint.
#include <gtest/gtest.h>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointFeedback.h>
#include <btBulletDynamicsCommon.h>

#include <memory>

namespace {

constexpr double kG = 9.81, kLinkMass = 1.0, kPayloadMass = 1.0, kArm = 0.5;  // [m/s^2], [kg], [m]

// The sensed joint's reaction force magnitude after 100 steps of 1 ms, static
// under gravity: the upstream joint either held by its gravity torque or fixed.
double sensedForce_N(bool upstream_is_motor_held) {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, 0, -kG));
  auto mb = std::make_unique<btMultiBody>(2, 0.0, btVector3(0, 0, 0), true, false);
  const btVector3 I(0.01, 0.01, 0.01);
  const btQuaternion identity(0, 0, 0, 1);
  // Link 0: centre of mass kArm along y from its pivot (a horizontal arm).
  if (upstream_is_motor_held)
    mb->setupRevolute(0, kLinkMass, I, -1, identity, btVector3(1, 0, 0), btVector3(0, 0, 0), btVector3(0, kArm, 0), true);
  else
    mb->setupFixed(0, kLinkMass, I, -1, identity, btVector3(0, 0, 0), btVector3(0, kArm, 0), true);
  // Link 1: the payload, fixed kArm beyond link 0's centre of mass.
  mb->setupFixed(1, kPayloadMass, I, 0, identity, btVector3(0, kArm, 0), btVector3(0, 0, 0), true);
  btMultiBodyJointFeedback feedback;
  mb->getLink(1).m_jointFeedback = &feedback;
  mb->finalizeMultiDof();
  world.addMultiBody(mb.get());
  const double hold_Nm = -kG * (kLinkMass * kArm + kPayloadMass * 2 * kArm);  // cancels gravity about x
  for (int k = 0; k < 100; ++k) {
    if (upstream_is_motor_held) mb->addJointTorque(0, -hold_Nm);
    world.stepSimulation(1e-3, 0, 1e-3);
  }
  EXPECT_LT(std::abs(mb->getJointPos(0)), upstream_is_motor_held ? 1e-6 : 1.0) << "the rig is static";
  world.removeMultiBody(mb.get());
  return feedback.m_reactionForces.getLinear().norm();
}

TEST(StockBulletJointFeedback, ReadsTheWeightOnlyWhenNoJointCarriesTorque) {
  const double weight_N = kPayloadMass * kG;
  const double fixed = sensedForce_N(false), held = sensedForce_N(true);
  EXPECT_NEAR(fixed, weight_N, 0.01 * weight_N);
  EXPECT_GT(std::abs(held - weight_N), 0.1 * weight_N) << "Bullet's joint feedback is right here: see bullet3 #4583";
  RecordProperty("weight_N", std::to_string(weight_N));
  RecordProperty("fixed_chain_N", std::to_string(fixed));
  RecordProperty("motor_held_N", std::to_string(held));
  std::printf("payload weight %.3f N; joint feedback: fixed chain %.3f N, motor-held chain %.3f N\n", weight_N, fixed,
              held);
}

}  // namespace
