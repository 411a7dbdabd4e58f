#include "multibody_contact_solver.h"

#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

namespace fitbench::scenes {

namespace {

const btMultiBodyLinkCollider* linkCollider(const btCollisionObject* o) { return btMultiBodyLinkCollider::upcast(o); }

bool isStatic(const btCollisionObject* o) {
  return !linkCollider(o) && (o->isStaticObject() || o->isKinematicObject()) && !btRigidBody::upcast(o);
}

}  // namespace

bool MultiBodyContactSolver::fastPathApplies(const btPersistentManifold& m, const btContactSolverInfo& info) const {
  if (info.m_solverMode & SOLVER_ENABLE_FRICTION_DIRECTION_CACHING) return false;
  const btCollisionObject* a = m.getBody0();
  const btCollisionObject* b = m.getBody1();
  const bool a_link = linkCollider(a) != nullptr, b_link = linkCollider(b) != nullptr;
  if (a_link == b_link) return false;                 // two multibodies, or none
  if (!isStatic(a_link ? b : a)) return false;        // the other side must not move
  for (int j = 0; j < m.getNumContacts(); ++j) {
    const btManifoldPoint& cp = m.getContactPoint(j);
    if (cp.m_combinedRollingFriction > 0 || cp.m_combinedSpinningFriction > 0) return false;
    if (cp.m_contactPointFlags & BT_CONTACT_FLAG_FRICTION_ANCHOR) return false;
  }
  return true;
}

void MultiBodyContactSolver::convertContacts(btPersistentManifold** manifolds, int num_manifolds,
                                             const btContactSolverInfo& info) {
  others_.clear();
  fast_.clear();
  for (int i = 0; i < num_manifolds; ++i)
    (fastPathApplies(*manifolds[i], info) ? fast_ : others_).push_back(manifolds[i]);
  // Bullet's own set-up for the rest, and for the non-contact constraints it
  // converts after the contacts.
  btMultiBodyConstraintSolver::convertContacts(others_.data(), static_cast<int>(others_.size()), info);
  bases_used_ = 0;
  for (btPersistentManifold* m : fast_) convertFast(*m, info);
  soft_.take(m_multiBodyNonContactConstraints, m_data);
  // The coupled iteration below follows Bullet's implicit-cone friction; in any
  // other mode the contacts stay Bullet's own rows.
  coupled_ = !soft_.empty() && (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) &&
             !(info.m_solverMode & SOLVER_DISABLE_IMPLICIT_CONE_FRICTION);
  stale_ = true;
  if (coupled_)
    soft_.couple(m_multiBodyNonContactConstraints, m_multiBodyNormalContactConstraints,
                 m_multiBodyFrictionContactConstraints, m_data, info.m_sor);
}

btScalar MultiBodyContactSolver::solveSingleIteration(int iteration, btCollisionObject** bodies, int numBodies,
                                                      btPersistentManifold** manifolds, int numManifolds,
                                                      btTypedConstraint** constraints, int numConstraints,
                                                      const btContactSolverInfo& info, btIDebugDraw* debugDrawer) {
  ++iterations_;
  // Bullet's own iteration serves the modes other than implicit-cone friction.
  const bool cone_mode =
      (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) && !(info.m_solverMode & SOLVER_DISABLE_IMPLICIT_CONE_FRICTION);
  auto bullet_iteration = [&] {
    return cone_mode && fast_iterations_ ? bulletIteration(iteration, bodies, numBodies, manifolds, numManifolds, constraints, numConstraints,
                                       info, debugDrawer)
                     : btMultiBodyConstraintSolver::solveSingleIteration(iteration, bodies, numBodies, manifolds,
                                                                         numManifolds, constraints, numConstraints, info,
                                                                         debugDrawer);
  };
  if (soft_.empty()) return bullet_iteration();
  if (!coupled_)  // only outside the implicit-cone mode (convertContacts)
    return btMax(btScalar(soft_.iterate(m_data)),
                 btMultiBodyConstraintSolver::solveSingleIteration(iteration, bodies, numBodies, manifolds, numManifolds,
                                                                   constraints, numConstraints, info, debugDrawer));
  // The coupled rows keep the block's rows satisfied, so the block needs solving
  // again only after a row of Bullet's own has moved something.
  const btScalar soft = stale_ ? btScalar(soft_.iterate(m_data)) : btScalar(0);
  stale_ = false;
  // Bullet's iteration (btMultiBodyConstraintSolver::solveSingleIteration, 3.24)
  // in its order, with the contact rows on the block's bodies solved coupled.
  btScalar residual = btSequentialImpulseConstraintSolver::solveSingleIteration(
      iteration, bodies, numBodies, manifolds, numManifolds, constraints, numConstraints, info, debugDrawer);
  residual = btMax(residual, soft);
  auto square = [&](btScalar r) { residual = btMax(residual, r * r); };
  auto bullet = [&](btScalar r) {  // one of Bullet's rows
    stale_ = stale_ || r != 0;
    square(r);
  };
  auto resolve = [&](btMultiBodySolverConstraint& c, const SoftBlock::Coupling* k) {
    if (k)
      square(resolveCoupled(c, *k));
    else
      bullet(fast_iterations_ ? resolveRowExact(c) : resolveSingleConstraintRowGeneric(c));
  };
  const int n_other = m_multiBodyNonContactConstraints.size();
  for (int i = 0; i < info.m_numNonContactInnerIterations; ++i)
    for (int j = 0; j < n_other; ++j) {
      const int r = iteration & 1 ? j : n_other - 1 - j;
      resolve(m_multiBodyNonContactConstraints[r], soft_.other(r));
    }
  for (int j = 0; j < m_multiBodyNormalContactConstraints.size(); ++j) {
    btMultiBodySolverConstraint& c = m_multiBodyNormalContactConstraints[j];
    // A row without impulse that its velocity would push negative stays at zero,
    // coupled or not: skip it (the candidate contacts of a step mostly do).
    if (c.m_appliedImpulse == 0 && c.m_jacDiagABInv > 0 && c.m_rhs - rowVelocity(c) * c.m_jacDiagABInv <= 0) continue;
    resolve(c, soft_.normal(j));
  }
  for (int j = 0; j < m_multiBodySpinningFrictionContactConstraints.size(); ++j) {
    btMultiBodySolverConstraint& c = m_multiBodySpinningFrictionContactConstraints[j];
    const btScalar normal = m_multiBodyNormalContactConstraints[c.m_frictionIndex].m_appliedImpulse;
    if (normal > 0) {
      c.m_lowerLimit = -c.m_friction * normal;
      c.m_upperLimit = c.m_friction * normal;
      bullet(fast_iterations_ ? resolveRowExact(c) : resolveSingleConstraintRowGeneric(c));
    }
  }
  auto cone = [&](btMultiBodyConstraintArray& rows, bool coupled) {
    for (int j = 0; j + 1 < rows.size(); j += 2) {
      btMultiBodySolverConstraint& a = rows[j];
      btMultiBodySolverConstraint& b = rows[j + 1];
      const btScalar normal = m_multiBodyNormalContactConstraints[a.m_frictionIndex].m_appliedImpulse;
      if (a.m_frictionIndex != b.m_frictionIndex || (!coupled && !(normal > 0))) continue;
      if (!(normal > 0) && a.m_appliedImpulse == 0 && b.m_appliedImpulse == 0) continue;  // stays at zero
      a.m_lowerLimit = b.m_lowerLimit = -a.m_friction * normal;
      a.m_upperLimit = b.m_upperLimit = a.m_friction * normal;
      const SoftBlock::Coupling* ka = coupled ? soft_.friction(j) : nullptr;
      const SoftBlock::Coupling* kb = coupled ? soft_.friction(j + 1) : nullptr;
      if (ka || kb)
        square(resolveCoupledCone(a, ka, b, kb));
      else
        bullet(fast_iterations_ ? resolveConeExact(a, b) : resolveConeFrictionConstraintRows(a, b));
    }
  };
  cone(m_multiBodyTorsionalFrictionContactConstraints, false);
  cone(m_multiBodyFrictionContactConstraints, true);
  soft_.flush(m_data);
  return residual;
}

btScalar MultiBodyContactSolver::rowVelocity(const btMultiBodySolverConstraint& c) {
  btScalar v = 0;
  for (int side = 0; side < 2; ++side) {
    const btMultiBody* mb = side == 0 ? c.m_multiBodyA : c.m_multiBodyB;
    const int body = side == 0 ? c.m_solverBodyIdA : c.m_solverBodyIdB;
    if (mb) {
      const int n = mb->getNumDofs() + 6;
      const btScalar* j = &m_data.m_jacobians[side == 0 ? c.m_jacAindex : c.m_jacBindex];
      const btScalar* dv = &m_data.m_deltaVelocities[side == 0 ? c.m_deltaVelAindex : c.m_deltaVelBindex];
      for (int i = 0; i < n; ++i) v += j[i] * dv[i];
    } else if (body >= 0) {
      btSolverBody& b = m_tmpSolverBodyPool[body];
      v += side == 0 ? c.m_contactNormal1.dot(b.internalGetDeltaLinearVelocity()) +
                           c.m_relpos1CrossNormal.dot(b.internalGetDeltaAngularVelocity())
                     : c.m_contactNormal2.dot(b.internalGetDeltaLinearVelocity()) +
                           c.m_relpos2CrossNormal.dot(b.internalGetDeltaAngularVelocity());
    }
  }
  return v;
}

void MultiBodyContactSolver::applyRow(const btMultiBodySolverConstraint& c, const SoftBlock::Coupling* k, btScalar dl) {
  if (k) {  // the coupled multibody: its share at once, the block's with it (soft_block.h)
    const int vel = k->side == 1 ? c.m_deltaVelBindex : c.m_deltaVelAindex;
    btMultiBody* mb = k->side == 1 ? c.m_multiBodyB : c.m_multiBodyA;
    const double* u = soft_.unit(*k);
    for (int i = 0, n = mb->getNumDofs() + 6; i < n; ++i) m_data.m_deltaVelocities[vel + i] += u[i] * dl;
    soft_.follow(*k, dl, m_data);
  }
  for (int side = 0; side < 2; ++side) {
    if (k && (k->side == side || k->side == SoftBlock::kBothSides)) continue;
    btMultiBody* mb = side == 0 ? c.m_multiBodyA : c.m_multiBodyB;
    const int body = side == 0 ? c.m_solverBodyIdA : c.m_solverBodyIdB;
    if (mb) {
      btScalar* unit = &m_data.m_deltaVelocitiesUnitImpulse[side == 0 ? c.m_jacAindex : c.m_jacBindex];
      applyDeltaVee(unit, dl, side == 0 ? c.m_deltaVelAindex : c.m_deltaVelBindex, mb->getNumDofs() + 6);
      mb->applyDeltaVeeMultiDof2(unit, dl);
    } else if (body >= 0) {
      btSolverBody& b = m_tmpSolverBodyPool[body];
      if (side == 0)
        b.internalApplyImpulse(c.m_contactNormal1 * b.internalGetInvMass(), c.m_angularComponentA, dl);
      else
        b.internalApplyImpulse(c.m_contactNormal2 * b.internalGetInvMass(), c.m_angularComponentB, dl);
    }
  }
}

btScalar MultiBodyContactSolver::resolveCoupled(btMultiBodySolverConstraint& c, const SoftBlock::Coupling& k) {
  btScalar dl = k.rhs - c.m_appliedImpulse * k.cfm - rowVelocity(c) * k.inv;
  const btScalar sum = c.m_appliedImpulse + dl;
  const btScalar clamped = btMin(btMax(sum, c.m_lowerLimit), c.m_upperLimit);
  dl = clamped - c.m_appliedImpulse;
  c.m_appliedImpulse = clamped;
  applyRow(c, &k, dl);
  return dl / k.inv;
}

btScalar MultiBodyContactSolver::resolveCoupledCone(btMultiBodySolverConstraint& a, const SoftBlock::Coupling* ka,
                                                    btMultiBodySolverConstraint& b, const SoftBlock::Coupling* kb) {
  // Bullet's cone: both rows from the same velocities, then the sum clipped to the
  // disc of radius μ λ_n along its direction.
  auto unclipped = [&](const btMultiBodySolverConstraint& c, const SoftBlock::Coupling* k) {
    const btScalar inv = k ? k->inv : c.m_jacDiagABInv, rhs = k ? k->rhs : c.m_rhs, cfm = k ? k->cfm : c.m_cfm;
    return c.m_appliedImpulse + rhs - c.m_appliedImpulse * cfm - rowVelocity(c) * inv;
  };
  const btScalar sum_b = unclipped(b, kb), sum_a = unclipped(a, ka);
  btScalar new_a = sum_a, new_b = sum_b;
  // Both rows share the limit μ λ_n, so Bullet's clip (|L sin φ|, |L cos φ| with
  // φ = atan2(a, b)) is the radial projection onto the disc, without the trigonometry.
  const btScalar r2 = sum_a * sum_a + sum_b * sum_b, limit = btFabs(a.m_lowerLimit);
  if (r2 >= a.m_lowerLimit * b.m_lowerLimit && r2 > 0) {
    const btScalar scale = limit / btSqrt(r2);
    if (scale < 1) {
      new_a = sum_a * scale;
      new_b = sum_b * scale;
    }
  }
  const btScalar dl_a = new_a - a.m_appliedImpulse, dl_b = new_b - b.m_appliedImpulse;
  a.m_appliedImpulse = new_a;
  b.m_appliedImpulse = new_b;
  applyRow(a, ka, dl_a);
  applyRow(b, kb, dl_b);
  return dl_a / (ka ? ka->inv : a.m_jacDiagABInv) + dl_b / (kb ? kb->inv : b.m_jacDiagABInv);
}

btScalar MultiBodyContactSolver::solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int numBodies,
                                                               const btContactSolverInfo& info) {
  soft_.finish();
  return btMultiBodyConstraintSolver::solveGroupCacheFriendlyFinish(bodies, numBodies, info);
}

