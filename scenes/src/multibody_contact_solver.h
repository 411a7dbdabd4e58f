// Bullet's multibody constraint solver with a faster set-up of contact rows
// between one multibody link and a static object (the arm's peg, plug or screw
// against its fixture).
//
// Bullet builds each contact row (one normal, two friction per contact) by
// walking the chain for the row's Jacobian and then running the articulated-body
// response to a unit impulse: 8,750 instructions per row, 44 % of an H7/h6
// insertion episode (callgrind; docs/contact.md, "Contact rows"). Both are linear in the
// row's wrench at the link origin, a = [d; (p − o) × d] for a direction d at a
// point p, so this solver computes them once per link and step for the six unit
// wrenches and combines them per row (13 multiply-adds per entry). The rows'
// constants (right-hand side, limits, CFM, restitution, warm start) follow
// Bullet's setupMultiBodyContactConstraint; every other manifold (two
// multibodies, rolling or spinning friction, cached friction directions) goes
// to Bullet's own set-up. The compliant elements' rows, if any, are solved as
// one block (soft_block.h). The iterations are Bullet's, with its rows inlined
// and rounded as Bullet rounds them (multibody_rows.cpp).
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include <vector>

#include "soft_block.h"

namespace fitbench::scenes {

class MultiBodyContactSolver : public btMultiBodyConstraintSolver {
 public:
  // fast_iterations: Bullet's iteration and rows as in multibody_rows.cpp (the
  // same values); false: Bullet's own.
  explicit MultiBodyContactSolver(bool fast_iterations = true) : fast_iterations_(fast_iterations) {}
  // Rows set up through the fast path since construction (for tests).
  long fastRows() const { return fast_rows_; }
  long iterations() const { return iterations_; }  // solver iterations since construction

 protected:
  // The compliant elements' rows as one block first (soft_block.h), then Bullet's rows.
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int numBodies, btPersistentManifold** manifolds,
                                int numManifolds, btTypedConstraint** constraints, int numConstraints,
                                const btContactSolverInfo& info, btIDebugDraw* debugDrawer) override;
  btScalar solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int numBodies,
                                         const btContactSolverInfo& info) override;
  void convertContacts(btPersistentManifold** manifolds, int num_manifolds, const btContactSolverInfo& info) override;

 private:
  struct LinkBasis {  // Jacobians and unit responses of the six unit wrenches at the link origin
    btMultiBody* mb = nullptr;
    int link = -1;
    btVector3 origin;
    std::vector<btScalar> jac, delta;  // 6 × ndof each
  };
  bool fastPathApplies(const btPersistentManifold& m, const btContactSolverInfo& info) const;
  LinkBasis& basisFor(btMultiBody* mb, int link);
  void convertFast(btPersistentManifold& m, const btContactSolverInfo& info);
  // One row along `dir` (from the multibody side's point of view) at the contact.
  void setupRow(btMultiBodySolverConstraint& c, const LinkBasis& basis, bool mb_is_A, const btVector3& normal,
                btManifoldPoint& cp, const btContactSolverInfo& info, bool is_friction);

  // Bullet's iteration and row solves with the same arithmetic, faster
  // (multibody_rows.cpp, compiled without floating-point contraction).
  struct RowSides {
    int ndof_a = 0, ndof_b = 0;
    btSolverBody* body_a = nullptr;
    btSolverBody* body_b = nullptr;
  };
  btScalar bulletIteration(int iteration, btCollisionObject** bodies, int numBodies, btPersistentManifold** manifolds,
                           int numManifolds, btTypedConstraint** constraints, int numConstraints,
                           const btContactSolverInfo& info, btIDebugDraw* debugDrawer);
  btScalar rowSum(const btMultiBodySolverConstraint& c, RowSides& s);  // the row's impulse change before clamping
  void applyExact(const btMultiBodySolverConstraint& c, const RowSides& s, btScalar delta);
  btScalar resolveRowExact(btMultiBodySolverConstraint& c);
  btScalar resolveConeExact(btMultiBodySolverConstraint& a, btMultiBodySolverConstraint& b);

  // The coupled iteration's rows (soft_block.h), in Bullet's conventions.
  btScalar rowVelocity(const btMultiBodySolverConstraint& c);  // J Δv
  void applyRow(const btMultiBodySolverConstraint& c, const SoftBlock::Coupling* k, btScalar dl);
  btScalar resolveCoupled(btMultiBodySolverConstraint& c, const SoftBlock::Coupling& k);
  btScalar resolveCoupledCone(btMultiBodySolverConstraint& a, const SoftBlock::Coupling* ka,
                              btMultiBodySolverConstraint& b, const SoftBlock::Coupling* kb);

  std::vector<LinkBasis> bases_;
  int bases_used_ = 0;
  std::vector<btPersistentManifold*> others_;
  std::vector<btPersistentManifold*> fast_;
  long fast_rows_ = 0;
  long iterations_ = 0;
  SoftBlock soft_;
  bool coupled_ = false, stale_ = true;
  bool fast_iterations_ = true;
};

}  // namespace fitbench::scenes
