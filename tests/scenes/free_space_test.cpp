// The zero-wrench controllers in the platform's loop on the arm, in free space.
#include <gtest/gtest.h>

#include "fitbench/scenes/simulation.h"
#include "test_support.h"

namespace fitbench::scenes {
namespace {

double toolDrift(const std::string& controller, bool ideal, double seconds) {
  SimulationConfig cfg;
  cfg.arm.urdf_path = testing::pandaUrdf();
  if (ideal) {
    cfg.arm.friction.enabled = false;
    cfg.encoders.counts_per_rev = 0.0;
  }
  Simulation sim(cfg);
  controllers::Params p;
  p.set("feed", {0, 0, 0, 0, 0, 0});  // no push: nothing to push against
  auto c = controllers::ControllerRegistry::instance().create(controller, p, sim.controllerModel(), 1e-3);
  const Vector3 p0 = sim.arm().linkPose("tool_tcp").translation();
  sim.start(*c);
  for (int k = 0; k < static_cast<int>(seconds * 1000); ++k)
    EXPECT_EQ(sim.cycle(*c), controllers::UpdateStatus::kOk);
  return (sim.arm().linkPose("tool_tcp").translation() - p0).norm();
}

class FreeSpace : public ::testing::TestWithParam<std::string> {};

// Exact model, exact encoders, no friction, no contact: F_ext = 0, so a zero-wrench
// law commands no task wrench and the arm must stay where it is.
TEST_P(FreeSpace, IdealArmDoesNotMove) { EXPECT_LT(toolDrift(GetParam(), true, 2.0), 1e-9); }

// Default arm (19-bit encoders, joint friction): quantisation noise through the
// differentiators is all that moves it, and friction holds it within 10 µm.
TEST_P(FreeSpace, DefaultArmDriftsLessThan10um) { EXPECT_LT(toolDrift(GetParam(), false, 5.0), 1e-5); }

INSTANTIATE_TEST_SUITE_P(Zoo, FreeSpace, ::testing::Values("pd_l", "pd_h", "cwdob", "dwdob"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace fitbench::scenes