MultiBodyContactSolver::LinkBasis& MultiBodyContactSolver::basisFor(btMultiBody* mb, int link) {
  for (int i = 0; i < bases_used_; ++i)
    if (bases_[i].mb == mb && bases_[i].link == link) return bases_[i];
  if (bases_used_ == static_cast<int>(bases_.size())) bases_.emplace_back();
  LinkBasis& b = bases_[bases_used_++];
  b.mb = mb;
  b.link = link;
  b.origin = link < 0 ? mb->getBasePos() : mb->getLink(link).m_cachedWorldTransform.getOrigin();
  const int ndof = mb->getNumDofs() + 6;
  b.jac.resize(6 * ndof);
  b.delta.resize(6 * ndof);
  const btVector3 zero(0, 0, 0);
  for (int k = 0; k < 6; ++k) {
    btVector3 e(0, 0, 0);
    e[k % 3] = 1;
    mb->fillConstraintJacobianMultiDof(link, b.origin, k < 3 ? zero : e, k < 3 ? e : zero, &b.jac[k * ndof],
                                       m_data.scratch_r, m_data.scratch_v, m_data.scratch_m);
    mb->calcAccelerationDeltasMultiDof(&b.jac[k * ndof], &b.delta[k * ndof], m_data.scratch_r, m_data.scratch_v);
  }
  return b;
}

