#include "fitbench/scenes/graded_contact.h"

#include <BulletCollision/BroadphaseCollision/btCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <algorithm>
#include <cmath>
#include <Eigen/Geometry>
#include <utility>

#include "bullet_convert.h"

namespace fitbench::scenes {


namespace {
thread_local ContactStats g_stats;
constexpr int kLeafSize = 16;
}  // namespace

ContactStats& gradedContactStats() { return g_stats; }
void resetGradedContactStats() { g_stats = ContactStats{}; }

namespace {
// Concave samples can never be the deepest point against the mate's convex or
// flat features, which are sampled themselves: drop them.
std::vector<Vector3> convexSamples(const meshes::Part& part, const ContactSettings& settings) {
  std::vector<Vector3> out;
  for (const auto& s : part.surfaceSamples(settings.sample_spacing_around_m, settings.sample_spacing_along_m))
    if (!s.concave) out.push_back(s.p);
  return out;
}
}  // namespace

SampleTree contactSampleTree(const meshes::Part& part, const ContactSettings& settings) {
  return SampleTree(convexSamples(part, settings), kLeafSize);
}

GradedPartShape::GradedPartShape(std::shared_ptr<const meshes::Part> part, const Isometry3& X_CP,
                                 const ContactSettings& settings)
    : GradedPartShape(std::move(part), X_CP, settings, nullptr) {}

GradedPartShape::GradedPartShape(std::shared_ptr<const meshes::Part> part, const Isometry3& X_CP,
                                 const ContactSettings& settings, std::shared_ptr<const SampleTree> samples)
    : part_(std::move(part)), X_CP_(X_CP), settings_(settings),
      samples_(samples ? std::move(samples) : std::make_shared<const SampleTree>(contactSampleTree(*part_, settings))) {
  m_shapeType = CUSTOM_CONCAVE_SHAPE_TYPE;
}

GradedPartShape::~GradedPartShape() = default;

void GradedPartShape::getAabb(const btTransform& t, btVector3& aabbMin, btVector3& aabbMax) const {
  const Eigen::AlignedBox3d b = part_->bounds();
  const Isometry3 X = fromBt(t) * X_CP_;
  Eigen::AlignedBox3d w;
  for (int c = 0; c < 8; ++c) w.extend(X * b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
  const double m = settings_.threshold_m;
  aabbMin = toBt(Vector3(w.min() - Vector3::Constant(m)));
  aabbMax = toBt(Vector3(w.max() + Vector3::Constant(m)));
}

void GradedPartShape::calculateLocalInertia(btScalar mass, btVector3& inertia) const {
  // Only a fallback: bodies carrying graded parts get their inertia from the model.
  const Eigen::Vector3d e = part_->bounds().sizes();
  inertia = btVector3(mass / 12 * (e.y() * e.y() + e.z() * e.z()), mass / 12 * (e.x() * e.x() + e.z() * e.z()),
                      mass / 12 * (e.x() * e.x() + e.y() * e.y()));
}

namespace {

struct Candidate {
  Vector3 p_on_b_W, p_on_a_W, n_W;  // normal on B (from B towards A)
  double d;
  double d_eff;  // predicted gap after the next step (ranking only)
  int key;                         // (side << 30) | sample index, for warm starting
};

class GradedPairAlgorithm : public btCollisionAlgorithm {
 public:
  GradedPairAlgorithm(const btCollisionAlgorithmConstructionInfo& ci, const btCollisionObjectWrapper* w0,
                      const btCollisionObjectWrapper* w1)
      : btCollisionAlgorithm(ci), obj0_(w0->getCollisionObject()), obj1_(w1->getCollisionObject()) {}

  ~GradedPairAlgorithm() override {
    for (auto* m : manifolds_) m_dispatcher->releaseManifold(m);
  }

  void processCollision(const btCollisionObjectWrapper* w0, const btCollisionObjectWrapper* w1, const btDispatcherInfo&,
                        btManifoldResult* result) override {
    // Keep body 0 / body 1 in the order the manifolds were made with.
    const bool swapped = w0->getCollisionObject() != obj0_;
    const btCollisionObjectWrapper* a = swapped ? w1 : w0;
    const btCollisionObjectWrapper* b = swapped ? w0 : w1;
    const auto* shape_a = static_cast<const GradedPartShape*>(a->getCollisionShape());
    const auto* shape_b = static_cast<const GradedPartShape*>(b->getCollisionShape());
    const Isometry3 X_WA = fromBt(a->getWorldTransform()) * shape_a->X_CP();
    const Isometry3 X_WB = fromBt(b->getWorldTransform()) * shape_b->X_CP();
    const ContactSettings& s = shape_a->settings();

    // Speculative margin: at least the threshold, and 1.5 times how far any point
    // of one part moved relative to the other over the last step, so that a fast
    // approach is caught before it tunnels.
    const Isometry3 X_BA = X_WB.inverse() * X_WA;
    double threshold = s.threshold_m;
    const Isometry3 X_BA_prev = has_previous_pose_ ? previous_X_BA_ : X_BA;
    if (has_previous_pose_) {
      const Isometry3 delta = X_BA * previous_X_BA_.inverse();
      const double reach = X_BA.translation().norm() + shape_a->part().bounds().sizes().norm() +
                           shape_b->part().bounds().sizes().norm();
      const double motion = delta.translation().norm() + Eigen::AngleAxisd(delta.linear()).angle() * reach;
      threshold = std::max(threshold, 1.5 * motion);
    }
    previous_X_BA_ = X_BA;
    has_previous_pose_ = true;

    // Previous impulses by sample, for warm starting.
    previous_.clear();
    for (auto* m : manifolds_)
      for (int i = 0; i < m->getNumContacts(); ++i)
        previous_.emplace_back(m->getContactPoint(i).m_index1, m->getContactPoint(i).m_appliedImpulse);

    candidates_.clear();
    collect(*shape_a, X_WA, *shape_b, X_WB, X_BA_prev, 0, threshold);  // A's samples in B's distance
    collect(*shape_b, X_WB, *shape_a, X_WA, X_BA_prev.inverse(), 1, threshold);  // B's samples in A's distance
    g_stats.candidates += static_cast<long>(candidates_.size());
    reduce(s);
    g_stats.contacts += static_cast<long>(chosen_.size());

    // Fill manifolds, 4 points each.
    const std::size_t needed = (chosen_.size() + MANIFOLD_CACHE_SIZE - 1) / MANIFOLD_CACHE_SIZE;
    while (manifolds_.size() < needed) manifolds_.push_back(m_dispatcher->getNewManifold(obj0_, obj1_));
    for (auto* m : manifolds_) m->clearManifold();
    const btTransform T0 = obj0_->getWorldTransform(), T1 = obj1_->getWorldTransform();
    const btTransform T0inv = T0.inverse(), T1inv = T1.inverse();
    for (std::size_t i = 0; i < chosen_.size(); ++i) {
      const Candidate& c = candidates_[chosen_[i]];
      const btVector3 pa = toBt(c.p_on_a_W), pb = toBt(c.p_on_b_W);
      btManifoldPoint pt(T0inv * pa, T1inv * pb, toBt(c.n_W), c.d);
      pt.m_positionWorldOnA = pa;
      pt.m_positionWorldOnB = pb;
      pt.m_combinedFriction = s.friction;
      pt.m_combinedRestitution = s.restitution;
      pt.m_index0 = c.key >> 30;
      pt.m_index1 = c.key;
      for (const auto& [key, impulse] : previous_)  // at most max_contacts entries
        if (key == c.key) pt.m_appliedImpulse = impulse;
      btPersistentManifold* m = manifolds_[i / MANIFOLD_CACHE_SIZE];
      m->addManifoldPoint(pt);
    }
    (void)result;
  }

  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&,
                                 btManifoldResult*) override {
    return 1;
  }

  void getAllContactManifolds(btManifoldArray& array) override {
    for (auto* m : manifolds_) array.push_back(m);
  }

  struct CreateFunc : public btCollisionAlgorithmCreateFunc {
    btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                   const btCollisionObjectWrapper* w0,
                                                   const btCollisionObjectWrapper* w1) override {
      void* mem = ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(GradedPairAlgorithm));
      return new (mem) GradedPairAlgorithm(ci, w0, w1);
    }
  };

