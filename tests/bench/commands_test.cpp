// The CLI's model and part commands, driven as functions: `fit` prints the ISO
// 286 limits, `mesh` writes each family's meshes with a manifest that describes
// them, and --param items parse into numbers or text.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <regex>

#include "fitbench/bench/commands.h"
#include "fitbench/meshes/mesh_io.h"
#include "temp_support.h"

namespace fitbench::cli {
namespace {

std::string captured(const std::function<int()>& f, int* rc = nullptr) {
  ::testing::internal::CaptureStdout();
  const int r = f();
  if (rc) *rc = r;
  return ::testing::internal::GetCapturedStdout();
}

// ISO 286-2 at 20 mm: H7 is 0 .. +21 µm, h6 is −13 .. 0 µm, so the clearance is 0 .. 34 µm.
TEST(FitCommand, PrintsTheIso286LimitsAsJson) {
  const std::string out = captured([] { return fit("H7/h6", 20, true); });
  EXPECT_NE(out.find("\"hole_um\": {\"lower\": 0, \"upper\": 21}"), std::string::npos) << out;
  EXPECT_NE(out.find("\"shaft_um\": {\"lower\": -13, \"upper\": 0}"), std::string::npos) << out;
  EXPECT_NE(out.find("\"clearance_um\": {\"min\": 0, \"max\": 34}"), std::string::npos) << out;
  EXPECT_THROW(fit("Q7/h6", 20, false), InputError);
}

// Each family's meshes load back with the triangle counts its manifest states,
// under the pair's own part names.
TEST(MeshCommand, EveryFamilyWritesMeshesItsManifestDescribes) {
  struct Case {
    std::string thread, connector, part, holder, family_key;
  };
  for (const Case& c : {Case{"", "", "peg", "block", "\"fit\": \"H7/h6\""},
                        Case{"", "rj45", "plug", "receptacle", "\"connector\": \"rj45\""},
                        Case{"M6", "", "screw", "nut", "\"thread\": \"M6\""}}) {
    const std::string dir = testing::freshTempPath(c.part).string();
    captured([&] { return mesh(dir, meshes::PartPairSpec{}, {"stl"}, c.thread, c.connector); });
    std::ifstream in(dir + "/manifest.json");
    const std::string manifest((std::istreambuf_iterator<char>(in)), {});
    EXPECT_NE(manifest.find(c.family_key), std::string::npos) << manifest;
    EXPECT_NE(manifest.find("\"files\": [\"" + c.part + ".stl\", \"" + c.holder + ".stl\"]"), std::string::npos)
        << manifest;
    // Triangle counts in the manifest, in the order written: part, then holder.
    std::vector<long> counts;
    const std::regex tri("triangles\": ([0-9]+)");
    for (auto it = std::sregex_iterator(manifest.begin(), manifest.end(), tri); it != std::sregex_iterator(); ++it)
      counts.push_back(std::stol((*it)[1]));
    ASSERT_EQ(counts.size(), 2u) << manifest;
    EXPECT_EQ(static_cast<long>(meshes::importMesh(dir + "/" + c.part + ".stl").triangles.size()), counts[0]) << c.part;
    EXPECT_EQ(static_cast<long>(meshes::importMesh(dir + "/" + c.holder + ".stl").triangles.size()), counts[1])
        << c.holder;
  }
  EXPECT_THROW(mesh(testing::freshTempPath("x").string(), {}, {"stl"}, "M6", "rj45"), InputError);
  EXPECT_THROW(mesh(testing::freshTempPath("y").string(), {}, {"ply"}, "", ""), InputError);
}

TEST(ParamItems, NumbersListsAndText) {
  const controllers::Params p = parseParams({"kp=1,2.5", "feed=-20", "roles=hold,feed"});
  EXPECT_EQ(p.vector("kp", {}), (std::vector<double>{1, 2.5}));
  EXPECT_EQ(p.scalar("feed", 0), -20);
  EXPECT_EQ(p.string("roles", ""), "hold,feed");
  EXPECT_THROW(parseParams({"kp"}), InputError);
  EXPECT_THROW(parseParams({"=1"}), InputError);
}

}  // namespace
}  // namespace fitbench::cli
