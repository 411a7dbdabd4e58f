// Scene set-up shared between episodes (scenes/src/part_assets.h): a scene
// whose parts come from the cache runs the same, to the bit, as one whose parts
// were built anew; the key tells every input of the parts apart; the cache
// keeps a bounded number of part sets.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "part_assets.h"
#include "fitbench/scenes/peg_in_hole.h"
#include "fitbench/scenes/scene_file.h"

namespace fitbench::scenes {
namespace {

// Runs `cycles` control cycles of a pushed scripted driver and returns the part
// poses and contact forces of every cycle.
std::vector<double> run(const PegInHoleConfig& cfg, int cycles) {
  PegInHoleScene scene(cfg);
  controllers::Params p;
  p.set("push_N", 20.0);
  auto c = controllers::ControllerRegistry::instance().create("scripted", p, scene.sim().controllerModel(), 1e-3);
  scene.sim().start(*c);
  std::vector<double> trace;
  for (int i = 0; i < cycles; ++i) {
    scene.cycle(*c);
    const Isometry3 X = scene.X_HP();
    trace.insert(trace.end(), X.data(), X.data() + 16);
    for (int k = 0; k < 3; ++k) trace.push_back(scene.state().contact_force_W(k));
    trace.push_back(scene.measurePenetration());
  }
  return trace;
}

struct Case {
  const char* scene;
  std::vector<const char*> set;
};

class PartAssetsShared : public ::testing::TestWithParam<Case> {};

TEST_P(PartAssetsShared, RunsBitIdenticalToFreshParts) {
  std::vector<SceneOverride> set;
  for (const char* s : GetParam().set) set.push_back(parseSceneOverride(s));
  PegInHoleConfig shared = loadPegInHoleScene(scenePath(GetParam().scene), set);
  PegInHoleConfig fresh = shared;
  fresh.share_part_assets = false;
  const auto before = detail::partAssetsStats();
  const std::vector<double> a = run(shared, 300);  // builds or finds them
  const std::vector<double> b = run(shared, 300);  // finds them
  const auto after = detail::partAssetsStats();
  EXPECT_GE(after.hits - before.hits, 1) << "the second scene must take the cached parts";
  const std::vector<double> c = run(fresh, 300);
  ASSERT_EQ(a.size(), c.size());
  int differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ += a[i] != c[i] || b[i] != c[i];
  EXPECT_EQ(differ, 0);
  double moved = 0;  // the case must be about contact: the part is pushed into its holder
  for (std::size_t i = 0; i + 20 <= a.size(); i += 20) moved = std::max(moved, std::abs(a[i + 16 + 2]));
  EXPECT_GT(moved, 1.0) << "no contact force: the case does not exercise the samples";
}

INSTANTIATE_TEST_SUITE_P(Families, PartAssetsShared,
                         ::testing::Values(Case{"peg_in_hole_physics", {"start.misalign_rad=[0.005,-0.003]"}},
                                           Case{"connector_rj45", {"compliance=rigid"}},
                                           Case{"screw_m6", {"compliance=rigid"}}));

TEST(PartAssetsKey, TellsEveryInputOfThePartsApart) {
  const PegInHoleConfig base = loadPegInHoleScene(scenePath("peg_in_hole_physics"));
  std::vector<PegInHoleConfig> variants(16, base);
  int v = 0;
  variants[v++].parts.shape = meshes::PairShape::kSquare;
  variants[v++].parts.fit = "G7/h6";
  variants[v++].parts.nominal_mm = 20.000000000000004;  // one ulp
  variants[v++].parts.realization = meshes::Realization::kSampled;
  variants[v++].parts.seed = 1;
  variants[v++].parts.peg_offset_um = 1;
  variants[v++].parts.hole_offset_um = 1;
  variants[v++].parts.peg_length_m = 0.041;
  variants[v++].parts.hole_depth_m = 0.026;
  variants[v++].parts.peg_chamfer_m = 0.0006;
  variants[v++].parts.hole_chamfer_m = 0.0006;
  variants[v++].parts.block_width_m = 0.061;
  variants[v++].parts.block_height_m = 0.036;
  variants[v++].parts.tessellation_tolerance_m = 1e-6;
  variants[v++].contact.sample_spacing_around_m = 1e-3;
  variants[v++].penetration_spacing_m = 1e-3;
  std::set<std::string> keys{detail::partAssetsKey(base)};
  for (const auto& c : variants) keys.insert(detail::partAssetsKey(c));
  EXPECT_EQ(keys.size(), variants.size() + 1);
  PegInHoleConfig other = base;
  other.contact.sample_spacing_along_m = 1e-3;
  EXPECT_NE(detail::partAssetsKey(other), detail::partAssetsKey(base));
  other = base;
  other.connector = "rj45";
  EXPECT_NE(detail::partAssetsKey(other), detail::partAssetsKey(base));
  other = base;
  other.thread = "M6";
  EXPECT_NE(detail::partAssetsKey(other), detail::partAssetsKey(base));
  other = base;
  other.misalign_rad = Eigen::Vector2d(0.01, 0);  // the start is not the parts
  other.contact.friction = 0.1;
  EXPECT_EQ(detail::partAssetsKey(other), detail::partAssetsKey(base));
}

TEST(PartAssetsCache, KeepsABoundedNumberOfPartSets) {
  // Nine other holes, then the first again: with at most 8 kept it is built anew.
  PegInHoleConfig cfg = loadPegInHoleScene(scenePath("peg_in_hole_physics"));
  auto pair = makeMatingPair(cfg.parts);
  auto first = detail::partAssets(cfg, *pair);
  const std::weak_ptr<const detail::PartAssets> kept = first;
  first.reset();
  for (int i = 1; i <= 9; ++i) {
    PegInHoleConfig c = cfg;
    c.parts.hole_offset_um = 0.5 * i;  // µm steps inside the H7 zone
    detail::partAssets(c, *makeMatingPair(c.parts));
  }
  EXPECT_TRUE(kept.expired()) << "an evicted part set must be freed";
  const auto before = detail::partAssetsStats();
  detail::partAssets(cfg, *pair);
  EXPECT_EQ(detail::partAssetsStats().builds - before.builds, 1);
  detail::partAssets(cfg, *pair);
  EXPECT_EQ(detail::partAssetsStats().hits - before.hits, 1);
}

}  // namespace
}  // namespace fitbench::scenes
