// The compliant elements' rows (soft_constraint.h) solved as one block in each
// solver iteration, and the contact rows coupled to it (private header).
//
// Row by row, Gauss–Seidel carries a chain's mobility across one spring per sweep:
// with a stiff element between light bodies (the F/T sensor at 1e7 N/m between
// the flange and a 0.35 kg tool is effectively rigid at a 1 ms step) it needs
// ~90 iterations where the rigid arm needs a few (measured, docs/compliance.md).
// Here every soft row of the step is taken out of Bullet's row loop and, in each
// iteration, the block is solved exactly against the velocity changes the other
// rows (friction, limits, contacts) have made so far:
//   (A + C) Δλ = b − C λ − J Δv,   A = J M⁻¹ Jᵀ (the rows' Delassus matrix),
// C their compliances, b their targets; A + C is factorised once per step.
//
// A contact on a light body the block holds (the peg in the grasp) would still
// converge slowly: its row sees the peg's mass alone, the block then hands the
// impulse on to the tool and the arm, and the two trade it back and forth (~0.96
// per sweep, measured). So each contact row on a multibody the block touches is
// solved on the block's Schur complement: with y = A_sc (the block's rows'
// velocity per unit contact impulse) and z = (A + C)⁻¹ y, the row's effective
// diagonal is A_cc − yᵀz, and a contact impulse Δλ_c comes with the block's
// response −z Δλ_c, which keeps the block's rows satisfied. Each such update is
// then exact for the contact and the springs together. The fixed point is the
// same as row by row: only the convergence changes.
//
// All of it is linear in the contact's unit response u on its multibody: y = P u
// (P: the block's Jacobians on that multibody), z = Q u with Q = (A + C)⁻¹ P,
// yᵀz = uᵀ Pᵀ Q u, and the block's velocity response is −W u with W = R Q (R:
// the block's unit responses). Q and W are formed once per step and multibody;
// a row's own multibody takes its share at once, the others' (and the block's
// impulses) are applied from the sum of u Δλ_c when a row on another multibody
// comes, and at the end of each sweep.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodySolverConstraint.h>

#include <vector>

namespace fitbench::scenes {

class SoftBlock {
 public:
  // A contact row's constants on the Schur complement (Bullet's conventions:
  // Δλ = rhs − cfm λ − inv · J Δv).
  static constexpr int kBothSides = 2;
  struct Coupling {
    double inv = 0, rhs = 0, cfm = 0;
    int body = 0, side = 0;  // the coupled multibody (couple()'s) and the row's side on it (or kBothSides)
    int plain = 0;           // offset of the row's unit response on that multibody
    int unit = 0;            // the same with the block's share
  };

  // Moves the soft rows out of `rows` (Bullet's non-contact rows of this step) and
  // factorises the block. Call once every row of the step is set up (the
  // solver's arrays must not grow after it).
  void take(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data);
  // Couples Bullet's other rows (joint friction, limits) and the contact rows
  // (normals, friction pairs) to the block, each when first asked for (most
  // candidate contacts of a step never carry an impulse).
  void couple(const btMultiBodyConstraintArray& others, const btMultiBodyConstraintArray& normals,
              const btMultiBodyConstraintArray& frictions, const btMultiBodyJacobianData& data, double sor);
  bool empty() const { return n_ == 0; }
  // One exact block update; returns the largest squared velocity change (Bullet's
  // residual measure).
  double iterate(btMultiBodyJacobianData& data);
  // The coupling of normal (friction) row i, or null when its bodies carry no soft row.
  const Coupling* other(int i) { return at(other_of_, *others_, i); }
  const Coupling* normal(int i) { return at(normal_of_, *normals_, i); }
  const Coupling* friction(int i) { return at(friction_of_, *frictions_, i); }
  // A coupled row's velocity response on its multibody: plain, and with the block's share.
  const double* plain(const Coupling& k) const { return &units_[k.plain]; }
  const double* unit(const Coupling& k) const { return &units_[k.unit]; }
  // Records a contact impulse change dl on a coupled row whose plain unit
  // response is `u`; the block's share on the other multibodies follows in
  // flush(), the multibody's own velocity change in finish().
  void follow(const Coupling& k, double dl, btMultiBodyJacobianData& data);
  // Applies the recorded contact impulses' share to the block and the other multibodies.
  void flush(btMultiBodyJacobianData& data);
  // Applies the block's impulses to the bodies and stores them in their
  // constraints (as Bullet's write-back does).
  void finish();

 private:
  static constexpr int kMaxRows = 32;
  struct Entry {
    int q;
    double value;
  };
  struct Side {
    btMultiBody* mb = nullptr;
    int vel = 0;                     // the multibody's slot in the solver's velocity changes
    const btScalar* unit = nullptr;  // the row's response to a unit impulse (all entries)
    std::vector<Entry> jac, del;     // non-zeros of the Jacobian and of the response
  };
  struct Row {
    double compliance = 0, target = 0, impulse = 0, start = 0;
    Side side[2];
    btMultiBodySolverConstraint taken;  // for the write-back
  };
  static constexpr int kUnknown = -2;
  const Coupling* at(std::vector<int>& map, const btMultiBodyConstraintArray& rows, int i) {
    if (i >= static_cast<int>(map.size())) return nullptr;
    if (map[i] == kUnknown) map[i] = coupleRow(rows[i], *data_, sor_);
    return map[i] >= 0 ? &couplings_[map[i]] : nullptr;
  }
  struct Body {  // a multibody the block and some contact rows share
    btMultiBody* mb = nullptr;
    int vel = 0, n = 0;
    std::vector<double> Q, G, W;  // n_rows × n, n × n, velocities × n (row-major)
    std::vector<int> moved;       // rows of W outside the multibody's own that are not all zero
    std::vector<double> pending;  // Σ u Δλ_c not yet flushed
    std::vector<double> total;    // Σ u Δλ_c over the step: the contacts' own velocity change, applied in finish()
    bool dirty = false;
  };
  int bodyFor(btMultiBody* mb, int vel);  // its index in bodies_, or -1 if the block does not touch it
  int coupleRow(const btMultiBodySolverConstraint& c, const btMultiBodyJacobianData& data, double sor);
  void flushBody(Body& b, btMultiBodyJacobianData& data);
  void solve(double* x) const;  // x ← (A + C)⁻¹ x

  int n_ = 0;
  std::vector<Row> rows_;  // the first n_ are this step's
  struct Group {  // the rows' sides on one multibody
    btMultiBody* mb = nullptr;
    struct Member {
      int row;
      const Side* side;
    };
    std::vector<Member> sides;
  };
  std::vector<Group> groups_;
  int n_groups_ = 0;
  double A_[kMaxRows][kMaxRows] = {}, L_[kMaxRows][kMaxRows] = {}, D_[kMaxRows] = {};
  std::vector<Coupling> couplings_;
  std::vector<int> other_of_, normal_of_, friction_of_;
  const btMultiBodyConstraintArray *others_ = nullptr, *normals_ = nullptr, *frictions_ = nullptr;
  const btMultiBodyJacobianData* data_ = nullptr;
  double sor_ = 1;
  std::vector<Body> bodies_;
  int n_bodies_ = 0, pending_ = -1;  // this step's bodies; the one with recorded impulses
  std::vector<const btMultiBody*> untouched_;  // multibodies of this step's rows the block does not touch
  std::vector<double> P_;                      // bodyFor's scratch
  std::vector<double> units_;
  int velocities_ = 0;  // size of the solver's velocity-change vector
};

}  // namespace fitbench::scenes
