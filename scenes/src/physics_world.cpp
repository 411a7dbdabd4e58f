#include "fitbench/scenes/physics_world.h"

#include "multibody_contact_solver.h"

extern btScalar gContactBreakingThreshold;

namespace fitbench::scenes {

PhysicsWorld::PhysicsWorld(const SolverSettings& s)
    : config_(std::make_unique<btDefaultCollisionConfiguration>()),
      dispatcher_(std::make_unique<btCollisionDispatcher>(config_.get())),
      broadphase_(std::make_unique<btDbvtBroadphase>()),
      solver_(s.fast_contact_rows ? std::make_unique<MultiBodyContactSolver>(s.fast_iterations)
                                  : std::make_unique<btMultiBodyConstraintSolver>()),
      world_(std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(),
                                                         config_.get())) {
  // The default breaking threshold is relative to the shape size; make it absolute.
  dispatcher_->setDispatcherFlags(0);
  gContactBreakingThreshold = s.contact_breaking_threshold_m;
  world_->setGravity(btVector3(0, 0, -9.81));
  graded_contact_ = registerGradedContact(*dispatcher_);
  auto& info = world_->getSolverInfo();
  info.m_numIterations = s.iterations;
  info.m_erp = s.erp;
  info.m_erp2 = s.erp;
  info.m_splitImpulse = s.split_impulse ? 1 : 0;
  info.m_minimumSolverBatchSize = 1;
  // Stop iterating once the impulses have converged (Bullet default: never).
  info.m_leastSquaresResidualThreshold = s.residual_threshold;
  world_->setSynchronizeAllMotionStates(false);
}

PhysicsWorld::~PhysicsWorld() {
  // Remove what scenes added but did not remove, so Bullet does not touch freed memory.
  for (int i = world_->getNumMultiBodyConstraints() - 1; i >= 0; --i)
    world_->removeMultiBodyConstraint(world_->getMultiBodyConstraint(i));
  for (int i = world_->getNumMultibodies() - 1; i >= 0; --i) world_->removeMultiBody(world_->getMultiBody(i));
  for (int i = world_->getNumCollisionObjects() - 1; i >= 0; --i)
    world_->removeCollisionObject(world_->getCollisionObjectArray()[i]);
}

long PhysicsWorld::fastContactRows() const {
  const auto* fast = dynamic_cast<const MultiBodyContactSolver*>(solver_.get());
  return fast ? fast->fastRows() : 0;
}

long PhysicsWorld::solverIterations() const {
  const auto* fast = dynamic_cast<const MultiBodyContactSolver*>(solver_.get());
  return fast ? fast->iterations() : 0;
}

void PhysicsWorld::step(double dt_s) { world_->stepSimulation(dt_s, 0, dt_s); }

}  // namespace fitbench::scenes
