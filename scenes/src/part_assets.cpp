#include "part_assets.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <list>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "fitbench/scenes/graded_contact.h"

namespace fitbench::scenes::detail {

namespace {

// Exact text of a double (hexadecimal: no two values share it).
std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

// A field added to PartPairSpec must enter the key: this fails to compile until
// it does (the size of the spec on this toolchain, std::string included).
static_assert(sizeof(meshes::PartPairSpec) == 136, "a new PartPairSpec field: add it to partAssetsKey");

constexpr std::size_t kKept = 8;   // distinct part sets kept: a sweep cycles through a few between its rows

struct Cache {
  std::mutex mutex;
  std::list<std::pair<std::string, std::shared_ptr<const PartAssets>>> entries;  // most recent first
  PartAssetsStats stats;
};
Cache& cache() {
  static Cache c;
  return c;
}

std::shared_ptr<const PartAssets> build(const PegInHoleConfig& config, const MatingPair& pair) {
  auto a = std::make_shared<PartAssets>();
  a->built = pair.build();
  // Volume and centroid from the part's mesh (error below 1e-6 relative).
  const meshes::TriangleMesh mesh = a->built.part->mesh();
  a->part_volume_m3 = mesh.volume();
  a->part_centroid_P = mesh.centroid();
  a->part_contact = std::make_shared<const SampleTree>(contactSampleTree(*a->built.part, config.contact));
  a->holder_contact = std::make_shared<const SampleTree>(contactSampleTree(*a->built.holder, config.contact));
  a->part_probe = std::make_shared<const SampleTree>(positions(a->built.part->surfaceSamples(config.penetration_spacing_m)));
  const meshes::HoleGeometry& hole = a->built.geometry.hole_geometry;
  const double reach = hole.size_m / 2 + hole.chamfer_m + 1e-3;
  std::vector<Vector3> near_hole;
  for (const auto& s : a->built.holder->surfaceSamples(config.penetration_spacing_m))
    if (std::abs(s.p.x()) < reach && std::abs(s.p.y()) < reach && s.p.z() > -hole.depth_m - 1e-3)
      near_hole.push_back(s.p);
  a->holder_probe = std::make_shared<const SampleTree>(std::move(near_hole));
  return a;
}

}  // namespace

std::string partAssetsKey(const PegInHoleConfig& c) {
  const meshes::PartPairSpec& p = c.parts;
  std::ostringstream k;
  k << "shape " << static_cast<int>(p.shape) << " fit " << p.fit << " nominal " << exact(p.nominal_mm)
    << " realization " << static_cast<int>(p.realization) << " seed " << p.seed << " offsets "
    << exact(p.peg_offset_um) << ' ' << exact(p.hole_offset_um) << " length " << exact(p.peg_length_m) << " depth "
    << exact(p.hole_depth_m) << " chamfers " << exact(p.peg_chamfer_m) << ' ' << exact(p.hole_chamfer_m) << " block "
    << exact(p.block_width_m) << ' ' << exact(p.block_height_m) << " tessellation " << exact(p.tessellation_tolerance_m)
    << " connector " << c.connector << " thread " << c.thread << " latch " << c.latch << " contact samples "
    << exact(c.contact.sample_spacing_around_m) << ' ' << exact(c.contact.sample_spacing_along_m) << " probe "
    << exact(c.penetration_spacing_m);
  return k.str();
}

std::shared_ptr<const PartAssets> partAssets(const PegInHoleConfig& config, const MatingPair& pair, bool fresh) {
  if (fresh) return build(config, pair);
  const std::string key = partAssetsKey(config);
  Cache& c = cache();
  {
    std::lock_guard<std::mutex> lock(c.mutex);
    for (auto it = c.entries.begin(); it != c.entries.end(); ++it)
      if (it->first == key) {
        c.entries.splice(c.entries.begin(), c.entries, it);
        ++c.stats.hits;
        return it->second;
      }
  }
  // Built outside the lock: another worker's parts need not wait. Two workers
  // building the same key make the same bits; the first one in is kept.
  std::shared_ptr<const PartAssets> built = build(config, pair);
  std::lock_guard<std::mutex> lock(c.mutex);
  ++c.stats.builds;
  for (const auto& e : c.entries)
    if (e.first == key) return e.second;
  c.entries.emplace_front(key, built);
  if (c.entries.size() > kKept) c.entries.pop_back();
  return built;
}

PartAssetsStats partAssetsStats() {
  Cache& c = cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  return c.stats;
}

std::shared_ptr<const controllers::RobotModel> cachedRobotModel(const std::string& urdf_path,
                                                                const std::string& sensor_link,
                                                                const std::string& tool_link) {
  controllers::RobotModelOptions options;
  options.sensor_link = sensor_link;
  options.tool_link = tool_link;
  // Keyed by the file's text, so an edited file is parsed again.
  std::ifstream in(urdf_path, std::ios::binary);
  if (!in) return std::make_shared<const controllers::RobotModel>(controllers::RobotModel::fromUrdfFile(urdf_path, options));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = urdf_path + '\n' + sensor_link + '\n' + tool_link + '\n' + text;
  static std::mutex mutex;
  static std::list<std::pair<std::string, std::shared_ptr<const controllers::RobotModel>>> kept;
  {
    std::lock_guard<std::mutex> lock(mutex);
    for (auto it = kept.begin(); it != kept.end(); ++it)
      if (it->first == key) {
        kept.splice(kept.begin(), kept, it);
        return it->second;
      }
  }
  auto model = std::make_shared<const controllers::RobotModel>(controllers::RobotModel::fromUrdfFile(urdf_path, options));
  std::lock_guard<std::mutex> lock(mutex);
  kept.emplace_front(key, model);
  if (kept.size() > kKept) kept.pop_back();
  return model;
}

}  // namespace fitbench::scenes::detail
