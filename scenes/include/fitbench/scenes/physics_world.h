// A double-precision Bullet multibody world with the settings fitbench needs at
// micrometre scale: absolute contact breaking threshold, no sleeping, a
// deterministic single-threaded solver.
#pragma once

#include <memory>

#include "fitbench/scenes/graded_contact.h"

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

namespace fitbench::scenes {

static_assert(sizeof(btScalar) == sizeof(double), "fitbench needs Bullet's double-precision build");

struct SolverSettings {
  int iterations = 50;
  double erp = 0.2;               // [-] position error reduction of contacts
  bool split_impulse = false;
  double contact_breaking_threshold_m = 1e-3;  // absolute (Bullet's default scales with the shapes)
  double residual_threshold = 1e-12;  // [(N s)^2] early exit of the solver iterations
  // Set up contact rows between a multibody link and a static object from six
  // per-link unit responses instead of Bullet's per-row chain walks (same rows,
  // docs/contact.md, "Contact rows"); false: Bullet's own set-up.
  bool fast_contact_rows = true;
  // With fast_contact_rows: Bullet's solver iteration with its rows inlined and
  // no-op updates skipped, bit-identical to Bullet's own (docs/contact.md,
  // "Solver iterations"); false: Bullet's own iteration.
  bool fast_iterations = true;
};

class PhysicsWorld {
 public:
  explicit PhysicsWorld(const SolverSettings& settings = {});
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  btMultiBodyDynamicsWorld& world() { return *world_; }
  btCollisionDispatcher& dispatcher() { return *dispatcher_; }
  // Contact rows set up by the fast path so far (0 with fast_contact_rows off).
  long fastContactRows() const;
  long solverIterations() const;  // solver iterations so far (0 with fast_contact_rows off)
  // One fixed step of dt seconds (no interpolation substeps).
  void step(double dt_s);

 private:
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;
  std::unique_ptr<btCollisionAlgorithmCreateFunc> graded_contact_;
};

// Collision filter groups.
enum CollisionGroup : int { kGroupArm = 0x2, kGroupPart = 0x4 };

}  // namespace fitbench::scenes
