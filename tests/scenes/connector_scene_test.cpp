// Connector scenes (scenes/connector_*.yaml): the keyed plug seats in the right
// orientation under a scripted push and never in the wrong one, with penetration
// within the peg-in-hole bounds.
#include <gtest/gtest.h>

#include "fitbench/meshes/connector.h"
#include "fitbench/scenes/peg_in_hole.h"
#include "fitbench/scenes/scene_file.h"
#include "test_support.h"

namespace fitbench::scenes {
namespace {

struct PushResult {
  double max_depth_m = 0, target_m = 0, max_penetration_m = 0, clearance_m = 0, max_twist_rad = 0;
};

PushResult push(const std::string& connector, double yaw_rad, double seconds) {
  PegInHoleConfig cfg = loadPegInHoleScene(scenePath("connector_" + connector));
  cfg.sim.arm.compliance = ComplianceConfig::rigid();  // the connector's physics, with the scripted stiff hold
  cfg.yaw_rad = yaw_rad;
  cfg.sim.arm.friction.enabled = false;
  cfg.penetration_every = 5;
  PegInHoleScene scene(cfg);
  controllers::Params p;
  p.set("push_N", 20.0);
  auto c = controllers::ControllerRegistry::instance().create("scripted", p, scene.sim().controllerModel(),
                                                              cfg.sim.loop.period_s);
  scene.sim().start(*c);
  PushResult r;
  r.target_m = scene.targetDepth_m();
  r.clearance_m = scene.parts().radial_clearance_m;
  for (int k = 0; k < static_cast<int>(seconds * 1000); ++k) {
    EXPECT_EQ(scene.cycle(*c), controllers::UpdateStatus::kOk);
    r.max_depth_m = std::max(r.max_depth_m, scene.state().depth_m);
    r.max_twist_rad = std::max(r.max_twist_rad, std::abs(scene.state().twist_rad));
  }
  r.max_penetration_m = std::max(scene.maxPenetration_m(), scene.measurePenetration());
  return r;
}

class UprightPlug : public ::testing::TestWithParam<const char*> {};

TEST_P(UprightPlug, SeatsUnderAScriptedPush) {
  const PushResult r = push(GetParam(), 0.0, 1.5);
  EXPECT_GT(r.max_depth_m, r.target_m - 0.1e-3);
  EXPECT_LT(r.max_penetration_m, 0.1 * r.clearance_m);
}

INSTANTIATE_TEST_SUITE_P(Connectors, UprightPlug, ::testing::Values("usb_a", "rj45"));

class TurnedPlug : public ::testing::TestWithParam<const char*> {};

TEST_P(TurnedPlug, NeverSeats) {
  const PushResult r = push(GetParam(), M_PI, 1.5);
  EXPECT_LT(r.max_depth_m, 0.5 * r.target_m) << "the key let a turned plug in";
  EXPECT_LT(r.max_twist_rad, 0.01) << "the held plug turned about its axis";
  EXPECT_LT(r.max_penetration_m, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Connectors, TurnedPlug, ::testing::Values("usb_a", "rj45"));

// The RJ45 latch: pushed in, the catch rides up the ramp under the jack's lip
// (deflecting by the 0.6 mm it stands above the lip, resisting with the ramp's
// force), springs back behind it at full seating, and then holds the plug against
// a 20 N pull that draws an unlatched plug out.
struct LatchRun {
  double max_depth_m = 0, depth_after_pull_m = 0, max_deflection_m = 0, peak_latch_axial_N = 0;
  double deflection_at_peak_m = 0;
  bool latched_seated = false, latched_after_pull = false;
};

LatchRun pushThenPull(bool latch) {
  PegInHoleConfig cfg = loadPegInHoleScene(scenePath("connector_rj45"));
  cfg.sim.arm.compliance = ComplianceConfig::rigid();  // the latch's physics, with the scripted stiff hold
  cfg.sim.arm.friction.enabled = false;
  cfg.latch = latch;
  PegInHoleScene scene(cfg);
  auto make = [&](double push_N) {
    controllers::Params p;
    p.set("push_N", push_N);
    return controllers::ControllerRegistry::instance().create("scripted", p, scene.sim().controllerModel(),
                                                              cfg.sim.loop.period_s);
  };
  LatchRun r;
  auto push = make(20.0);
  scene.sim().start(*push);
  for (int k = 0; k < 1500; ++k) {
    EXPECT_EQ(scene.cycle(*push), controllers::UpdateStatus::kOk);
    r.max_depth_m = std::max(r.max_depth_m, scene.state().depth_m);
    r.max_deflection_m = std::max(r.max_deflection_m, scene.state().latch_deflection_m);
    if (scene.latch() && scene.latch()->output().f_H.z() > r.peak_latch_axial_N) {
      r.peak_latch_axial_N = scene.latch()->output().f_H.z();
      r.deflection_at_peak_m = scene.latch()->output().deflection_m;
    }
  }
  r.latched_seated = scene.state().latched;
  auto pull = make(-20.0);
  scene.sim().start(*pull);
  for (int k = 0; k < 500; ++k) EXPECT_EQ(scene.cycle(*pull), controllers::UpdateStatus::kOk);
  r.depth_after_pull_m = scene.state().depth_m;
  r.latched_after_pull = scene.state().latched;
  EXPECT_LT(std::max(scene.maxPenetration_m(), scene.measurePenetration()), 0.1 * scene.parts().radial_clearance_m);
  return r;
}

TEST(Rj45Latch, PassesTheLipSpringsBackAndHolds) {
  const auto spec = meshes::makeConnectorPair("rj45").latch;
  const LatchRun r = pushThenPull(true);
  EXPECT_GT(r.max_depth_m, 15e-3 - 0.1e-3) << "seats";
  // The catch stands 0.6 mm above the lip; the plug may give way downwards by
  // up to its 0.13 mm clearance to the jack's floor under the latch's force.
  const double stand_m = spec.y_top_m - spec.lip_bottom_y_m;
  EXPECT_LE(r.max_deflection_m, stand_m + 1e-6);
  EXPECT_GT(r.max_deflection_m, stand_m - 0.13e-3);
  EXPECT_TRUE(r.latched_seated);
  // The peak resistance is on the ramp: between k δ s (no friction) and
  // k δ (s + μ) / (1 − μ s) (full sliding friction), δ at that instant.
  const double k = spec.stiffness_N_m, s = spec.ramp_rise_m / spec.ramp_length_m, mu = 0.3;
  EXPECT_GE(r.peak_latch_axial_N, k * r.deflection_at_peak_m * s * 0.999);
  EXPECT_LE(r.peak_latch_axial_N, k * r.deflection_at_peak_m * (s + mu) / (1 - mu * s) * 1.001);
  EXPECT_GT(r.depth_after_pull_m, 15e-3 - 0.6e-3) << "the latch let go under a 20 N pull";
  EXPECT_TRUE(r.latched_after_pull);
  RecordProperty("latch_stiffness_N_m", ::testing::PrintToString(k));
  RecordProperty("max_deflection_m", ::testing::PrintToString(r.max_deflection_m));
  RecordProperty("peak_latch_axial_N", ::testing::PrintToString(r.peak_latch_axial_N));
  RecordProperty("depth_after_pull_m", ::testing::PrintToString(r.depth_after_pull_m));
}

TEST(Rj45Latch, WithoutTheCatchThePullDrawsThePlugOut) {
  const LatchRun r = pushThenPull(false);
  EXPECT_GT(r.max_depth_m, 15e-3 - 0.1e-3);
  EXPECT_LT(r.depth_after_pull_m, 10e-3);
}

}  // namespace
}  // namespace fitbench::scenes
