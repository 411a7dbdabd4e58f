// Tolerance-graded parts with exact geometry for contact and a mesh for display,
// export and FCL.
//
// Part frames: a peg's frame P has its origin at the centre of the tip face and z
// along the peg towards its top (material in 0 <= z <= length). A block's frame H
// has its origin at the centre of the hole's entry on the top face and z out of
// the block (material below z = 0, hole down to z = -depth). A peg is fully
// inserted when its tip reaches z_H = -depth.
//
// Exact geometry: signedDistance() is negative inside material and its gradient
// is the outward normal. It is exact for round parts everywhere and for square
// parts wherever one face is closest; above a hole's entry, where the block has no
// material, it is a lower bound of the distance to the rim (never reports a
// contact that is not there). One exception, measured (tests/meshes/
// distance_bounds_test.cpp): above the top face just outside the chamfer's outer
// rim, within 45° of it, the block reports the distance to the rim, up to √2
// times the distance to the face, and jumps on that 45° line. surfaceSamples() gives points with outward normals
// on every face, rim and edge at a stated spacing.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "fitbench/common/random.h"
#include "fitbench/meshes/iso286.h"
#include "fitbench/meshes/mesh.h"

#include <Eigen/Geometry>

namespace fitbench::meshes {

struct SurfacePoint {
  Vector3 p;  // [m] in the part frame
  Vector3 n;  // outward unit normal
  // On a concave face or edge (e.g. a bore's wall seen from its material): such a
  // point is never the deepest point of a contact with a convex or flat feature
  // of the mate, so contact generation may skip it.
  bool concave = false;
};

class Part {
 public:
  virtual ~Part() = default;
  virtual std::string kind() const = 0;
  virtual double signedDistance(const Vector3& p, Vector3* gradient = nullptr) const = 0;
  // A lower bound of signedDistance() over the ball of `radius_m` around `centre`
  // (-inf: none). The default is sd(centre) - radius, which holds where the
  // distance is 1-Lipschitz (min and max of distances to faces, profiles revolved
  // or placed on the sides); parts where it is not (threads, hole blocks)
  // override it.
  virtual double distanceLowerBound(const Vector3& centre, double radius_m) const {
    return signedDistance(centre) - radius_m;
  }
  // False only if signedDistance() >= 0 everywhere in the ball of `radius_m`
  // around `centre` (0: the point): a cheap test that lets a search for points
  // inside the part skip most distances. The default asks distanceLowerBound();
  // parts override it with a superset of their material, grown by 1 nm so that it
  // stays one through rounding.
  virtual bool mayBeInside(const Vector3& centre, double radius_m = 0) const {
    return distanceLowerBound(centre, radius_m) < 0;
  }
  virtual TriangleMesh mesh() const = 0;
  // Points on the surface, at most `spacing_m` apart along every rim and face.
  std::vector<SurfacePoint> surfaceSamples(double spacing_m) const { return surfaceSamples(spacing_m, spacing_m); }
  // The same with one spacing around rims (and across caps) and another along the
  // bands between rims (e.g. the peg's side): every rim is always sampled.
  virtual std::vector<SurfacePoint> surfaceSamples(double around_m, double along_m) const = 0;
  // Largest distance between the mesh and the exact surface.
  virtual double tessellationError_m() const = 0;
  // Axis-aligned bounds of the material in the part frame.
  virtual Eigen::AlignedBox3d bounds() const = 0;
};

// Where inside its tolerance zone a realized dimension lies.
enum class Realization { kMaxMaterial, kMid, kMinMaterial, kSampled };
Realization parseRealization(const std::string& text);  // throws FitError naming the value
const char* toString(Realization r);

// Realized size in metres of a feature of nominal size nominal_mm with limit
// deviations dev (µm). Max material: the largest shaft, the smallest hole.
double realizeSize_m(double nominal_mm, const Deviations& dev, bool is_hole, Realization r, Rng& rng);

enum class PairShape { kRound, kSquare };
PairShape parsePairShape(const std::string& text);

struct PegGeometry {
  double size_m;      // diameter (round) or side (square)
  double length_m;
  double chamfer_m;   // 45° tip chamfer
};
struct HoleGeometry {
  double size_m;       // bore diameter or square side
  double depth_m;
  double chamfer_m;    // 45° entry chamfer
  double block_width_m, block_height_m;
};

std::unique_ptr<Part> makePeg(PairShape shape, const PegGeometry& g, int segments);
std::unique_ptr<Part> makeHoleBlock(PairShape shape, const HoleGeometry& g, int segments);

// Segments per circle so that the chord sagitta R (1 - cos(π/N)) stays below
// tolerance_m; a multiple of 8 so the block's square outline meets the circle's
// vertices at 45°.
int segmentsFor(double radius_m, double tolerance_m);

// A mating peg and block realized from an ISO 286 fit.
struct PartPairSpec {
  PairShape shape = PairShape::kRound;
  std::string fit = "H7/h6";
  double nominal_mm = 20.0;
  Realization realization = Realization::kMid;
  std::uint64_t seed = 0;              // for kSampled
  // Shifts of the realized sizes (µm) after the realization, e.g. to run a
  // max-material pair at a few µm of clearance; the result must stay in its zone.
  double peg_offset_um = 0.0;
  double hole_offset_um = 0.0;
  double peg_length_m = 0.040;
  double hole_depth_m = 0.025;
  double peg_chamfer_m = 0.0005;
  double hole_chamfer_m = 0.0005;
  double block_width_m = 0.060;
  double block_height_m = 0.035;
  double tessellation_tolerance_m = 0.5e-6;
};

struct PartPair {
  PartPairSpec spec;
  Fit fit;
  PegGeometry peg_geometry;
  HoleGeometry hole_geometry;
  double radial_clearance_m;  // (hole − peg)/2; negative: interference
  std::unique_ptr<Part> peg, block;
};

PartPair makePartPair(const PartPairSpec& spec);  // throws FitError / InputError naming the field
// makePartPair's checks alone, without building the meshes (a scene reader's).
void checkPartPairSpec(const PartPairSpec& spec);

}  // namespace fitbench::meshes
