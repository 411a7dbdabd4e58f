// Screw scenes (first steps of issue #7): the ISO metric screw and its tapped
// nut as a scene part pair, on the graded contact with the thread's exact
// helical flanks, and the scripted driver's turning reference.
#include <gtest/gtest.h>

#include "fitbench/scenes/peg_in_hole.h"
#include "fitbench/scenes/threading_monitor.h"
#include "test_support.h"

namespace fitbench::scenes {
namespace {

PegInHoleConfig screwConfig() {
  PegInHoleConfig cfg;
  cfg.sim.arm.urdf_path = testing::pandaUrdf();
  cfg.sim.arm.friction.enabled = false;
  cfg.sim.encoders.counts_per_rev = 0.0;
  cfg.thread = "M6";
  cfg.approach_m = 0.0;
  cfg.penetration_every = 5;
  // The thread's features are 0.1–1 mm: sample the flanks finely (at 1 mm
  // around, the thread's start lets 10 µm penetrations through).
  cfg.contact.sample_spacing_around_m = 0.4e-3;
  cfg.contact.sample_spacing_along_m = 1e-4;
  return cfg;
}

std::unique_ptr<controllers::Controller> driver(PegInHoleScene& scene, double push_N, double yaw_rate) {
  controllers::Params p;
  p.set("push_N", push_N);
  p.set("point_offset_m", scene.parts().peg_geometry.length_m);
  p.set("yaw_rate_rad_s", yaw_rate);
  return controllers::ControllerRegistry::instance().create("scripted", p, scene.sim().controllerModel(), 1e-3);
}

// Threads interlock: pushed along its axis without turning, a coaxial screw stops
// on the nut's first thread turn (below the countersink, above one pitch deeper),
// with the penetration bound of the peg-in-hole scene.
TEST(ScrewScene, PushedWithoutTurningTheScrewStopsOnTheFirstThread) {
  PegInHoleScene scene(screwConfig());
  auto c = driver(scene, 20.0, 0.0);
  scene.sim().start(*c);
  double max_depth = 0;
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(scene.cycle(*c), controllers::UpdateStatus::kOk);
    max_depth = std::max(max_depth, scene.state().depth_m);
  }
  const double pitch_m = 1e-3;  // M6 coarse, ISO 261
  EXPECT_GT(max_depth, 0.3e-3) << "the tip chamfer enters the countersink";
  EXPECT_LT(max_depth, 1.5 * pitch_m);
  EXPECT_NEAR(scene.state().contact_force_W.z(), 20.0, 1.0);
  EXPECT_LT(scene.maxPenetration_m(), 0.1 * scene.parts().radial_clearance_m);
  RecordProperty("max_depth_m", ::testing::PrintToString(max_depth));
  RecordProperty("max_penetration_m", ::testing::PrintToString(scene.maxPenetration_m()));
  RecordProperty("radial_clearance_m", ::testing::PrintToString(scene.parts().radial_clearance_m));
  RecordProperty("contacts_at_end", scene.state().contacts);
}

// Driven coaxially, a screw engaged in the nut advances one pitch per turn: the
// helical flanks, not a scripted helix, turn the rotation into the advance. It
// starts two pitches deep (the Spindle tests start from the countersink) and
// turns 0.7 of a turn, as far as the Panda's last joint allows.
TEST(ScrewScene, EngagedScrewAdvancesOnePitchPerTurn) {
  PegInHoleConfig cfg = screwConfig();
  cfg.approach_m = -2e-3;  // at yaw 0 the two threads' phases match here (no overlap)
  PegInHoleScene scene(cfg);
  ASSERT_LT(scene.measurePenetration(), 1e-7) << "the engaged start must not overlap";
  auto c = driver(scene, 5.0, -2.0);  // right-hand thread: clockwise seen from above
  scene.sim().start(*c);
  double depth0 = 0, twist0 = 0, max_lateral = 0;
  int min_contacts = 1000;  // recorded only: the active set changes as the flanks slide
  for (int k = 0; k < 2300; ++k) {
    ASSERT_EQ(scene.cycle(*c), controllers::UpdateStatus::kOk);
    if (k == 300) {  // after the push has settled the flanks
      depth0 = scene.state().depth_m;
      twist0 = scene.state().twist_rad;
    }
    if (k > 300) {
      max_lateral = std::max(max_lateral, scene.state().lateral_m);
      min_contacts = std::min(min_contacts, scene.state().contacts);
    }
  }
  const double turns = -(scene.state().twist_rad - twist0) / (2 * M_PI);
  const double advance_per_turn_m = (scene.state().depth_m - depth0) / turns;
  const double pitch_m = 1e-3;  // M6 coarse, ISO 261
  EXPECT_GT(turns, 0.6);
  EXPECT_NEAR(advance_per_turn_m, pitch_m, 0.01 * pitch_m);
  EXPECT_LT(max_lateral, 0.1 * scene.parts().radial_clearance_m);
  EXPECT_LT(scene.maxPenetration_m(), 0.1 * scene.parts().radial_clearance_m);
  RecordProperty("advance_per_turn_m", ::testing::PrintToString(advance_per_turn_m));
  RecordProperty("turns", ::testing::PrintToString(turns));
  RecordProperty("max_penetration_m", ::testing::PrintToString(scene.maxPenetration_m()));
  RecordProperty("min_contacts", min_contacts);
}

// The monitor's rules on synthetic motions: a start on the first partial thread
// is excused until the thread engages.
TEST(ThreadingMonitor, JudgesEngagementAdvancePerTurnAndTilt) {
  const double P = 1e-3;
  // Rests for `rest` turns, then advances `advance` per turn, for `turns` in all.
  auto run = [&](double rest, double advance, double turns, double tilt) {
    ThreadingMonitor m(P, -1.0);
    m.reset(0.002, 0.5);
    for (int i = 1; i <= 1000; ++i) {
      const double n = turns * i / 1000;
      m.update(0.002 + advance * std::max(0.0, n - rest), 0.5 - 2 * M_PI * n, tilt);
    }
    return m;
  };
  const ThreadingMonitor good = run(0.3, P, 3.0, 0.01);
  EXPECT_TRUE(good.engaged());
  EXPECT_FALSE(good.crossThreaded());
  EXPECT_NEAR(good.engagedAtTurns(), 1.1, 1.0 / 16 + 1e-9);  // once the trailing turn is within 20 %
  EXPECT_NEAR(good.advancePerTurn_m(), P, 1e-12);
  EXPECT_NEAR(good.turnsEngaged(), 3.0 - good.engagedAtTurns(), 1e-12);
  EXPECT_FALSE(run(0.0, 1.15 * P, 2.0, 0.0).crossThreaded());  // within 20 %
  EXPECT_TRUE(run(0.0, 0.5 * P, 3.0, 0.0).crossThreaded());    // half a pitch per turn: never engages
  EXPECT_FALSE(run(0.0, 0.5 * P, 1.5, 0.0).crossThreaded());   // ... but the start is excused for 2 turns
  EXPECT_TRUE(run(0.0, P, 0.1, 0.05).crossThreaded());         // tilted beyond 2°
  // Engaged, then jammed: the trailing turn falls off the pitch.
  ThreadingMonitor jam(P, -1.0);
  jam.reset(0, 0);
  for (int i = 1; i <= 3000; ++i) {
    const double n = 3.0 * i / 3000;
    jam.update(P * std::min(n, 1.5), -2 * M_PI * n, 0.0);
  }
  EXPECT_TRUE(jam.engaged());
  EXPECT_TRUE(jam.crossThreaded());
  // A drive that stalls at its clutch limit: cross-threaded before engagement only.
  auto stall = [&](bool engaged_first) {
    ThreadingMonitor m(P, -1.0);
    m.reset(0, 0);
    const int n_turn = engaged_first ? 1500 : 300;
    for (int i = 1; i <= n_turn; ++i) m.update(P * i / 1000.0, -2 * M_PI * i / 1000.0, 0.0);
    for (int i = 0; i < 99; ++i) m.updateDrive(6.0, 0.1, 0.5, 0.5);
    EXPECT_FALSE(m.jammed());
    m.updateDrive(6.0, 0.1, 0.5, 0.5);
    EXPECT_TRUE(m.jammed());
    return m;
  };
  EXPECT_TRUE(stall(false).crossThreaded());
  EXPECT_FALSE(stall(true).crossThreaded());
  EXPECT_THROW(ThreadingMonitor(0.0, -1.0), std::invalid_argument);
  EXPECT_THROW(ThreadingMonitor(P, 0.5), std::invalid_argument);
}

// The scripted driver's orientation reference turns about base z at the yaw
// rate: a screw held clear of the nut turns with it.
TEST(ScrewScene, ScriptedYawRateTurnsThePartAtTheCommandedRate) {
  PegInHoleConfig cfg = screwConfig();
  cfg.approach_m = 5e-3;
  PegInHoleScene scene(cfg);
  auto c = driver(scene, 0.0, -1.0);
  scene.sim().start(*c);
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(scene.cycle(*c), controllers::UpdateStatus::kOk);
  EXPECT_NEAR(scene.state().twist_rad, -1.0, 0.02);
  EXPECT_EQ(scene.state().contacts, 0);
}

PegInHoleConfig spindleConfig() {
  PegInHoleConfig cfg = screwConfig();
  cfg.sim.arm.spindle.enabled = true;
  return cfg;
}

// Locks the spindle, starts the scripted 5 N push and lets the screw come to rest
// for 0.3 s; returns the driver.
std::unique_ptr<controllers::Controller> settleOnLockedSpindle(PegInHoleScene& scene) {
  auto c = driver(scene, 5.0, 0.0);
  scene.sim().arm().setSpindleCommand(0.0, 0.5);
  scene.sim().start(*c);
  for (int k = 0; k < 300; ++k) EXPECT_EQ(scene.cycle(*c), controllers::UpdateStatus::kOk);
  return c;
}

// The spindle's rotor spun up against its own inertia alone: the clutch's limit
// is the motor torque, the rotor accelerates at τ/I about its axis, and the
// sensor, which sees the whole tool side, reads the reaction −τ about the axis
// (the motor torque is internal to the tool side). Then the servo holds the rate.
TEST(Spindle, SpinUpAtTheClutchLimitAndTheSensorReadsTheReaction) {
  PegInHoleConfig cfg = spindleConfig();
  cfg.approach_m = 5e-3;  // clear of the nut
  PegInHoleScene scene(cfg);
  Arm& arm = scene.sim().arm();
  ASSERT_TRUE(arm.hasSpindle());
  auto c = driver(scene, 0.0, 0.0);
  scene.sim().start(*c);
  for (int k = 0; k < 200; ++k) ASSERT_EQ(scene.cycle(*c), controllers::UpdateStatus::kOk);
  const BodyRef rotor = arm.partBody();
  // The spindle's axis: the tool's z, into the work (the part's z points back).
  const Vector3 a_W = -scene.X_WP().linear().col(2);
  const double I_axis = a_W.dot(arm.bodyInertiaW(rotor) * a_W);
  const double tau = 1e-2;  // [N m] the rate stays far from the command
  arm.setSpindleCommand(-100.0, tau);
  const double w0 = arm.spindleRate_rad_s();
  for (int k = 0; k < 10; ++k) ASSERT_EQ(scene.cycle(*c), controllers::UpdateStatus::kOk);
  const double alpha = (arm.spindleRate_rad_s() - w0) / 0.01;
  EXPECT_NEAR(alpha, -tau / I_axis, 0.01 * tau / I_axis);
  EXPECT_NEAR(arm.spindleTorque_Nm(), -tau, 1e-9);
  // Reaction about the axis, in S; the arm's hold keeps the housing still.
  const Isometry3 X_WS = arm.linkPose(cfg.sim.arm.sensor_link);
  const Vector3 T_S = scene.sim().sensor().trueWrench_S().tail<3>();
  EXPECT_NEAR((X_WS.linear() * T_S).dot(a_W), -arm.spindleTorque_Nm(), 0.02 * tau);
  RecordProperty("rotor_inertia_kg_m2", ::testing::PrintToString(I_axis));
  // The servo reaches and holds the commanded rate with the torque to spare.
  arm.setSpindleCommand(-2.0, 0.5);
  for (int k = 0; k < 100; ++k) ASSERT_EQ(scene.cycle(*c), controllers::UpdateStatus::kOk);
  EXPECT_NEAR(arm.spindleRate_rad_s(), -2.0, 1e-6);
  EXPECT_NEAR(arm.spindleTorque_Nm(), 0.0, 1e-6);
  EXPECT_NEAR(scene.state().twist_rad, -arm.spindleAngle_rad(), 1e-3) << "the part turns with the rotor";
}

// A static screw on a locked spindle: the sensor reads the tool side's weight, as
// it does with the payload rigid on the sensor link.
TEST(Spindle, StaticToolWeighsTheSameOnTheSensorWithAndWithoutSpindle) {
  auto weigh = [](bool spindle) {
    PegInHoleConfig cfg = screwConfig();
    cfg.approach_m = 5e-3;
    cfg.sim.arm.spindle.enabled = spindle;
    cfg.sim.arm.spindle.rotor_mass_kg = 0.02;
    PegInHoleScene scene(cfg);
    if (spindle) scene.sim().arm().setSpindleCommand(0.0, 1.0);
    auto c = driver(scene, 0.0, 0.0);
    scene.sim().start(*c);
    for (int k = 0; k < 500; ++k) EXPECT_EQ(scene.cycle(*c), controllers::UpdateStatus::kOk);
    const Isometry3 X_WS = scene.sim().arm().linkPose(cfg.sim.arm.sensor_link);
    return Vector3(X_WS.linear() * scene.sim().sensor().trueWrench_S().head<3>());
  };
  const Vector3 f_rigid = weigh(false), f_spindle = weigh(true);
  // The sensor's own tool body weighs the same in both; the rotor adds its 20 g.
  EXPECT_NEAR(f_spindle.z() - f_rigid.z(), -0.02 * 9.81, 1e-3);
  EXPECT_NEAR(f_spindle.x(), f_rigid.x(), 1e-3);
  EXPECT_NEAR(f_spindle.y(), f_rigid.y(), 1e-3);
}

// Driven by the spindle, the engaged screw advances one pitch per turn for three
// turns while the arm only holds its pose: the arm no longer limits the turns.
TEST(Spindle, EngagedScrewDrivenBySpindleAdvancesOnePitchPerTurnForThreeTurns) {
  PegInHoleConfig cfg = spindleConfig();
  cfg.approach_m = -2e-3;
  PegInHoleScene scene(cfg);
  Arm& arm = scene.sim().arm();
  auto c = settleOnLockedSpindle(scene);
  const double depth0 = scene.state().depth_m, twist0 = scene.state().twist_rad;
  ThreadingMonitor monitor(1e-3, -1.0);
  monitor.reset(depth0, twist0);
  arm.setSpindleCommand(2 * M_PI, 0.5);  // one turn per second, clockwise seen from behind the tool
  double max_lateral = 0, peak_drive = 0;
  for (int k = 0; k < 3000; ++k) {
    ASSERT_EQ(scene.cycle(*c), controllers::UpdateStatus::kOk);
    monitor.update(scene.state().depth_m, scene.state().twist_rad, scene.state().tilt_rad);
    max_lateral = std::max(max_lateral, scene.state().lateral_m);
    if (k > 10) peak_drive = std::max(peak_drive, std::abs(arm.spindleTorque_Nm()));  // after the spin-up
  }
  EXPECT_GT(monitor.turns(), 2.9);
  EXPECT_NEAR((scene.state().depth_m - depth0) / monitor.turns(), 1e-3, 0.01e-3);
  EXPECT_TRUE(monitor.engaged());
  EXPECT_LT(monitor.engagedAtTurns(), 1.1) << "engaged from the start: judged after its first full turn";
  EXPECT_FALSE(monitor.crossThreaded());
  EXPECT_LT(max_lateral, 0.25 * scene.parts().radial_clearance_m);
  EXPECT_LT(scene.maxPenetration_m(), 0.1 * scene.parts().radial_clearance_m);
  RecordProperty("max_lateral_m", ::testing::PrintToString(max_lateral));
  RecordProperty("turns", ::testing::PrintToString(monitor.turns()));
  RecordProperty("advance_per_turn_m", ::testing::PrintToString((scene.state().depth_m - depth0) / monitor.turns()));
  RecordProperty("peak_drive_torque_Nm", ::testing::PrintToString(peak_drive));
  RecordProperty("max_penetration_m", ::testing::PrintToString(scene.maxPenetration_m()));
}

// Driving from the countersink, with the spindle:
// - coaxial, the screw rides the nut's first, partial thread for about a turn
//   (walking off the axis by up to 0.2 mm: one side carries it), then drops into
//   the thread and follows it at one pitch per turn;
// - started at a 0.5° tilt, which the scripted hold keeps, it still threads (the
//   clearance takes it); at 1° or 1.5° it wedges on the first partial thread
//   within a turn, the clutch slips, and the monitor calls it cross-threaded.
struct StartCase {
  double tilt_rad;
  bool cross_threaded;
};
class ScrewStart : public ::testing::TestWithParam<StartCase> {};

TEST_P(ScrewStart, FromTheCountersink) {
  const double kClutch_Nm = 0.1;  // 12x the free run-down torque measured (8 mN m)
  PegInHoleConfig cfg = spindleConfig();
  cfg.misalign_rad = Eigen::Vector2d(GetParam().tilt_rad, 0.0);
  PegInHoleScene scene(cfg);
  Arm& arm = scene.sim().arm();
  auto c = settleOnLockedSpindle(scene);
  const double depth0 = scene.state().depth_m;
  ThreadingMonitor monitor(1e-3, -1.0);
  monitor.reset(depth0, scene.state().twist_rad);
  arm.setSpindleCommand(2 * M_PI, kClutch_Nm);
  double max_lateral = 0;
  for (int k = 0; k < 4000; ++k) {
    ASSERT_EQ(scene.cycle(*c), controllers::UpdateStatus::kOk);
    monitor.update(scene.state().depth_m, scene.state().twist_rad, scene.state().tilt_rad);
    max_lateral = std::max(max_lateral, scene.state().lateral_m);
    monitor.updateDrive(2 * M_PI, arm.spindleRate_rad_s(), arm.spindleTorque_Nm(), kClutch_Nm);
  }
  EXPECT_EQ(monitor.crossThreaded(), GetParam().cross_threaded)
      << "trailing advance " << monitor.trailingAdvancePerTurn_m() << " m/turn, engaged at " << monitor.engagedAtTurns();
  if (!GetParam().cross_threaded) {
    EXPECT_GT(monitor.turns(), 3.9);
    EXPECT_TRUE(monitor.engaged());
    EXPECT_NEAR(monitor.advancePerTurn_m(), 1e-3, 0.02e-3);
    EXPECT_GT(monitor.turnsEngaged(), 2.0);
  }
  EXPECT_LT(scene.maxPenetration_m(), 0.1 * scene.parts().radial_clearance_m);
  RecordProperty("engaged_at_turns", ::testing::PrintToString(monitor.engagedAtTurns()));
  RecordProperty("advance_per_turn_m", ::testing::PrintToString(monitor.advancePerTurn_m()));
  RecordProperty("trailing_advance_per_turn_m", ::testing::PrintToString(monitor.trailingAdvancePerTurn_m()));
  RecordProperty("max_lateral_m", ::testing::PrintToString(max_lateral));
  RecordProperty("max_tilt_rad", ::testing::PrintToString(monitor.maxTilt_rad()));
  RecordProperty("turns", ::testing::PrintToString(monitor.turns()));
  RecordProperty("jammed", monitor.jammed());
  RecordProperty("max_penetration_m", ::testing::PrintToString(scene.maxPenetration_m()));
}

INSTANTIATE_TEST_SUITE_P(Spindle, ScrewStart, ::testing::Values(StartCase{0.0, false}, StartCase{0.0087, false},
                                                               StartCase{0.0175, true}, StartCase{0.026, true}),
                         [](const auto& info) {
                           return info.param.tilt_rad == 0 ? std::string("Coaxial")
                                                           : "Tilted" + std::to_string(int(info.param.tilt_rad * 1e4)) + "e4rad";
                         });

}  // namespace
}  // namespace fitbench::scenes
