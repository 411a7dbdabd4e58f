// Contact generation for tolerance-graded part pairs inside Bullet.
//
// Bullet's stock shapes cannot hold an H7/h6 fit (docs/why-graded-contact.md:
// 18-38 µm of wall penetration against an 8.5 µm clearance), so graded parts
// get a collision shape of their own (GradedPartShape, Bullet's reserved
// CUSTOM_CONCAVE_SHAPE_TYPE) and a collision algorithm registered with the
// dispatcher for that shape pair. Bullet's constraint solver and multibody are
// kept. Each step, for a pair (A, B):
//
//   1. surface samples of A (points with normals on rims, edges and faces) that lie
//      inside B's bounds are evaluated in B's exact signed distance, and vice versa
//      (a bounding-volume tree over each part's samples culls the rest, and the
//      groups whose distance bound is beyond the threshold: sample_tree.h);
//   2. every sample closer than `threshold_m` is a candidate contact at the exact
//      closest point with B's exact normal; a positive distance makes it
//      speculative, so fast approaches do not tunnel;
//   3. candidates are reduced to at most `max_contacts` well-spread points: the
//      deepest per spatial cell and normal direction, then farthest-point sampling
//      from the deepest;
//   4. the points go into as many persistent manifolds as needed (4 points each),
//      refilled every step, with the previous step's normal impulse of the same
//      sample as warm start.
//
// It serves any pair of meshes::Part (round and square pegs now), not one cylinder.
#pragma once

#include <memory>
#include <vector>

#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionShapes/btCollisionShape.h>

#include "fitbench/common/types.h"
#include "fitbench/meshes/part.h"
#include "fitbench/scenes/sample_tree.h"

namespace fitbench::scenes {

struct ContactSettings {
  double sample_spacing_around_m = 2.0e-3;  // around rims and across faces
  double sample_spacing_along_m = 5.0e-3;   // along bands between rims (e.g. the peg's side)
  double threshold_m = 50e-6;               // processing threshold (speculative beyond 0)
  int max_contacts = 24;
  double reduction_cell_m = 2.0e-3;
  // Farthest-point selection score: spread minus depth_weight × distance, so a
  // contact 10 µm nearer counts like one 1 mm farther from those chosen.
  double depth_weight = 100.0;
  double friction = 0.57;     // steel on steel, dry (kinetic), docs/contact.md
  double restitution = 0.0;
};

// The contact samples of a part at the settings' spacings (the convex ones: a
// concave sample is never the deepest point against its mate), in a tree.
SampleTree contactSampleTree(const meshes::Part& part, const ContactSettings& settings);

// A graded part as a Bullet collision shape. X_CP is the pose of the part frame P
// in the collision object's frame C (for a multibody link, its centre-of-mass frame).
class GradedPartShape : public btCollisionShape {
 public:
  GradedPartShape(std::shared_ptr<const meshes::Part> part, const Isometry3& X_CP,
                  const ContactSettings& settings);
  // With the part's contact samples already built (contactSampleTree of the same
  // part and settings; null: built here): scenes share them between episodes.
  GradedPartShape(std::shared_ptr<const meshes::Part> part, const Isometry3& X_CP, const ContactSettings& settings,
                  std::shared_ptr<const SampleTree> samples);
  ~GradedPartShape() override;

  const meshes::Part& part() const { return *part_; }
  const Isometry3& X_CP() const { return X_CP_; }
  const ContactSettings& settings() const { return settings_; }

  // The contact samples in the part frame, in a tree for queries.
  const SampleTree& samples() const { return *samples_; }

  void getAabb(const btTransform& t, btVector3& aabbMin, btVector3& aabbMax) const override;
  void setLocalScaling(const btVector3& s) override { scaling_ = s; }
  const btVector3& getLocalScaling() const override { return scaling_; }
  void calculateLocalInertia(btScalar mass, btVector3& inertia) const override;
  const char* getName() const override { return "GradedPartShape"; }
  void setMargin(btScalar m) override { margin_ = m; }
  btScalar getMargin() const override { return margin_; }

 private:
  std::shared_ptr<const meshes::Part> part_;
  Isometry3 X_CP_;
  ContactSettings settings_;
  std::shared_ptr<const SampleTree> samples_;
  btVector3 scaling_{1, 1, 1};
  btScalar margin_ = 0;
};

// Statistics of the last processCollision of every graded pair (for reports).
struct ContactStats {
  long candidates = 0;   // samples closer than the threshold
  long contacts = 0;     // after reduction
  long evaluated = 0;    // signed-distance evaluations of samples
};
ContactStats& gradedContactStats();  // accumulated since the last reset
void resetGradedContactStats();

// Registers the graded-pair algorithm with the dispatcher (once per dispatcher).
// The returned object must outlive the dispatcher's use of it.
std::unique_ptr<btCollisionAlgorithmCreateFunc> registerGradedContact(btCollisionDispatcher& dispatcher);

}  // namespace fitbench::scenes
