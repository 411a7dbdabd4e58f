// The solver's own iteration (scenes/src/multibody_rows.cpp) against Bullet's:
// the same rows in the same order with the same rounding, so every pose,
// contact force and iteration count is bit-identical, on the rigid robot and on
// the compliant one (whose joint, sensor and grasp rows are solved coupled).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fitbench/scenes/peg_in_hole.h"
#include "fitbench/scenes/scene_file.h"

namespace fitbench::scenes {
namespace {

struct Case {
  const char* scene;
  std::vector<const char*> set;
  const char* controller;
  std::vector<std::pair<const char*, double>> params;
  int cycles;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.scene << " / " << c.controller; }

class SolverIterations : public ::testing::TestWithParam<Case> {};

TEST_P(SolverIterations, AreBitIdenticalToBulletsOwn) {
  const Case& k = GetParam();
  std::vector<SceneOverride> set;
  for (const char* s : k.set) set.push_back(parseSceneOverride(s));
  PegInHoleConfig fast_cfg = loadPegInHoleScene(scenePath(k.scene), set);
  PegInHoleConfig own_cfg = fast_cfg;
  ASSERT_TRUE(fast_cfg.sim.solver.fast_contact_rows && fast_cfg.sim.solver.fast_iterations);
  own_cfg.sim.solver.fast_iterations = false;
  PegInHoleScene fast(fast_cfg), own(own_cfg);
  controllers::Params p;
  for (const auto& [name, value] : k.params) p.set(name, value);
  auto& registry = controllers::ControllerRegistry::instance();
  auto cf = registry.create(k.controller, p, fast.sim().controllerModel(), 1e-3);
  auto co = registry.create(k.controller, p, own.sim().controllerModel(), 1e-3);
  fast.sim().start(*cf);
  own.sim().start(*co);
  int in_contact = 0;
  for (int i = 0; i < k.cycles; ++i) {
    const auto sf = fast.cycle(*cf), so = own.cycle(*co);
    ASSERT_EQ(sf, so) << "cycle " << i;
    ASSERT_TRUE(fast.X_HP().matrix() == own.X_HP().matrix()) << "cycle " << i;
    ASSERT_TRUE(fast.state().contact_force_W == own.state().contact_force_W) << "cycle " << i;
    in_contact += fast.state().contacts > 0;
    if (sf != controllers::UpdateStatus::kOk) break;
  }
  EXPECT_EQ(fast.sim().world().solverIterations(), own.sim().world().solverIterations());
  EXPECT_GT(in_contact, k.cycles / 4) << "the case must be about contact";
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, SolverIterations,
    ::testing::Values(
        Case{"peg_in_hole_physics", {"start.misalign_rad=[0.005,-0.003]"}, "scripted", {{"push_N", 20.0}}, 500},
        Case{"screw_m6", {"compliance=rigid"}, "scripted", {{"push_N", 5.0}}, 600},
        Case{"connector_rj45", {}, "impedance", {}, 400}));

}  // namespace
}  // namespace fitbench::scenes
