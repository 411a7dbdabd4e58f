// Bullet's iteration and row solves (btMultiBodyConstraintSolver, Bullet 3.24),
// with the same arithmetic in the same order, so that they round as Bullet's own:
// this file is compiled without floating-point contraction (scenes/CMakeLists.txt),
// as Debian's Bullet is built for the baseline ISA, without FMA. What differs is
// what costs: the rows are inlined, and an update by a zero impulse change (a
// contact that stays open, friction without a normal impulse) is not made, since
// it leaves every value as it is.
#include <BulletDynamics/ConstraintSolver/btSolverBody.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <cmath>

#include "multibody_contact_solver.h"

namespace fitbench::scenes {

namespace {

// Σ j[i] v[i] from i = 0, as Bullet sums it.
inline btScalar dotInOrder(const btScalar* j, const btScalar* v, int n) {
  btScalar s = 0;
  for (int i = 0; i < n; ++i) s += j[i] * v[i];
  return s;
}

inline void addScaled(btScalar* v, const btScalar* u, btScalar a, int n) {
  for (int i = 0; i < n; ++i) v[i] += u[i] * a;
}

// The row's new impulse `sum` clamped to [lo, hi] as Bullet clamps it; `delta`
// becomes the change actually made when a limit is hit.
inline void clampImpulse(btMultiBodySolverConstraint& c, btScalar sum, btScalar lo, btScalar hi, btScalar& delta) {
  if (sum < lo) {
    delta = lo - c.m_appliedImpulse;
    c.m_appliedImpulse = lo;
  } else if (sum > hi) {
    delta = hi - c.m_appliedImpulse;
    c.m_appliedImpulse = hi;
  } else {
    c.m_appliedImpulse = sum;
  }
}

}  // namespace

btScalar MultiBodyContactSolver::rowSum(const btMultiBodySolverConstraint& c, RowSides& s) {
  btScalar delta = c.m_rhs - btScalar(c.m_appliedImpulse) * c.m_cfm;
  btScalar dv_a = 0, dv_b = 0;
  if (c.m_multiBodyA) {
    s.ndof_a = c.m_multiBodyA->getNumDofs() + 6;
    dv_a += dotInOrder(&m_data.m_jacobians[c.m_jacAindex], &m_data.m_deltaVelocities[c.m_deltaVelAindex], s.ndof_a);
  } else if (c.m_solverBodyIdA >= 0) {
    s.body_a = &m_tmpSolverBodyPool[c.m_solverBodyIdA];
    dv_a += c.m_contactNormal1.dot(s.body_a->internalGetDeltaLinearVelocity()) +
            c.m_relpos1CrossNormal.dot(s.body_a->internalGetDeltaAngularVelocity());
  }
  if (c.m_multiBodyB) {
    s.ndof_b = c.m_multiBodyB->getNumDofs() + 6;
    dv_b += dotInOrder(&m_data.m_jacobians[c.m_jacBindex], &m_data.m_deltaVelocities[c.m_deltaVelBindex], s.ndof_b);
  } else if (c.m_solverBodyIdB >= 0) {
    s.body_b = &m_tmpSolverBodyPool[c.m_solverBodyIdB];
    dv_b += c.m_contactNormal2.dot(s.body_b->internalGetDeltaLinearVelocity()) +
            c.m_relpos2CrossNormal.dot(s.body_b->internalGetDeltaAngularVelocity());
  }
  delta -= dv_a * c.m_jacDiagABInv;
  delta -= dv_b * c.m_jacDiagABInv;
  return delta;
}

void MultiBodyContactSolver::applyExact(const btMultiBodySolverConstraint& c, const RowSides& s, btScalar delta) {
  if (delta == 0) return;  // adds ±0 everywhere: nothing changes
  // Bullet 3.24 updates the multibody's velocity change at once too
  // (DIRECTLY_UPDATE_VELOCITY_DURING_SOLVER_ITERATIONS).
  if (c.m_multiBodyA) {
    const btScalar* unit = &m_data.m_deltaVelocitiesUnitImpulse[c.m_jacAindex];
    addScaled(&m_data.m_deltaVelocities[c.m_deltaVelAindex], unit, delta, s.ndof_a);
    c.m_multiBodyA->applyDeltaVeeMultiDof2(unit, delta);
  } else if (c.m_solverBodyIdA >= 0)
    s.body_a->internalApplyImpulse(c.m_contactNormal1 * s.body_a->internalGetInvMass(), c.m_angularComponentA, delta);
  if (c.m_multiBodyB) {
    const btScalar* unit = &m_data.m_deltaVelocitiesUnitImpulse[c.m_jacBindex];
    addScaled(&m_data.m_deltaVelocities[c.m_deltaVelBindex], unit, delta, s.ndof_b);
    c.m_multiBodyB->applyDeltaVeeMultiDof2(unit, delta);
  } else if (c.m_solverBodyIdB >= 0)
    s.body_b->internalApplyImpulse(c.m_contactNormal2 * s.body_b->internalGetInvMass(), c.m_angularComponentB, delta);
}

btScalar MultiBodyContactSolver::resolveRowExact(btMultiBodySolverConstraint& c) {
  RowSides s;
  btScalar delta = rowSum(c, s);
  clampImpulse(c, btScalar(c.m_appliedImpulse) + delta, c.m_lowerLimit, c.m_upperLimit, delta);
  applyExact(c, s, delta);
  return delta / c.m_jacDiagABInv;
}

btScalar MultiBodyContactSolver::resolveConeExact(btMultiBodySolverConstraint& a, btMultiBodySolverConstraint& b) {
  // A disc of radius 0 with both impulses at zero keeps them at zero (finite
  // velocities): every outcome below is ±0, and so is the residual.
  if (a.m_lowerLimit == 0 && b.m_lowerLimit == 0 && a.m_appliedImpulse == 0 && b.m_appliedImpulse == 0 &&
      a.m_jacDiagABInv != 0 && b.m_jacDiagABInv != 0)
    return 0;
  RowSides s;
  btScalar delta_b = rowSum(b, s);
  const btScalar sum_b = btScalar(b.m_appliedImpulse) + delta_b;
  btScalar delta_a = rowSum(a, s);
  const btScalar sum_a = btScalar(a.m_appliedImpulse) + delta_a;
  if (sum_a * sum_a + sum_b * sum_b >= a.m_lowerLimit * b.m_lowerLimit) {
    const btScalar angle = btAtan2(sum_a, sum_b);
    const btScalar clip_a = btFabs(a.m_lowerLimit * btSin(angle));
    const btScalar clip_b = btFabs(b.m_lowerLimit * btCos(angle));
    clampImpulse(a, sum_a, -clip_a, clip_a, delta_a);
    clampImpulse(b, sum_b, -clip_b, clip_b, delta_b);
  } else {
    a.m_appliedImpulse = sum_a;
    b.m_appliedImpulse = sum_b;
  }
  applyExact(a, s, delta_a);
  applyExact(b, s, delta_b);
  return delta_a / a.m_jacDiagABInv + delta_b / b.m_jacDiagABInv;
}

btScalar MultiBodyContactSolver::bulletIteration(int iteration, btCollisionObject** bodies, int numBodies,
                                                 btPersistentManifold** manifolds, int numManifolds,
                                                 btTypedConstraint** constraints, int numConstraints,
                                                 const btContactSolverInfo& info, btIDebugDraw* debugDrawer) {
  btScalar residual = btSequentialImpulseConstraintSolver::solveSingleIteration(
      iteration, bodies, numBodies, manifolds, numManifolds, constraints, numConstraints, info, debugDrawer);
  auto touched = [](const btMultiBodySolverConstraint& c) {
    if (c.m_multiBodyA) c.m_multiBodyA->setPosUpdated(false);
    if (c.m_multiBodyB) c.m_multiBodyB->setPosUpdated(false);
  };
  auto take = [&](btScalar r) { residual = btMax(residual, r * r); };
  const int n_other = m_multiBodyNonContactConstraints.size();
  for (int i = 0; i < info.m_numNonContactInnerIterations; ++i)
    for (int j = 0; j < n_other; ++j) {
      btMultiBodySolverConstraint& c = m_multiBodyNonContactConstraints[iteration & 1 ? j : n_other - 1 - j];
      take(resolveRowExact(c));
      touched(c);
    }
  const bool solve = iteration < info.m_numIterations;
  for (int j = 0; j < m_multiBodyNormalContactConstraints.size(); ++j) {
    btMultiBodySolverConstraint& c = m_multiBodyNormalContactConstraints[j];
    take(solve ? resolveRowExact(c) : btScalar(0));
    touched(c);
  }
  if (!solve) return residual;
  for (int j = 0; j < m_multiBodySpinningFrictionContactConstraints.size(); ++j) {
    btMultiBodySolverConstraint& c = m_multiBodySpinningFrictionContactConstraints[j];
    const btScalar normal = m_multiBodyNormalContactConstraints[c.m_frictionIndex].m_appliedImpulse;
    if (normal > btScalar(0)) {
      c.m_lowerLimit = -(c.m_friction * normal);
      c.m_upperLimit = c.m_friction * normal;
      take(resolveRowExact(c));
      touched(c);
    }
  }
  auto cones = [&](btMultiBodyConstraintArray& rows, bool need_normal) {
    for (int j = 0; j + 1 < rows.size(); j += 2) {
      btMultiBodySolverConstraint& a = rows[j];
      btMultiBodySolverConstraint& b = rows[j + 1];
      const btScalar normal = m_multiBodyNormalContactConstraints[a.m_frictionIndex].m_appliedImpulse;
      if (a.m_frictionIndex != b.m_frictionIndex || (need_normal && !(normal > btScalar(0)))) continue;
      a.m_lowerLimit = -(a.m_friction * normal);
      a.m_upperLimit = a.m_friction * normal;
      b.m_lowerLimit = -(b.m_friction * normal);
      b.m_upperLimit = b.m_friction * normal;
      take(resolveConeExact(a, b));
      touched(a);
      touched(b);
    }
  };
  cones(m_multiBodyTorsionalFrictionContactConstraints, true);
  cones(m_multiBodyFrictionContactConstraints, false);
  return residual;
}

}  // namespace fitbench::scenes