void MultiBodyContactSolver::convertFast(btPersistentManifold& m, const btContactSolverInfo& info) {
  btCollisionObject* a = const_cast<btCollisionObject*>(m.getBody0());
  btCollisionObject* b = const_cast<btCollisionObject*>(m.getBody1());
  const bool mb_is_A = linkCollider(a) != nullptr;
  const btMultiBodyLinkCollider* fc = linkCollider(mb_is_A ? a : b);
  const LinkBasis& basis = basisFor(fc->m_multiBody, fc->m_link);
  const int static_id = getOrInitSolverBody(*(mb_is_A ? b : a), info.m_timeStep);
  auto init = [&](btMultiBodySolverConstraint& c, btManifoldPoint& cp) {
    c.m_orgConstraint = nullptr;
    c.m_orgDofIndex = -1;
    c.m_multiBodyA = mb_is_A ? fc->m_multiBody : nullptr;
    c.m_multiBodyB = mb_is_A ? nullptr : fc->m_multiBody;
    c.m_linkA = mb_is_A ? fc->m_link : -1;
    c.m_linkB = mb_is_A ? -1 : fc->m_link;
    c.m_solverBodyIdA = mb_is_A ? -1 : static_id;
    c.m_solverBodyIdB = mb_is_A ? static_id : -1;
    c.m_originalContactPoint = &cp;
  };
  for (int j = 0; j < m.getNumContacts(); ++j) {
    btManifoldPoint& cp = m.getContactPoint(j);
    if (!(cp.getDistance() <= m.getContactProcessingThreshold())) {
      cp.m_appliedImpulse = 0;  // as Bullet: no stale warm start
      cp.m_prevRHS = 0;
      continue;
    }
    const int normal_index = m_multiBodyNormalContactConstraints.size();
    btMultiBodySolverConstraint& n = m_multiBodyNormalContactConstraints.expandNonInitializing();
    init(n, cp);
    setupRow(n, basis, mb_is_A, cp.m_normalWorldOnB, cp, info, false);
    n.m_frictionIndex = m_multiBodyFrictionContactConstraints.size();
    btPlaneSpace1(cp.m_normalWorldOnB, cp.m_lateralFrictionDir1, cp.m_lateralFrictionDir2);
    cp.m_lateralFrictionDir1.normalize();
    cp.m_lateralFrictionDir2.normalize();
    const int directions = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) ? 2 : 1;
    for (int d = 0; d < directions; ++d) {
      btVector3& dir = d == 0 ? cp.m_lateralFrictionDir1 : cp.m_lateralFrictionDir2;
      applyAnisotropicFriction(a, dir, btCollisionObject::CF_ANISOTROPIC_FRICTION);
      applyAnisotropicFriction(b, dir, btCollisionObject::CF_ANISOTROPIC_FRICTION);
      btMultiBodySolverConstraint& f = m_multiBodyFrictionContactConstraints.expandNonInitializing();
      init(f, cp);
      f.m_frictionIndex = normal_index;
      setupRow(f, basis, mb_is_A, dir, cp, info, true);
    }
  }
}

