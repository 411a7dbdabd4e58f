#include "fitbench/scenes/mating_pair.h"

#include <algorithm>

#include "fitbench/common/input_error.h"
#include "fitbench/meshes/connector.h"
#include "fitbench/meshes/iso286.h"
#include "fitbench/meshes/thread.h"

namespace fitbench::scenes {

Matrix3 MatingPair::inertia(const MatingParts& p, double m) const {
  const double a = p.geometry.peg_geometry.size_m / 2, L = p.geometry.peg_geometry.length_m;
  const bool square = p.geometry.spec.shape == meshes::PairShape::kSquare;
  const double axial = square ? m * (2 * a) * (2 * a) / 6 : m * a * a / 2;
  const double transverse = square ? m * ((2 * a) * (2 * a) + L * L) / 12 : m * (3 * a * a + L * L) / 12;
  return Vector3(transverse, transverse, axial).asDiagonal();
}

namespace {

// A screw or plug plays the peg: its length from its bounds, the nut's height or
// the mating depth as the hole's depth, no chamfers of the round pair.
MatingParts adopt(const meshes::PartPairSpec& spec, std::unique_ptr<meshes::Part> part,
                  std::unique_ptr<meshes::Part> holder, double part_size_m, double hole_size_m, double depth_m,
                  double clearance_m) {
  MatingParts p;
  p.part = std::shared_ptr<const meshes::Part>(std::move(part));
  p.holder = std::shared_ptr<const meshes::Part>(std::move(holder));
  p.geometry.spec = spec;
  p.geometry.peg_geometry.size_m = part_size_m;
  p.geometry.peg_geometry.length_m = p.part->bounds().max().z();
  p.geometry.peg_geometry.chamfer_m = 0;
  p.geometry.hole_geometry.size_m = hole_size_m;
  p.geometry.hole_geometry.depth_m = depth_m;
  p.geometry.hole_geometry.chamfer_m = 0;
  p.geometry.radial_clearance_m = clearance_m;
  return p;
}

// The graded peg in its block, realized from an ISO 286 fit.
class PegPair final : public MatingPair {
 public:
  explicit PegPair(const meshes::PartPairSpec& spec) : spec_(spec) { meshes::evaluateFit(spec.fit, spec.nominal_mm); }
  std::string family() const override { return "peg"; }
  std::string partName() const override { return "peg"; }
  std::string holderName() const override { return "block"; }
  std::string fitName() const override { return spec_.fit; }
  double nominal_mm() const override { return spec_.nominal_mm; }
  std::string realizationName() const override { return meshes::toString(spec_.realization); }
  bool gradedByFit() const override { return true; }
  MatingParts build() const override {
    MatingParts p;
    p.geometry = meshes::makePartPair(spec_);
    p.part = std::shared_ptr<const meshes::Part>(std::move(p.geometry.peg));
    p.holder = std::shared_ptr<const meshes::Part>(std::move(p.geometry.block));
    return p;
  }
  void describe(const MatingParts& p, JsonObject& m) const override {
    const auto& pg = p.geometry.peg_geometry;
    const auto& hg = p.geometry.hole_geometry;
    JsonObject peg, block;
    peg.add("size_m", pg.size_m).add("length_m", pg.length_m).add("chamfer_m", pg.chamfer_m)
        .add("triangles", static_cast<long>(p.part->mesh().triangles.size()));
    block.add("hole_size_m", hg.size_m).add("depth_m", hg.depth_m).add("chamfer_m", hg.chamfer_m)
        .add("width_m", hg.block_width_m).add("height_m", hg.block_height_m)
        .add("triangles", static_cast<long>(p.holder->mesh().triangles.size()));
    m.add("shape", spec_.shape == meshes::PairShape::kRound ? "round" : "square").add("fit", spec_.fit)
        .add("nominal_mm", spec_.nominal_mm).add("realization", meshes::toString(spec_.realization))
        .add("seed", static_cast<unsigned long long>(spec_.seed)).addRaw("peg", peg.str()).addRaw("block", block.str())
        .add("radial_clearance_m", p.geometry.radial_clearance_m)
        .add("tessellation_error_m", std::max(p.part->tessellationError_m(), p.holder->tessellationError_m()));
  }

