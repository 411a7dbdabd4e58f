#include "soft_block.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>

#include <cmath>
#include <stdexcept>

#include "soft_constraint.h"

namespace fitbench::scenes {

namespace {

int dofs(const btMultiBody* mb) { return mb->getNumDofs() + 6; }

}  // namespace

void SoftBlock::take(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data) {
  n_ = 0;
  n_bodies_ = 0;
  untouched_.clear();
  pending_ = -1;
  units_.clear();
  couplings_.clear();
  other_of_.clear();
  normal_of_.clear();
  friction_of_.clear();
  velocities_ = data.m_deltaVelocities.size();
  int kept = 0;
  for (int i = 0; i < rows.size(); ++i) {
    btMultiBodySolverConstraint& c = rows[i];
    if (!(c.m_orgConstraint && dynamic_cast<SoftConstraint*>(c.m_orgConstraint))) {
      if (kept != i) rows[kept] = c;
      ++kept;
      continue;
    }
    if (n_ == kMaxRows) throw std::logic_error("soft block: more rows than supported");
    if (n_ == static_cast<int>(rows_.size())) rows_.emplace_back();
    Row& r = rows_[n_++];
    // The row's own terms, as SoftConstraint set them up: cfm = c'·jd, rhs = b·jd.
    r.compliance = c.m_cfm / c.m_jacDiagABInv;
    r.target = c.m_rhs / c.m_jacDiagABInv;
    r.impulse = r.start = c.m_appliedImpulse;  // a warm start the solver applied
    r.taken = c;  // before the compaction overwrites it
    for (int side = 0; side < 2; ++side) {
      btMultiBody* mb = side == 0 ? c.m_multiBodyA : c.m_multiBodyB;
      Side& s = r.side[side];
      s.mb = mb;
      s.jac.clear();
      s.del.clear();
      if (!mb) continue;
      const int n = dofs(mb);
      const int j = side == 0 ? c.m_jacAindex : c.m_jacBindex;
      s.vel = side == 0 ? c.m_deltaVelAindex : c.m_deltaVelBindex;
      for (int q = 0; q < n; ++q) {  // the non-zeros only: a joint row has one per side
        if (data.m_jacobians[j + q] != 0) s.jac.push_back({q, data.m_jacobians[j + q]});
        if (data.m_deltaVelocitiesUnitImpulse[j + q] != 0) s.del.push_back({q, data.m_deltaVelocitiesUnitImpulse[j + q]});
      }
      s.unit = &data.m_deltaVelocitiesUnitImpulse[j];
    }
  }
  rows.resize(kept);  // the soft rows leave Bullet's loop
  if (n_ == 0) return;
  // A = J M⁻¹ Jᵀ over the multibodies two rows share, plus the compliances; then
  // A = L D Lᵀ. Rows are grouped by multibody so that only pairs that share one meet.
  for (int r = 0; r < n_; ++r)
    for (int c = 0; c <= r; ++c) A_[r][c] = 0;
  n_groups_ = 0;
  for (int r = 0; r < n_; ++r)
    for (int side = 0; side < 2; ++side) {
      btMultiBody* mb = rows_[r].side[side].mb;
      if (!mb) continue;
      int g = 0;
      while (g < n_groups_ && groups_[g].mb != mb) ++g;
      if (g == n_groups_) {
        if (n_groups_ == static_cast<int>(groups_.size())) groups_.emplace_back();
        groups_[n_groups_].mb = mb;
        groups_[n_groups_++].sides.clear();
      }
      groups_[g].sides.push_back({r, &rows_[r].side[side]});
    }
  for (int g = 0; g < n_groups_; ++g) {
    const auto& list = groups_[g].sides;
    for (std::size_t i = 0; i < list.size(); ++i)
      for (std::size_t j = 0; j <= i; ++j) {  // rows in increasing order: list[j].row <= list[i].row
        double a = 0;
        for (const Entry& e : list[i].side->jac) a += e.value * list[j].side->unit[e.q];
        // A row with both sides on this multibody meets itself twice (J_A M⁻¹ J_Bᵀ = J_B M⁻¹ J_Aᵀ).
        if (i != j && list[i].row == list[j].row) a *= 2;
        A_[list[i].row][list[j].row] += a;
      }
  }
  for (int r = 0; r < n_; ++r) A_[r][r] += rows_[r].compliance;
  for (int j = 0; j < n_; ++j) {
    double d = A_[j][j];
    for (int k = 0; k < j; ++k) d -= L_[j][k] * L_[j][k] * D_[k];
    D_[j] = d;
    for (int i = j + 1; i < n_; ++i) {
      double l = A_[i][j];
      for (int k = 0; k < j; ++k) l -= L_[i][k] * L_[j][k] * D_[k];
      L_[i][j] = l / d;
    }
  }
}

void SoftBlock::solve(double* x) const {
  for (int i = 0; i < n_; ++i)  // L y = x
    for (int k = 0; k < i; ++k) x[i] -= L_[i][k] * x[k];
  for (int i = 0; i < n_; ++i) x[i] /= D_[i];
  for (int i = n_ - 1; i >= 0; --i)  // Lᵀ x = y / D
    for (int k = i + 1; k < n_; ++k) x[i] -= L_[k][i] * x[k];
}

void SoftBlock::couple(const btMultiBodyConstraintArray& others, const btMultiBodyConstraintArray& normals,
                       const btMultiBodyConstraintArray& frictions, const btMultiBodyJacobianData& data, double sor) {
  if (n_ == 0) return;
  others_ = &others;
  normals_ = &normals;
  frictions_ = &frictions;
  other_of_.assign(others.size(), kUnknown);
  data_ = &data;
  sor_ = sor;
  normal_of_.assign(normals.size(), kUnknown);
  friction_of_.assign(frictions.size(), kUnknown);
  // At most one coupling per row: with the room reserved, coupling a row later
  // (lazily, during the iterations) never moves the couplings handed out before,
  // whose pointers the solver holds (a friction pair's two rows; found by ASan).
  couplings_.reserve(static_cast<std::size_t>(others.size() + normals.size() + frictions.size()));
}

int SoftBlock::bodyFor(btMultiBody* mb, int vel) {
  for (int i = 0; i < n_bodies_; ++i)
    if (bodies_[i].mb == mb) return i;
  for (const btMultiBody* u : untouched_)
    if (u == mb) return -1;
  // P: the block's Jacobians on mb; is any non-zero?
  const int n = dofs(mb);
  std::vector<double>& P = P_;
  P.assign(static_cast<std::size_t>(n_) * n, 0.0);
  bool any = false;
  for (int r = 0; r < n_; ++r)
    for (const Side& s : rows_[r].side)
      if (s.mb == mb)
        for (const Entry& e : s.jac) {
          P[r * n + e.q] += e.value;
          any = true;
        }
  if (!any) {
    untouched_.push_back(mb);
    return -1;
  }
  if (n_bodies_ == static_cast<int>(bodies_.size())) bodies_.emplace_back();
  Body& b = bodies_[n_bodies_];
  b.mb = mb;
  b.vel = vel;
  b.n = n;
  b.dirty = false;
  b.pending.assign(n, 0.0);
  b.total.assign(n, 0.0);
  // Q = (A + C)⁻¹ P, column by column.
  b.Q.assign(static_cast<std::size_t>(n_) * n, 0.0);
  double x[kMaxRows];
  for (int j = 0; j < n; ++j) {
    for (int r = 0; r < n_; ++r) x[r] = P[r * n + j];
    solve(x);
    for (int r = 0; r < n_; ++r) b.Q[r * n + j] = x[r];
  }
  // G = Pᵀ Q; W = R Q over every velocity the block moves.
  b.G.assign(static_cast<std::size_t>(n) * n, 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double g = 0;
      for (int r = 0; r < n_; ++r) g += P[r * n + i] * b.Q[r * n + j];
      b.G[i * n + j] = g;
    }
  b.W.assign(static_cast<std::size_t>(velocities_) * n, 0.0);
  for (int r = 0; r < n_; ++r)
    for (const Side& s : rows_[r].side)
      for (const Entry& e : s.del)
        for (int j = 0; j < n; ++j) b.W[(s.vel + e.q) * n + j] += e.value * b.Q[r * n + j];
  // The other multibodies' velocities the block moves: flushBody skips the rest,
  // whose −W u is +0 and leaves them as they are (the same bits).
  b.moved.clear();
  for (int q = 0; q < velocities_; ++q) {
    if (q >= b.vel && q < b.vel + n) continue;
    for (int j = 0; j < n; ++j)
      if (b.W[q * n + j] != 0) {
        b.moved.push_back(q);
        break;
      }
  }
  return n_bodies_++;
}

int SoftBlock::coupleRow(const btMultiBodySolverConstraint& c, const btMultiBodyJacobianData& data, double sor) {
  if (!(c.m_jacDiagABInv > 0)) return -1;
  // One coupled multibody: on one side (the other static, a rigid body or a
  // multibody the block does not touch), or on both (a joint motor or limit:
  // both sides are its multibody, one slot; the unit responses add).
  int side = -1, body = -1;
  for (int s = 0; s < 2; ++s) {
    btMultiBody* mb = s == 0 ? c.m_multiBodyA : c.m_multiBodyB;
    if (!mb) continue;
    const int b = bodyFor(mb, s == 0 ? c.m_deltaVelAindex : c.m_deltaVelBindex);
    if (b < 0) continue;
    if (body >= 0) {
      if (b != body || c.m_deltaVelAindex != c.m_deltaVelBindex) return -1;  // two coupled bodies: Bullet's row
      side = kBothSides;
      continue;
    }
    side = s;
    body = b;
  }
  if (body < 0) return -1;
  const Body& b = bodies_[body];
  const btScalar* uA = &data.m_deltaVelocitiesUnitImpulse[c.m_jacAindex];
  const btScalar* uB = &data.m_deltaVelocitiesUnitImpulse[c.m_jacBindex];
  const int plain = static_cast<int>(units_.size());  // the row's plain unit response on the body
  for (int i = 0; i < b.n; ++i)
    units_.push_back(side == kBothSides ? uA[i] + uB[i] : side == 0 ? uA[i] : uB[i]);
  const double* u = &units_[plain];
  const int n = b.n;
  double yz = 0;
  for (int i = 0; i < n; ++i) {
    if (u[i] == 0) continue;
    double g = 0;
    for (int j = 0; j < n; ++j) g += b.G[i * n + j] * u[j];
    yz += u[i] * g;
  }
  const double d = sor / c.m_jacDiagABInv;  // A_cc + cfm (times the relaxation's inverse)
  const double d_eff = d - yz;
  if (!(d_eff > 1e-9 * d)) {  // numerically rigid: leave the row as it is
    units_.resize(plain);
    return -1;
  }
  Coupling k;
  k.inv = sor / d_eff;
  k.rhs = c.m_rhs / c.m_jacDiagABInv * k.inv;
  k.cfm = c.m_cfm / c.m_jacDiagABInv * k.inv;
  k.body = body;
  k.side = side;
  k.plain = plain;
  k.unit = static_cast<int>(units_.size());
  for (int i = 0; i < n; ++i) {  // u − W_own u: the row's own multibody with the block's share
    double w = 0;
    const double* Wi = &b.W[(b.vel + i) * n];
    for (int j = 0; j < n; ++j) w += Wi[j] * units_[plain + j];
    units_.push_back(units_[plain + i] - w);
  }
  couplings_.push_back(k);
  return static_cast<int>(couplings_.size()) - 1;
}

void SoftBlock::follow(const Coupling& k, double dl, btMultiBodyJacobianData& data) {
  if (pending_ != k.body) flush(data);
  Body& b = bodies_[k.body];
  const double* u = &units_[k.plain];
  for (int i = 0; i < b.n; ++i) {
    b.pending[i] += u[i] * dl;
    b.total[i] += u[i] * dl;
  }
  b.dirty = true;
  pending_ = k.body;
}

void SoftBlock::flush(btMultiBodyJacobianData& data) {
  if (pending_ < 0) return;
  flushBody(bodies_[pending_], data);
  pending_ = -1;
}

void SoftBlock::flushBody(Body& b, btMultiBodyJacobianData& data) {
  if (!b.dirty) return;
  const int n = b.n;
  const double* u = b.pending.data();
  for (int r = 0; r < n_; ++r) {  // the block's impulses: −Q u
    double z = 0;
    for (int j = 0; j < n; ++j) z += b.Q[r * n + j] * u[j];
    rows_[r].impulse -= z;
  }
  btScalar* dv = &data.m_deltaVelocities[0];
  for (const int q : b.moved) {  // the other multibodies: −W u (the own one has had it)
    const double* Wq = &b.W[q * n];
    double w = 0;
    for (int j = 0; j < n; ++j) w += Wq[j] * u[j];
    dv[q] -= w;
  }
  for (int j = 0; j < n; ++j) b.pending[j] = 0;
  b.dirty = false;
}

double SoftBlock::iterate(btMultiBodyJacobianData& d) {
  double x[kMaxRows];
  for (int r = 0; r < n_; ++r) {
    double jdv = 0;
    for (const Side& s : rows_[r].side)
      for (const Entry& e : s.jac) jdv += e.value * d.m_deltaVelocities[s.vel + e.q];
    x[r] = rows_[r].target - rows_[r].compliance * rows_[r].impulse - jdv;
  }
  solve(x);
  double residual = 0;
  for (int r = 0; r < n_; ++r) {
    Row& row = rows_[r];
    const double dl = x[r];
    row.impulse += dl;
    for (Side& s : row.side)
      for (const Entry& e : s.del) d.m_deltaVelocities[s.vel + e.q] += e.value * dl;
    const double dv = dl * A_[r][r];
    residual = std::max(residual, dv * dv);
  }
  return residual;
}

void SoftBlock::finish() {
  for (int i = 0; i < n_bodies_; ++i) bodies_[i].mb->applyDeltaVeeMultiDof2(bodies_[i].total.data(), 1.0);
  for (int r = 0; r < n_; ++r) {
    Row& row = rows_[r];
    // Bullet 3.24 moves the bodies by every row's impulse (DIRECTLY_UPDATE_VELOCITY_
    // DURING_SOLVER_ITERATIONS); nothing reads those velocities during the
    // iterations, so the block's impulses are applied once, here.
    for (Side& s : row.side)
      if (s.mb) s.mb->applyDeltaVeeMultiDof2(s.unit, row.impulse - row.start);
    btMultiBodySolverConstraint& c = row.taken;
    c.m_orgConstraint->internalSetAppliedImpulse(c.m_orgDofIndex, row.impulse);
    if (c.m_multiBodyA) c.m_multiBodyA->setCompanionId(-1);
    if (c.m_multiBodyB) c.m_multiBodyB->setCompanionId(-1);
  }
  n_ = 0;
  n_bodies_ = 0;
}

}  // namespace fitbench::scenes