 private:
  // Samples of `from` (pose X_WF) evaluated in the exact distance of `to` (X_WT).
  // X_TF_prev is the previous step's relative pose: each candidate's closing
  // distance over the next step is predicted from it (constant relative velocity)
  // and ranks it by its effective gap d_eff = d − closing.
  void collect(const GradedPartShape& from, const Isometry3& X_WF, const GradedPartShape& to, const Isometry3& X_WT,
               const Isometry3& X_TF_prev, int side, double threshold) {
    const Isometry3 X_FT = X_WF.inverse() * X_WT;
    const Isometry3 X_TF = X_FT.inverse();
    // The mate's bounds (grown by the threshold) in this part's frame.
    const Eigen::AlignedBox3d mate = to.part().bounds();
    Eigen::AlignedBox3d box;
    for (int c = 0; c < 8; ++c) box.extend(X_FT * mate.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
    box.min().array() -= threshold;
    box.max().array() += threshold;
    const meshes::Part& mate_part = to.part();
    indices_.clear();
    from.samples().forEachIn(box, [](const Vector3&, double) { return true; }, [&](int i) { indices_.push_back(i); });
    g_stats.evaluated += static_cast<long>(indices_.size());
    const auto& samples = from.samples().samples();
    for (int i : indices_) {
      const Vector3 p_T = X_TF * samples[i];
      Vector3 n_T;
      const double d = mate_part.signedDistance(p_T, &n_T);
      if (d >= threshold) continue;
      const double closing = -(p_T - X_TF_prev * samples[i]).dot(n_T);
      const Vector3 p_W = X_WF * samples[i];
      const Vector3 n_W = X_WT.linear() * n_T;  // outward normal of `to`
      Candidate c;
      if (side == 0) {  // `to` is B: normal on B, point on B is the closest surface point
        c.n_W = n_W;
        c.p_on_a_W = p_W;
        c.p_on_b_W = p_W - d * n_W;
      } else {  // `to` is A: normal on B is minus A's normal; the sample lies on B
        c.n_W = -n_W;
        c.p_on_b_W = p_W;
        c.p_on_a_W = p_W - d * n_W;
      }
      c.d = d;
      c.d_eff = d - std::max(0.0, closing);
      c.key = (side << 30) | i;
      candidates_.push_back(c);
    }
  }

  // Deepest candidate per (cell, normal octant), then farthest-point sampling.
  void reduce(const ContactSettings& s) {
    chosen_.clear();
    if (candidates_.empty()) return;
    // Open-addressing table of cells (key -> representative), sized to a power of
    // two at least twice the candidate count; reset by clearing used slots only.
    std::size_t size = 64;
    while (size < 2 * candidates_.size()) size *= 2;
    if (slots_.size() < size) slots_.assign(size, Slot{});
    const std::size_t mask = size - 1;
    const double inv = 1.0 / s.reduction_cell_m;
    reps_.clear();
    used_.clear();
    for (std::size_t i = 0; i < candidates_.size(); ++i) {
      const Candidate& c = candidates_[i];
      const long long cx = static_cast<long long>(std::floor(c.p_on_b_W.x() * inv));
      const long long cy = static_cast<long long>(std::floor(c.p_on_b_W.y() * inv));
      const long long cz = static_cast<long long>(std::floor(c.p_on_b_W.z() * inv));
      const int oct = (c.n_W.x() > 0) | ((c.n_W.y() > 0) << 1) | ((c.n_W.z() > 0) << 2);
      const unsigned long long key =
          static_cast<unsigned long long>(((cx * 73856093LL) ^ (cy * 19349663LL) ^ (cz * 83492791LL)) * 8 + oct);
      std::size_t h = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> 20) & mask;
      while (slots_[h].rep >= 0 && slots_[h].key != key) h = (h + 1) & mask;
      if (slots_[h].rep < 0) {
        slots_[h] = {key, static_cast<int>(reps_.size())};
        used_.push_back(h);
        reps_.push_back(static_cast<int>(i));
      } else if (c.d_eff < candidates_[reps_[slots_[h].rep]].d_eff) {
        reps_[slots_[h].rep] = static_cast<int>(i);
      }
    }
    for (std::size_t h : used_) slots_[h].rep = -1;
    if (static_cast<int>(reps_.size()) <= s.max_contacts) {
      chosen_ = reps_;
      return;
    }
    // Start from the deepest (by effective gap), then repeatedly the point with the
    // best spread-versus-gap score.
    int first = reps_[0];
    for (int i : reps_)
      if (candidates_[i].d_eff < candidates_[first].d_eff) first = i;
    chosen_.push_back(first);
    min_dist_.assign(reps_.size(), 1e300);
    while (static_cast<int>(chosen_.size()) < s.max_contacts) {
      const Vector3& last = candidates_[chosen_.back()].p_on_b_W;
      int best = -1;
      double best_score = -1;
      for (std::size_t k = 0; k < reps_.size(); ++k) {
        const double dist = (candidates_[reps_[k]].p_on_b_W - last).norm();
        min_dist_[k] = std::min(min_dist_[k], dist);
        const double score = min_dist_[k] - s.depth_weight * candidates_[reps_[k]].d_eff;
        if (min_dist_[k] > 0 && score > best_score) {
          best_score = score;
          best = static_cast<int>(k);
        }
      }
      if (best < 0) break;
      chosen_.push_back(reps_[best]);
      min_dist_[best] = 0;
    }
  }

  const btCollisionObject* obj0_;
  const btCollisionObject* obj1_;
  Isometry3 previous_X_BA_ = Isometry3::Identity();
  bool has_previous_pose_ = false;
  std::vector<btPersistentManifold*> manifolds_;
  std::vector<Candidate> candidates_;
  std::vector<int> indices_, reps_, chosen_;
  std::vector<double> min_dist_;
  struct Slot {
    unsigned long long key = 0;
    int rep = -1;  // index into reps_, -1: empty
  };
  std::vector<Slot> slots_;
  std::vector<std::size_t> used_;
  std::vector<std::pair<int, double>> previous_;  // (sample key, normal impulse) of the last step
};

}  // namespace

std::unique_ptr<btCollisionAlgorithmCreateFunc> registerGradedContact(btCollisionDispatcher& dispatcher) {
  auto f = std::make_unique<GradedPairAlgorithm::CreateFunc>();
  dispatcher.registerCollisionCreateFunc(CUSTOM_CONCAVE_SHAPE_TYPE, CUSTOM_CONCAVE_SHAPE_TYPE, f.get());
  return f;
}

}  // namespace fitbench::scenes