void MultiBodyContactSolver::setupRow(btMultiBodySolverConstraint& c, const LinkBasis& basis, bool mb_is_A,
                                      const btVector3& normal, btManifoldPoint& cp, const btContactSolverInfo& info,
                                      bool is_friction) {
  btMultiBody* mb = basis.mb;
  const int ndof = mb->getNumDofs() + 6;
  const btScalar dt = info.m_timeStep;

  // CFM and ERP as Bullet chooses them (per-contact overrides, stiffness/damping).
  btScalar cfm = is_friction ? info.m_frictionCFM : info.m_globalCfm;
  btScalar erp = is_friction ? info.m_frictionERP : info.m_erp2;
  if (!is_friction) {
    if (cp.m_contactPointFlags & (BT_CONTACT_FLAG_HAS_CONTACT_CFM | BT_CONTACT_FLAG_HAS_CONTACT_ERP)) {
      if (cp.m_contactPointFlags & BT_CONTACT_FLAG_HAS_CONTACT_CFM) cfm = cp.m_contactCFM;
      if (cp.m_contactPointFlags & BT_CONTACT_FLAG_HAS_CONTACT_ERP) erp = cp.m_contactERP;
    } else if (cp.m_contactPointFlags & BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING) {
      btScalar denom = dt * cp.m_combinedContactStiffness1 + cp.m_combinedContactDamping1;
      if (denom < SIMD_EPSILON) denom = SIMD_EPSILON;
      cfm = btScalar(1) / denom;
      erp = dt * cp.m_combinedContactStiffness1 / denom;
    }
  }
  cfm /= dt;

  // The multibody side's row: the direction is +normal on A, −normal on B.
  const btVector3 p = mb_is_A ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB();
  const btVector3 dir = mb_is_A ? normal : -normal;
  const btVector3 torque_axis = (p - basis.origin).cross(dir);
  btScalar w[6] = {dir.x(), dir.y(), dir.z(), torque_axis.x(), torque_axis.y(), torque_axis.z()};

  int& vel_index = mb_is_A ? c.m_deltaVelAindex : c.m_deltaVelBindex;
  int& jac_index = mb_is_A ? c.m_jacAindex : c.m_jacBindex;
  vel_index = mb->getCompanionId();
  if (vel_index < 0) {
    vel_index = m_data.m_deltaVelocities.size();
    mb->setCompanionId(vel_index);
    m_data.m_deltaVelocities.resize(m_data.m_deltaVelocities.size() + ndof);
  }
  jac_index = m_data.m_jacobians.size();
  m_data.m_jacobians.resize(m_data.m_jacobians.size() + ndof);
  m_data.m_deltaVelocitiesUnitImpulse.resize(m_data.m_deltaVelocitiesUnitImpulse.size() + ndof);
  btScalar* jac = &m_data.m_jacobians[jac_index];
  btScalar* delta = &m_data.m_deltaVelocitiesUnitImpulse[jac_index];
  btScalar denom = 0, rel_vel = 0;
  const btScalar* v = mb->getVelocityVector();
  for (int i = 0; i < ndof; ++i) {
    btScalar ji = 0, di = 0;
    for (int k = 0; k < 6; ++k) {
      ji += w[k] * basis.jac[k * ndof + i];
      di += w[k] * basis.delta[k * ndof + i];
    }
    jac[i] = ji;
    delta[i] = di;
    denom += ji * di;
    rel_vel += v[i] * ji;
  }

  // Static side: no response, only the lever arm Bullet keeps for its records.
  const btSolverBody& body = m_tmpSolverBodyPool[mb_is_A ? c.m_solverBodyIdB : c.m_solverBodyIdA];
  const btVector3 rel_static = (mb_is_A ? cp.getPositionWorldOnB() : cp.getPositionWorldOnA()) -
                               body.getWorldTransform().getOrigin();
  if (mb_is_A) {
    c.m_relpos1CrossNormal = torque_axis;
    c.m_contactNormal1 = normal;
    c.m_relpos2CrossNormal = -rel_static.cross(normal);
    c.m_contactNormal2 = -normal;
    c.m_angularComponentB = btVector3(0, 0, 0);
  } else {
    c.m_relpos1CrossNormal = rel_static.cross(normal);
    c.m_contactNormal1 = normal;
    c.m_angularComponentA = btVector3(0, 0, 0);
    c.m_relpos2CrossNormal = -(p - basis.origin).cross(normal);
    c.m_contactNormal2 = -normal;
  }

  const btScalar relaxation = info.m_sor;
  const btScalar d = denom + cfm;
  c.m_jacDiagABInv = d > SIMD_EPSILON ? relaxation / d : btScalar(0);

  c.m_friction = cp.m_combinedFriction;
  btScalar restitution = 0;
  const btScalar distance = is_friction ? btScalar(0) : cp.getDistance() + info.m_linearSlop;
  if (!is_friction) {
    restitution = restitutionCurve(rel_vel, cp.m_combinedRestitution, info.m_restitutionVelocityThreshold);
    if (restitution <= 0) restitution = 0;
  }
  btScalar positional_error = 0, velocity_error = restitution - rel_vel;
  if (!is_friction && distance > 0)
    velocity_error -= distance / dt;  // speculative: let the gap close within the step
  else
    positional_error = -distance * erp / dt;
  c.m_rhs = (positional_error + velocity_error) * c.m_jacDiagABInv;
  c.m_rhsPenetration = 0;
  c.m_lowerLimit = is_friction ? -c.m_friction : btScalar(0);
  c.m_upperLimit = is_friction ? c.m_friction : btScalar(1e10);
  c.m_cfm = cfm * c.m_jacDiagABInv;

  c.m_appliedImpulse = 0;
  c.m_appliedPushImpulse = 0;
  if (info.m_solverMode & SOLVER_USE_ARTICULATED_WARMSTARTING) {
    if (btFabs(cp.m_prevRHS) > 1e-5 && cp.m_prevRHS < 2 * c.m_rhs && c.m_rhs < 2 * cp.m_prevRHS) {
      c.m_appliedImpulse = is_friction ? 0 : cp.m_appliedImpulse / cp.m_prevRHS * c.m_rhs * info.m_articulatedWarmstartingFactor;
      if (c.m_appliedImpulse < 0) c.m_appliedImpulse = 0;
    }
    if (c.m_appliedImpulse != 0) {
      mb->applyDeltaVeeMultiDof2(delta, c.m_appliedImpulse);
      applyDeltaVee(delta, c.m_appliedImpulse, vel_index, ndof);
    }
  }
  ++fast_rows_;
}

}  // namespace fitbench::scenes
