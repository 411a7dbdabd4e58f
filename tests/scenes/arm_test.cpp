// The simulated arm (Bullet) against the controllers' model (KDL) and physical facts.
#include <gtest/gtest.h>

#include <BulletDynamics/Featherstone/btMultiBody.h>

#include "fitbench/scenes/simulation.h"
#include "sim_support.h"
#include "test_support.h"

namespace fitbench::scenes {
namespace {


SimulationConfig frictionlessConfig() { return testing::idealArmConfig(); }

TEST(ArmTest, BulletKinematicsAgreeWithKdl) {
  Simulation sim(frictionlessConfig());
  auto data = sim.controllerModel()->createData();
  Rng rng(1);
  for (int trial = 0; trial < 10; ++trial) {
    const Vector7 q = testing::randomConfiguration(rng, sim.controllerModel()->limits());
    sim.arm().setState(q, Vector7::Zero());
    sim.controllerModel()->compute(q, Vector7::Zero(), *data);
    for (const auto& [link, X_ref] : {std::pair{"tool_tcp", data->X_BT}, std::pair{"tool", data->X_BS}}) {
      const Isometry3 X = sim.arm().linkPose(link);
      EXPECT_LT((X.translation() - X_ref.translation()).norm(), 1e-12) << link << " trial " << trial;
      EXPECT_LT((X.linear() - X_ref.linear()).norm(), 1e-12) << link << " trial " << trial;
    }
  }
}

// Bullet's body velocities agree with the model's tool Jacobian.
TEST(ArmTest, BulletBodyVelocityAgreesWithJacobian) {
  Simulation sim(frictionlessConfig());
  auto data = sim.controllerModel()->createData();
  Rng rng(2);
  const Vector7 q = testing::randomConfiguration(rng, sim.controllerModel()->limits());
  Vector7 qd;
  for (int i = 0; i < 7; ++i) qd(i) = rng.uniform(-1, 1);
  sim.arm().setState(q, qd);
  sim.controllerModel()->compute(q, qd, *data);
  const Vector6 V_T = data->J * qd;  // twist of the TCP origin
  const auto s = sim.arm().bodyState(sim.arm().bodyOf("tool_tcp"));
  const Vector3 p_T = data->X_BT.translation();
  const Vector3 v_T = s.v_WCm_W + s.w_WC_W.cross(p_T - s.X_WCm.translation());
  EXPECT_LT((s.w_WC_W - V_T.tail<3>()).norm(), 1e-12);
  EXPECT_LT((v_T - V_T.head<3>()).norm(), 1e-12);
}

// Column i of M⁻¹ is the acceleration response to a unit torque at joint i,
// measured by one step of Bullet's forward dynamics from rest. M_KDL · M⁻¹_Bullet = I.
TEST(ArmTest, MassMatrixMatchesFiniteDifferencesOfBulletForwardDynamics) {
  SimulationConfig cfg = frictionlessConfig();
  Simulation sim(cfg);
  auto model = sim.controllerModel();
  auto data = model->createData();
  Rng rng(3);
  const double dt = 1e-3;
  auto accel = [&](const Vector7& q, const Vector7& tau) {
    sim.arm().setState(q, Vector7::Zero());
    sim.arm().setTorqueCommand(tau);
    sim.arm().prepareSubstep(dt);
    sim.world().step(dt);
    return Vector7(sim.arm().qd() / dt);
  };
  for (int trial = 0; trial < 10; ++trial) {
    const Vector7 q = testing::randomConfiguration(rng, model->limits());
    model->compute(q, Vector7::Zero(), *data);
    const Vector7 a0 = accel(q, data->g);
    EXPECT_LT(a0.norm(), 1e-9) << "gravity torques must hold the arm, trial " << trial;
    Matrix7 Minv;
    for (int i = 0; i < 7; ++i) Minv.col(i) = accel(q, data->g + Vector7::Unit(i)) - a0;
    const Matrix7 residual = data->M * Minv - Matrix7::Identity();
    EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial;
  }
}

TEST(ArmTest, GravityCompensationHoldsTheArm) {
  Simulation sim(frictionlessConfig());
  auto ctrl = controllers::ControllerRegistry::instance().create("gravity_comp", {}, sim.controllerModel(), 1e-3);
  const Isometry3 X0 = sim.arm().linkPose("tool_tcp");
  sim.start(*ctrl);
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(sim.cycle(*ctrl), controllers::UpdateStatus::kOk);
  const Isometry3 X1 = sim.arm().linkPose("tool_tcp");
  EXPECT_LT((X1.translation() - X0.translation()).norm(), 1e-6);
  EXPECT_LT(Eigen::AngleAxisd(X1.linear() * X0.linear().transpose()).angle(), 1e-6);
}

// Coulomb friction: a joint held at rest by friction below its Coulomb level,
// moving above it. Joint 1 (vertical axis) so gravity does not load it.
TEST(ArmTest, CoulombFrictionHoldsBelowAndSlipsAbove) {
  for (double ratio : {0.8, 2.0}) {
    SimulationConfig cfg = frictionlessConfig();
    cfg.arm.friction.enabled = true;
    cfg.arm.friction.coulomb_Nm = Vector7::Constant(1.0);
    Simulation sim(cfg);
    auto model = sim.controllerModel();
    auto data = model->createData();
    const Vector7 q0 = sim.arm().q();
    for (int k = 0; k < 500; ++k) {
      model->compute(sim.arm().q(), sim.arm().qd(), *data);
      Vector7 tau = data->g + data->c;
      tau(0) += ratio * 1.0;
      sim.arm().setTorqueCommand(tau);
      sim.arm().prepareSubstep(1e-3);
      sim.world().step(1e-3);
    }
    const double moved = std::abs(sim.arm().q()(0) - q0(0));
    if (ratio < 1.0) {
      EXPECT_LT(moved, 1e-4) << "below the Coulomb level the joint must stay (moved " << moved << " rad)";
    } else {
      // Net torque 1 N m on an effective inertia of at most M_11: moves by > 0.5 t² / M11 / 10.
      model->compute(q0, Vector7::Zero(), *data);
      EXPECT_GT(moved, 0.1 * 0.5 * 0.25 / data->M(0, 0)) << "above the Coulomb level the joint must slip";
    }
  }
}

TEST(ArmTest, RunsAreBitIdentical) {
  auto run = [] {
    SimulationConfig cfg;
    cfg.arm.urdf_path = testing::pandaUrdf();
    cfg.ft.noise_sigma = Vector6::Constant(0.05);
    Simulation sim(cfg);
    auto ctrl = controllers::ControllerRegistry::instance().create("joint_pd", {}, sim.controllerModel(), 1e-3);
    sim.arm().setToolExternalForce(Vector3(3, -2, 1), sim.arm().linkPose("tool_tcp").translation());
    sim.start(*ctrl);
    std::vector<double> trace;
    for (int k = 0; k < 300; ++k) {
      sim.cycle(*ctrl);
      const Vector7 q = sim.arm().q();
      trace.insert(trace.end(), q.data(), q.data() + 7);
      const Vector6 w = sim.sense().F_ext_S;
      trace.insert(trace.end(), w.data(), w.data() + 6);
    }
    return trace;
  };
  const auto a = run();
  const auto b = run();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(double)));
}

TEST(ArmTest, BadConfigurationIsRejected) {
  SimulationConfig cfg = frictionlessConfig();
  cfg.loop.substeps = 0;
  EXPECT_THROW(Simulation{cfg}, std::invalid_argument);
  cfg = frictionlessConfig();
  cfg.arm.urdf_path = "/nonexistent.urdf";
  EXPECT_THROW(Simulation{cfg}, std::runtime_error);
}

}  // namespace
}  // namespace fitbench::scenes
