// Peg-in-hole physics with the arm and the scripted driver: physical facts of
// clearance and interference fits, rest, and jamming. The arm's joint friction is
// off and its encoders exact here: these tests are about the contact, and the
// scripted driver's µm-level hold assumes an exact model.
#include <gtest/gtest.h>

#include <cmath>

#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>

#include "fitbench/scenes/peg_in_hole.h"
#include "test_support.h"

namespace fitbench::scenes {
namespace {

// The rotation vector of R (its angle times its axis).
Vector3 orientationErrorOf(const Matrix3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

PegInHoleConfig physicsConfig(const std::string& fit, meshes::Realization r = meshes::Realization::kMid) {
  PegInHoleConfig cfg;
  cfg.sim.arm.urdf_path = testing::pandaUrdf();
  cfg.sim.arm.friction.enabled = false;
  cfg.sim.encoders.counts_per_rev = 0.0;
  cfg.parts.fit = fit;
  cfg.parts.realization = r;
  cfg.penetration_every = 1;
  return cfg;
}

std::unique_ptr<controllers::Controller> driver(PegInHoleScene& scene, double push_N) {
  controllers::Params p;
  p.set("push_N", push_N);
  p.set("point_offset_m", scene.parts().peg_geometry.length_m);
  return controllers::ControllerRegistry::instance().create("scripted", p, scene.sim().controllerModel(), 1e-3);
}

void run(PegInHoleScene& scene, controllers::Controller& c, double seconds) {
  for (int k = 0; k < static_cast<int>(seconds * 1000); ++k) ASSERT_EQ(scene.cycle(c), controllers::UpdateStatus::kOk);
}

struct ClearanceCase {
  const char* fit;
  meshes::Realization realization;
  double peg_offset_um;
};

class ClearanceFit : public ::testing::TestWithParam<ClearanceCase> {};

// A coaxial peg pushed with 20 N slides to the floor, and the deepest geometric
// penetration stays below 10 % of the realized radial clearance.
TEST_P(ClearanceFit, CoaxialPegSlidesToFullDepth) {
  PegInHoleConfig cfg = physicsConfig(GetParam().fit, GetParam().realization);
  cfg.parts.peg_offset_um = GetParam().peg_offset_um;
  PegInHoleScene scene(cfg);
  ASSERT_GT(scene.parts().radial_clearance_m, 0.0);
  auto c = driver(scene, 20.0);
  scene.sim().start(*c);
  run(scene, *c, 2.0);
  EXPECT_GT(scene.state().depth_m, scene.targetDepth_m() - 1e-6) << "stopped at " << scene.state().depth_m;
  EXPECT_LT(scene.maxPenetration_m(), 0.1 * scene.parts().radial_clearance_m)
      << "radial clearance " << scene.parts().radial_clearance_m;
  // The figures of docs/contact.md's table (`--gtest_output=json`).
  RecordProperty("radial_clearance_m", ::testing::PrintToString(scene.parts().radial_clearance_m));
  RecordProperty("max_penetration_m", ::testing::PrintToString(scene.maxPenetration_m()));
  RecordProperty("contacts_at_end", scene.state().contacts);
}

INSTANTIATE_TEST_SUITE_P(
    Fits, ClearanceFit,
    ::testing::Values(ClearanceCase{"H7/h6", meshes::Realization::kMaxMaterial, -8.0},  // 4 µm radial clearance
                      ClearanceCase{"H7/h6", meshes::Realization::kMid, 0.0},
                      ClearanceCase{"H7/g6", meshes::Realization::kMid, 0.0}),
    [](const auto& info) {
      return std::string(info.param.fit[3] == 'h' ? "h6" : "g6") + (info.param.peg_offset_um != 0 ? "_tight" : "_mid");
    });

// The fast set-up of contact rows builds the rows Bullet's own set-up builds: the
// same insertion with either gives the same motion, to rounding, while the peg
// slides down the chamfer and into the bore.
TEST(PegInHole, FastContactRowsMoveThePegAsBulletsOwnRows) {
  PegInHoleConfig fast_cfg = physicsConfig("H7/h6");
  fast_cfg.misalign_rad = Eigen::Vector2d(0.005, -0.003);  // contacts on one side first
  PegInHoleConfig ref_cfg = fast_cfg;
  ref_cfg.sim.solver.fast_contact_rows = false;
  PegInHoleScene fast(fast_cfg), ref(ref_cfg);
  auto cf = driver(fast, 20.0), cr = driver(ref, 20.0);
  fast.sim().start(*cf);
  ref.sim().start(*cr);
  double worst_m = 0, worst_N = 0, depth_m = 0;
  int max_contacts = 0;
  for (int k = 0; k < 400; ++k) {
    ASSERT_EQ(fast.cycle(*cf), controllers::UpdateStatus::kOk);
    ASSERT_EQ(ref.cycle(*cr), controllers::UpdateStatus::kOk);
    worst_m = std::max(worst_m, (fast.X_HP().translation() - ref.X_HP().translation()).norm());
    worst_N = std::max(worst_N, (fast.state().contact_force_W - ref.state().contact_force_W).norm());
    max_contacts = std::max(max_contacts, fast.state().contacts);
    depth_m = fast.state().depth_m;
  }
  EXPECT_GT(fast.sim().world().fastContactRows(), 1000);
  EXPECT_EQ(ref.sim().world().fastContactRows(), 0);
  EXPECT_GE(max_contacts, 3);
  EXPECT_GT(depth_m, 2e-3) << "the peg should be in the bore";
  RecordProperty("pose_difference_m", ::testing::PrintToString(worst_m));
  RecordProperty("force_difference_N", ::testing::PrintToString(worst_N));
  EXPECT_LT(worst_m, 1e-9) << "pose difference";
  EXPECT_LT(worst_N, 1e-3) << "contact force difference";
}

// An interference fit never enters beyond the chamfers, however long it is
// pushed, the contact force balances the push, and penetration stays below 1 µm.
TEST(PegInHole, InterferenceFitIsBlockedAtTheChamfer) {
  for (const char* fit : {"H7/p6", "H7/s6"}) {
    PegInHoleScene scene(physicsConfig(fit));
    ASSERT_LT(scene.parts().radial_clearance_m, 0.0);
    auto c = driver(scene, 20.0);
    scene.sim().start(*c);
    double max_depth = -1;
    for (int k = 0; k < 3000; ++k) {
      ASSERT_EQ(scene.cycle(*c), controllers::UpdateStatus::kOk);
      max_depth = std::max(max_depth, scene.state().depth_m);
    }
    const double chamfers = scene.parts().peg_geometry.chamfer_m + scene.parts().hole_geometry.chamfer_m;
    EXPECT_LT(max_depth, chamfers) << fit;
    // Averaged over the last 100 cycles, the vertical contact force is the push.
    Vector3 f = Vector3::Zero();
    for (int k = 0; k < 100; ++k) {
      scene.cycle(*c);
      f += scene.state().contact_force_W / 100.0;
    }
    EXPECT_NEAR(f.z(), 20.0, 0.5) << fit;
    EXPECT_LT(scene.maxPenetration_m(), 1e-6) << fit;
    RecordProperty(std::string(fit) + " max_depth_m", ::testing::PrintToString(max_depth));
    RecordProperty(std::string(fit) + " max_penetration_m", ::testing::PrintToString(scene.maxPenetration_m()));
    RecordProperty(std::string(fit) + " contacts_at_end", scene.state().contacts);
  }
}

// The peg's weight only (payload unknown to the controller, no push): resting on
// the floor, its kinetic energy does not grow and it does not rattle.
TEST(PegInHole, RestingPegGainsNoEnergyAndDoesNotRattle) {
  PegInHoleConfig cfg = physicsConfig("H7/h6");
  cfg.sim.payload_known = false;
  cfg.approach_m = -0.025 + 2e-6;  // start 2 µm above the floor
  PegInHoleScene scene(cfg);
  auto c = driver(scene, 0.0);
  scene.sim().start(*c);
  run(scene, *c, 0.5);  // settle
  const BodyRef body = scene.sim().arm().sensorBody();
  auto kinetic = [&] {
    const auto s = scene.sim().arm().bodyState(body);
    const double m = scene.sim().arm().bodyMass(body);
    const Matrix3 I = scene.sim().arm().bodyInertiaW(body);
    return 0.5 * m * s.v_WCm_W.squaredNorm() + 0.5 * s.w_WC_W.dot(I * s.w_WC_W);
  };
  double ke_first = 0, ke_last = 0;
  Eigen::AlignedBox2d lateral;
  for (int k = 0; k < 5000; ++k) {
    ASSERT_EQ(scene.cycle(*c), controllers::UpdateStatus::kOk);
    const double ke = kinetic();
    if (k < 500) ke_first = std::max(ke_first, ke);
    if (k >= 4500) ke_last = std::max(ke_last, ke);
    lateral.extend(Eigen::Vector2d(scene.X_HP().translation().head<2>()));
  }
  EXPECT_LE(ke_last, ke_first + 1e-12) << "kinetic energy grew at rest";
  EXPECT_LT(lateral.sizes().maxCoeff(), 1e-6) << "lateral motion at rest";
  EXPECT_GT(scene.state().depth_m, scene.targetDepth_m() - 1e-6);
}

// At rest on the floor, the contact force is the push plus the peg's weight (the
// payload is unknown to the controller, so its weight is not compensated).
TEST(PegInHole, ContactForceAtRestIsPushPlusWeight) {
  PegInHoleConfig cfg = physicsConfig("H7/h6");
  cfg.sim.payload_known = false;
  cfg.approach_m = -0.025 + 0.2e-3;
  PegInHoleScene scene(cfg);
  auto c = driver(scene, 20.0);
  scene.sim().start(*c);
  run(scene, *c, 1.0);
  Vector3 f = Vector3::Zero();
  for (int k = 0; k < 200; ++k) {
    scene.cycle(*c);
    f += scene.state().contact_force_W / 200.0;
  }
  const double expected = 20.0 + scene.pegMass_kg() * 9.81;
  EXPECT_NEAR(f.z(), expected, 0.01 * expected);
  EXPECT_GT(scene.state().depth_m, scene.targetDepth_m() - 1e-6);
}

// A peg tilted by 0.02 rad, held stiffly in that orientation and pushed with 20 N,
// jams by two-point contact: the hole's rim on one side, the peg's tip on the
// other. Whitney's quasi-static analysis of two-point contact ("Quasi-static
// assembly of compliantly supported rigid parts", 1982) gives, for a peg stuck
// with friction saturated at both points, F_z = μ (f1 + f2) and the two normal
// forces opposite and nearly equal (f1 − f2 = F_x ≈ 0 under a stiff lateral hold);
// the geometry fixes the contact spacing l ≈ c/θ (c the diametral clearance).
TEST(PegInHole, TiltedPegJamsByTwoPointContactAsWhitneyPredicts) {
  PegInHoleConfig cfg = physicsConfig("H7/h6");
  cfg.misalign_rad = Eigen::Vector2d(0, 0.02);
  cfg.approach_m = 0.3e-3;
  PegInHoleScene scene(cfg);
  auto c = driver(scene, 20.0);
  scene.sim().start(*c);
  run(scene, *c, 1.0);
  const double depth_1s = scene.state().depth_m;
  run(scene, *c, 1.0);
  EXPECT_LT(scene.state().depth_m, 3e-3) << "a 0.02 rad tilt cannot enter a 17 µm clearance";
  EXPECT_LT(scene.state().depth_m - depth_1s, 50e-6) << "jammed: no progress";

  // Normal forces of the two contact regions, in the hole frame.
  double f_rim = 0, f_tip = 0, z_rim = 0, z_tip = 0, x_rim = 0, x_tip = 0;
  auto& d = scene.sim().world().dispatcher();
  const Isometry3 X_HW = cfg.X_WH.inverse();
  for (int i = 0; i < d.getNumManifolds(); ++i) {
    const btPersistentManifold* m = d.getManifoldByIndexInternal(i);
    for (int j = 0; j < m->getNumContacts(); ++j) {
      const btManifoldPoint& pt = m->getContactPoint(j);
      const double fn = pt.m_appliedImpulse / 1e-3;
      if (fn <= 0) continue;
      const Vector3 p = X_HW * Vector3(pt.m_positionWorldOnB.x(), pt.m_positionWorldOnB.y(), pt.m_positionWorldOnB.z());
      if (p.z() > -scene.parts().hole_geometry.chamfer_m - 0.1e-3) {
        f_rim += fn;
        z_rim += fn * p.z();
        x_rim += fn * p.x();
      } else {
        f_tip += fn;
        z_tip += fn * p.z();
        x_tip += fn * p.x();
      }
    }
  }
  ASSERT_GT(f_rim, 0);
  ASSERT_GT(f_tip, 0);
  EXPECT_LT((x_rim / f_rim) * (x_tip / f_tip), 0) << "the two contacts lie on opposite sides of the axis";
  const double mu = cfg.contact.friction;
  const double whitney = 20.0 / mu;  // f1 + f2 with friction saturated
  EXPECT_NEAR(f_rim + f_tip, whitney, 0.5 * whitney) << "rim " << f_rim << " N, tip " << f_tip << " N";
  EXPECT_NEAR(f_rim, f_tip, 0.3 * (f_rim + f_tip));
  const double l = z_rim / f_rim - z_tip / f_tip;
  const double c_d = 2 * scene.parts().radial_clearance_m;
  EXPECT_NEAR(l, c_d / 0.02, 0.5 * c_d / 0.02) << "contact spacing";
}

// The hole estimate: the true pose plus an error of the stated size, one per
// seed; at sigma 0 the pose itself.
TEST(Localization, TheEstimateIsTheTruePosePlusADrawnErrorOfItsSigma) {
  Isometry3 X_WH = Isometry3::Identity();
  X_WH.linear() = Eigen::AngleAxisd(0.3, Vector3::UnitZ()).toRotationMatrix();
  X_WH.translation() = Vector3(-0.2, -0.3, 0.2);
  LocalizationConfig loc;
  loc.position_sigma_m = 1e-4;
  loc.tilt_sigma_rad = 2e-3;
  const int n = 4000;
  double sx = 0, sxx = 0, sz = 0, st = 0, stt = 0;
  for (int k = 0; k < n; ++k) {
    loc.seed = static_cast<std::uint64_t>(k);
    const Isometry3 E = estimateHolePose(X_WH, loc);
    const Vector3 d_H = X_WH.linear().transpose() * (E.translation() - X_WH.translation());
    sx += d_H.x();
    sxx += d_H.x() * d_H.x();
    sz += std::abs(d_H.z());
    const Vector3 r = orientationErrorOf(X_WH.linear().transpose() * E.linear());
    st += r.x();
    stt += r.x() * r.x();
  }
  const double mx = sx / n, mt = st / n;
  EXPECT_NEAR(mx, 0, 4 * 1e-4 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sxx / n - mx * mx), 1e-4, 0.05 * 1e-4);  // SE of sigma: 1.1 %
  EXPECT_LT(sz / n, 1e-15);                                     // no error along the axis
  EXPECT_NEAR(mt, 0, 4 * 2e-3 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(stt / n - mt * mt), 2e-3, 0.05 * 2e-3);
  loc.seed = 7;
  EXPECT_TRUE(estimateHolePose(X_WH, loc).isApprox(estimateHolePose(X_WH, loc), 0));
  loc.position_sigma_m = loc.tilt_sigma_rad = 0;
  EXPECT_TRUE(estimateHolePose(X_WH, loc).isApprox(X_WH, 1e-15));
}

// Every controller input carries the goal pose from the estimate: at sigma 0 and a
// coaxial start at the entry it is the start pose; a start 1 mm aside leaves the
// goal at the hole (1 mm back along world x).
TEST(Localization, EveryControllerInputCarriesTheGoalFromTheEstimate) {
  auto goalMinusStart = [](double offset_x) {
    PegInHoleConfig cfg = physicsConfig("H7/h6");
    cfg.localization.position_sigma_m = cfg.localization.tilt_sigma_rad = 0;
    cfg.approach_m = 0;
    cfg.misalign_rad.setZero();
    cfg.offset_m = Eigen::Vector2d(offset_x, 0);
    PegInHoleScene scene(cfg);
    const controllers::ControllerInput in = scene.sim().sense();
    EXPECT_TRUE(in.has_hole_estimate);
    auto data = scene.sim().controllerModel()->createData();
    scene.sim().controllerModel()->compute(in.q_rad, Vector7::Zero(), *data, controllers::RobotModel::kPoses);
    const Isometry3 X_WB = cfg.sim.arm.X_WB;
    Vector6 d;
    d.head<3>() = X_WB.linear() * (in.X_BT_hole_est.translation() - data->X_BT.translation());
    d.tail<3>() = orientationErrorOf(in.X_BT_hole_est.linear() * data->X_BT.linear().transpose());
    return d;
  };
  const Vector6 coaxial = goalMinusStart(0), aside = goalMinusStart(1e-3);
  EXPECT_LT(coaxial.norm(), 1e-6) << coaxial.transpose();  // the IK's accuracy
  EXPECT_NEAR(aside(0), -1e-3, 1e-6) << aside.transpose();
  EXPECT_LT(aside.segment<2>(1).norm(), 1e-6) << aside.transpose();
  EXPECT_LT(aside.tail<3>().norm(), 1e-5) << aside.transpose();
}

}  // namespace
}  // namespace fitbench::scenes
