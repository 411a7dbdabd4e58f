#include "part_assets.h"

#include <atomic>
#include <cmath>
#include <fstream>
#include <iterator>
#include <list>
#include <mutex>
#include <sstream>

#include "fitbench/common/json.h"
#include "fitbench/scenes/graded_contact.h"

namespace fitbench::scenes::detail {

namespace {

// A field added to PartPairSpec must enter the key: this fails to compile until
// it does (the size of the spec on this toolchain, std::string included).
static_assert(sizeof(meshes::PartPairSpec) == 136, "a new PartPairSpec field: add it to partAssetsKey");

constexpr std::size_t kKept = 8;   // distinct part sets kept: a sweep cycles through a few between its rows

// The last kKept values by key, most recent first; thread-safe.
template <class T>
class RecentlyUsed {
 public:
  std::shared_ptr<const T> find(const std::string& key) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
      if (it->first == key) {
        entries_.splice(entries_.begin(), entries_, it);
        return it->second;
      }
    return nullptr;
  }
  // Keeps `value` unless another worker put one in first; returns the kept one.
  std::shared_ptr<const T> insert(const std::string& key, std::shared_ptr<const T> value) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& e : entries_)
      if (e.first == key) return e.second;
    entries_.emplace_front(key, std::move(value));
    if (entries_.size() > kKept) entries_.pop_back();
    return entries_.front().second;
  }

 private:
  std::mutex mutex_;
  std::list<std::pair<std::string, std::shared_ptr<const T>>> entries_;
};

RecentlyUsed<PartAssets>& partCache() {
  static RecentlyUsed<PartAssets> c;
  return c;
}
std::atomic<long> g_hits{0}, g_builds{0};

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
  k << "shape " << static_cast<int>(p.shape) << " fit " << p.fit << " realization " << static_cast<int>(p.realization)
    << " seed " << p.seed << " connector " << c.connector << " thread " << c.thread << " latch " << c.latch;
  for (const double v : {p.nominal_mm, p.peg_offset_um, p.hole_offset_um, p.peg_length_m, p.hole_depth_m,
                         p.peg_chamfer_m, p.hole_chamfer_m, p.block_width_m, p.block_height_m,
                         p.tessellation_tolerance_m, c.contact.sample_spacing_around_m,
                         c.contact.sample_spacing_along_m, c.penetration_spacing_m})
    k << ' ' << jsonNumber(v);  // round-trip text: no two values share it
  return k.str();
}

std::shared_ptr<const PartAssets> partAssets(const PegInHoleConfig& config, const MatingPair& pair, bool fresh) {
  if (fresh) return build(config, pair);
  const std::string key = partAssetsKey(config);
  if (auto found = partCache().find(key)) {
    ++g_hits;
    return found;
  }
  // Built outside the lock: another worker's parts need not wait. Two workers
  // building the same key make the same bits; the first one in is kept.
  ++g_builds;
  return partCache().insert(key, build(config, pair));
}

PartAssetsStats partAssetsStats() { return {g_hits.load(), g_builds.load()}; }

std::shared_ptr<const controllers::RobotModel> cachedRobotModel(const std::string& urdf_path,
                                                                const std::string& sensor_link,
                                                                const std::string& tool_link) {
  controllers::RobotModelOptions options;
  options.sensor_link = sensor_link;
  options.tool_link = tool_link;
  auto parse = [&] {
    return std::make_shared<const controllers::RobotModel>(controllers::RobotModel::fromUrdfFile(urdf_path, options));
  };
  // Keyed by the file's text, so an edited file is parsed again.
  std::ifstream in(urdf_path, std::ios::binary);
  if (!in) return parse();  // its error names the file
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = urdf_path + '\n' + sensor_link + '\n' + tool_link + '\n' + text;
  static RecentlyUsed<controllers::RobotModel> models;
  if (auto found = models.find(key)) return found;
  return models.insert(key, parse());
}

}  // namespace fitbench::scenes::detail