 private:
  meshes::PartPairSpec spec_;
};

// A keyed connector: nominal geometry, the mating depth as the target, the
// smallest side gap as the clearance, and its latch if it has one.
class ConnectorMatingPair final : public MatingPair {
 public:
  ConnectorMatingPair(const meshes::PartPairSpec& spec, std::string name, bool latch)
      : spec_(spec), name_(std::move(name)), latch_(latch) {
    const meshes::ConnectorPair cp = meshes::makeConnectorPair(name_);  // throws FitError for an unknown name
    mating_depth_m_ = cp.mating_depth_m;
    side_clearance_m_ = cp.side_clearance_m;
    max_insertion_force_N_ = cp.max_insertion_force_N;
    latch_spec_ = cp.latch;
  }
  std::string family() const override { return "connector"; }
  std::string partName() const override { return "plug"; }
  std::string holderName() const override { return "receptacle"; }
  std::string fitName() const override { return name_; }
  double nominal_mm() const override { return 0; }
  std::string realizationName() const override { return "nominal"; }
  MatingParts build() const override {
    meshes::ConnectorPair cp = meshes::makeConnectorPair(name_);
    const double size_m = cp.plug->bounds().sizes().head<2>().maxCoeff();
    return adopt(spec_, std::move(cp.plug), std::move(cp.receptacle), size_m, size_m + 2 * cp.side_clearance_m,
                 cp.mating_depth_m, cp.side_clearance_m);
  }
  Matrix3 inertia(const MatingParts& p, double m) const override {  // a box of the plug's bounds
    const Vector3 d = p.part->bounds().sizes();
    return (m / 12.0 * Vector3(d.y() * d.y() + d.z() * d.z(), d.x() * d.x() + d.z() * d.z(), d.x() * d.x() + d.y() * d.y()))
        .asDiagonal();
  }
  double maxInsertionForce_N() const override { return max_insertion_force_N_; }
  std::unique_ptr<SpringLatch> makeLatch(double friction) const override {
    if (!latch_spec_.present || !latch_) return nullptr;
    return std::make_unique<SpringLatch>(latch_spec_, friction);
  }
  void describe(const MatingParts& p, JsonObject& m) const override {
    m.add("connector", name_).add("mating_depth_m", mating_depth_m_).add("lateral_clearance_m", side_clearance_m_)
        .add("plug_triangles", static_cast<long>(p.part->mesh().triangles.size()))
        .add("receptacle_triangles", static_cast<long>(p.holder->mesh().triangles.size()));
  }

 private:
  meshes::PartPairSpec spec_;
  std::string name_;
  bool latch_;
  double mating_depth_m_ = 0, side_clearance_m_ = 0, max_insertion_force_N_ = 0;
  meshes::LatchSpec latch_spec_;
};

// An ISO metric screw (6g) in a tapped nut block (6H), driven by turns.
class ScrewPair final : public MatingPair {
 public:
  ScrewPair(const meshes::PartPairSpec& spec, std::string name)
      : spec_(spec), thread_(meshes::metricCoarseThread(name)) {}
  std::string family() const override { return "screw"; }
  std::string partName() const override { return "screw"; }
  std::string holderName() const override { return "nut"; }
  std::string fitName() const override { return thread_.name; }
  double nominal_mm() const override { return thread_.d_mm; }
  std::string realizationName() const override { return "nominal"; }
  MatingParts build() const override {
    meshes::ThreadedPair tp = meshes::makeThreadedPair(thread_.name);
    const double depth_m = -tp.nut->bounds().min().z();
    return adopt(spec_, std::move(tp.screw), std::move(tp.nut), tp.diameters.screw_major * 1e-3,
                 tp.diameters.nut_root * 1e-3, depth_m, tp.pitch_radial_clearance_m);
  }
  bool driven() const override { return true; }
  double pitch_m() const override { return thread_.P_mm * 1e-3; }
  bool slidesWhenSeated() const override { return false; }
  void describe(const MatingParts& p, JsonObject& m) const override {
    const meshes::ThreadedPair tp = meshes::makeThreadedPair(thread_.name);  // its figures (the mesh command only)
    const auto& d = tp.diameters;
    JsonObject screw, nut;
    screw.add("major_m", 1e-3 * d.screw_major).add("pitch_diameter_m", 1e-3 * d.screw_pitch)
        .add("root_m", 1e-3 * d.screw_root).add("triangles", static_cast<long>(p.part->mesh().triangles.size()));
    nut.add("minor_m", 1e-3 * d.nut_minor).add("pitch_diameter_m", 1e-3 * d.nut_pitch).add("root_m", 1e-3 * d.nut_root)
        .add("triangles", static_cast<long>(p.holder->mesh().triangles.size()));
    m.add("thread", thread_.name).add("pitch_m", tp.pitch_m).add("classes", "6g/6H").addRaw("screw", screw.str())
        .addRaw("nut", nut.str()).add("flank_clearance_m", tp.flank_clearance_m)
        .add("tessellation_error_m", tp.nut->tessellationError_m());
  }

 private:
  meshes::PartPairSpec spec_;
  meshes::MetricThread thread_;
};

}  // namespace

std::unique_ptr<MatingPair> makeMatingPair(const meshes::PartPairSpec& parts, const std::string& connector,
                                           const std::string& thread, bool latch) {
  if (!connector.empty() && !thread.empty())
    throw InputError("parts.thread and parts.connector exclude each other (one pair per scene)");
  if (!connector.empty()) return std::make_unique<ConnectorMatingPair>(parts, connector, latch);
  if (!thread.empty()) return std::make_unique<ScrewPair>(parts, thread);
  return std::make_unique<PegPair>(parts);
}

}  // namespace fitbench::scenes
