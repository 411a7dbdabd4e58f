// The KDL robot model against independent computations: numerical
// differentiation of forward kinematics, and an explicit-inverse Λ.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <fstream>
#include <sstream>

#include "fitbench/controllers/robot_model.h"
#include "recursive_dynamics.h"
#include "sincos.h"
#include "test_support.h"

namespace fitbench::controllers {
namespace {

class RobotModelTest : public ::testing::Test {
 protected:
  RobotModel model = RobotModel::fromUrdfFile(testing::pandaUrdf());
  std::unique_ptr<RobotModelData> d = model.createData();
  Rng rng{42};
};

// Twist-like difference of two poses: [Δp; Δθ] with Δθ from the rotation log.
Vector6 poseDifference(const Isometry3& a, const Isometry3& b) {
  Vector6 e;
  e.head<3>() = a.translation() - b.translation();
  const Eigen::AngleAxisd aa(a.linear() * b.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

TEST_F(RobotModelTest, MassMatrixIsSymmetricPositiveDefinite) {
  for (int trial = 0; trial < 20; ++trial) {
    ASSERT_TRUE(model.compute(testing::randomConfiguration(rng, model.limits()), Vector7::Zero(), *d));
    EXPECT_LT((d->M - d->M.transpose()).norm(), 1e-12 * d->M.norm());
    Eigen::SelfAdjointEigenSolver<Matrix7> eig(d->M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  }
}

TEST_F(RobotModelTest, JacobianMatchesNumericalDifferentiationOfForwardKinematics) {
  const double h = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const Vector7 q = testing::randomConfiguration(rng, model.limits());
    ASSERT_TRUE(model.compute(q, Vector7::Zero(), *d));
    const Jacobian J = d->J;
    Jacobian J_num;
    for (int i = 0; i < kNumJoints; ++i) {
      Vector7 qp = q, qm = q;
      qp(i) += h;
      qm(i) -= h;
      model.compute(qp, Vector7::Zero(), *d);
      const Isometry3 Xp = d->X_BT;
      model.compute(qm, Vector7::Zero(), *d);
      J_num.col(i) = poseDifference(Xp, d->X_BT) / (2 * h);
    }
    EXPECT_LT((J - J_num).cwiseAbs().maxCoeff(), 1e-8) << "trial " << trial;
  }
}

TEST_F(RobotModelTest, JdotQdotMatchesNumericalDerivativeOfJQdot) {
  const double h = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const Vector7 q = testing::randomConfiguration(rng, model.limits());
    Vector7 qd;
    for (int i = 0; i < kNumJoints; ++i) qd(i) = rng.uniform(-1.5, 1.5);
    ASSERT_TRUE(model.compute(q, qd, *d));
    const Vector6 analytic = d->Jdot_qdot;
    model.compute(q + h * qd, qd, *d);
    const Vector6 vp = d->J * qd;
    model.compute(q - h * qd, qd, *d);
    const Vector6 vm = d->J * qd;
    const Vector6 numeric = (vp - vm) / (2 * h);
    EXPECT_LT((analytic - numeric).norm(), 1e-6 * std::max(1.0, numeric.norm())) << "trial " << trial;
  }
}

TEST_F(RobotModelTest, TaskSpaceInertiaIsSpdAndEqualsExplicitInverse) {
  for (int trial = 0; trial < 20; ++trial) {
    ASSERT_TRUE(model.compute(testing::randomConfiguration(rng, model.limits()), Vector7::Zero(), *d));
    const Matrix6 L = d->Lambda;
    const Matrix6 L_ref = (d->J * d->M.fullPivLu().inverse() * d->J.transpose()).fullPivLu().inverse();
    EXPECT_LT((L - L_ref).norm(), 1e-9 * L_ref.norm()) << "trial " << trial;
    EXPECT_LT((L - L.transpose()).norm(), 1e-9 * L.norm());
    Eigen::SelfAdjointEigenSolver<Matrix6> eig(0.5 * (L + L.transpose()));
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  }
}

// g(q) = ∂V/∂q for the potential energy V, so dg/dq (the Hessian of V) is symmetric.
TEST_F(RobotModelTest, GravityTorquesAreAGradientField) {
  const double h = 1e-6;
  for (int trial = 0; trial < 5; ++trial) {
    const Vector7 q = testing::randomConfiguration(rng, model.limits());
    Matrix7 G;
    for (int i = 0; i < kNumJoints; ++i) {
      Vector7 qp = q, qm = q;
      qp(i) += h;
      qm(i) -= h;
      model.compute(qp, Vector7::Zero(), *d);
      const Vector7 gp = d->g;
      model.compute(qm, Vector7::Zero(), *d);
      G.col(i) = (gp - d->g) / (2 * h);
    }
    EXPECT_LT((G - G.transpose()).cwiseAbs().maxCoeff(), 1e-6 * G.cwiseAbs().maxCoeff());
  }
}

TEST_F(RobotModelTest, ModelErrorScalesInertiaAndPayloadAddsSensedMass) {
  RobotModelOptions opt;
  opt.error.mass_scale = 1.2;
  RobotModel heavy = RobotModel::fromUrdfFile(testing::pandaUrdf(), opt);
  auto dh = heavy.createData();
  const Vector7 q = testing::randomConfiguration(rng, model.limits());
  model.compute(q, Vector7::Zero(), *d);
  heavy.compute(q, Vector7::Zero(), *dh);
  EXPECT_LT((dh->M - 1.2 * d->M).norm(), 1e-9 * d->M.norm());
  EXPECT_LT((dh->g - 1.2 * d->g).norm(), 1e-9 * d->g.norm());

  RobotModelOptions with_payload;
  with_payload.payload.mass_kg = 0.5;
  with_payload.payload.p_SoPcm_S = Vector3(0, 0, 0.1);
  RobotModel loaded = RobotModel::fromUrdfFile(testing::pandaUrdf(), with_payload);
  EXPECT_NEAR(loaded.sensedMass_kg(), model.sensedMass_kg() + 0.5, 1e-12);
  const double m0 = model.sensedMass_kg();
  EXPECT_NEAR(loaded.sensedCom_S().z(), (m0 * model.sensedCom_S().z() + 0.05) / (m0 + 0.5), 1e-12);
}

TEST(RobotModelErrors, BadUrdfNamesTheFile) {
  try {
    RobotModel::fromUrdfFile("/nonexistent/robot.urdf");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos);
  }
  RobotModelOptions opt;
  opt.tool_link = "no_such_link";
  EXPECT_THROW(RobotModel::fromUrdfFile(testing::pandaUrdf(), opt), std::runtime_error);
}

}  // namespace
}  // namespace fitbench::controllers

namespace fitbench::controllers {
namespace {

// The Panda with its fixed joint rotations (±π/2 about x, signed axis
// permutations in the recursive backend) replaced by generic ones, so the
// backend's general rotation path is exercised too.
std::string pandaWithGenericRotations() {
  std::ifstream in(testing::pandaUrdf());
  std::stringstream ss;
  ss << in.rdbuf();
  std::string xml = ss.str();
  const std::string from = "rpy=\"1.5707963267948966 0 0\"";
  const std::string to = "rpy=\"1.3 0.2 -0.1\"";
  std::size_t n = 0;
  for (std::size_t at = xml.find(from); at != std::string::npos; at = xml.find(from, at + to.size()), ++n)
    xml.replace(at, from.size(), to);
  EXPECT_GE(n, 3u) << "the Panda URDF changed: no rotation left to replace";
  return xml;
}

// The recursive backend (default) against KDL on the same chain, with a payload
// and a deliberate model error so every inertia term is exercised.
class RecursiveBackendOn : public ::testing::TestWithParam<bool> {};

TEST_P(RecursiveBackendOn, EqualsKdlForEveryQuantity) {
  RobotModelOptions opt;
  opt.payload.mass_kg = 0.3;
  opt.payload.p_SoPcm_S = Vector3(0.01, -0.02, 0.05);
  opt.payload.I_Pcm_S = Vector3(2e-4, 3e-4, 1e-4).asDiagonal();
  opt.payload.I_Pcm_S(0, 1) = opt.payload.I_Pcm_S(1, 0) = 2e-5;
  opt.error.link_sigma = 0.2;
  opt.error.seed = 3;
  RobotModelOptions kdl_opt = opt;
  kdl_opt.backend = ModelBackend::kKdl;
  const bool generic = GetParam();
  const std::string xml = generic ? pandaWithGenericRotations() : std::string();
  const RobotModel fast = generic ? RobotModel::fromUrdfString(xml, opt, "generic")
                                  : RobotModel::fromUrdfFile(testing::pandaUrdf(), opt);
  const RobotModel ref = generic ? RobotModel::fromUrdfString(xml, kdl_opt, "generic")
                                 : RobotModel::fromUrdfFile(testing::pandaUrdf(), kdl_opt);
  auto a = fast.createData(), b = ref.createData();
  Rng rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector7 q = testing::randomConfiguration(rng, fast.limits());
    Vector7 qd;
    for (int i = 0; i < kNumJoints; ++i) qd(i) = rng.uniform(-2.0, 2.0);
    ASSERT_TRUE(fast.compute(q, qd, *a));
    ASSERT_TRUE(ref.compute(q, qd, *b));
    EXPECT_LT((a->M - b->M).norm(), 1e-10 * b->M.norm()) << "M at trial " << trial;
    EXPECT_LT((a->c - b->c).norm(), 1e-10 * (1 + b->c.norm())) << "c at trial " << trial;
    EXPECT_LT((a->g - b->g).norm(), 1e-10 * b->g.norm()) << "g at trial " << trial;
    EXPECT_LT((a->J - b->J).norm(), 1e-12) << "J at trial " << trial;
    EXPECT_LT((a->Jdot_qdot - b->Jdot_qdot).norm(), 1e-10 * (1 + b->Jdot_qdot.norm())) << "Jdot qdot " << trial;
    EXPECT_LT((a->X_BT.matrix() - b->X_BT.matrix()).norm(), 1e-12);
    EXPECT_LT((a->X_BS.matrix() - b->X_BS.matrix()).norm(), 1e-12);
    EXPECT_LT((a->Lambda - b->Lambda).norm(), 1e-8 * b->Lambda.norm());
  }
}

INSTANTIATE_TEST_SUITE_P(Chains, RecursiveBackendOn, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "GenericRotations" : "Panda"; });

// The inlined sin/cos against the C library's, over and beyond the joint range.
TEST(RecursiveBackend, SinCosAgreesWithTheCLibraryToAFewUlp) {
  double worst = 0.0;
  Rng rng(5);
  for (int i = 0; i < 200000; ++i) {
    const double q = i < 100000 ? -12.0 + 24.0 * i / 100000 : rng.uniform(-1e5, 1e5);
    double s, c;
    detail::sinCos(q, s, c);
    worst = std::max({worst, std::abs(s - std::sin(q)), std::abs(c - std::cos(q))});
  }
  EXPECT_LT(worst, 4.5e-16);  // 2 ulp of 1
  double s, c;
  detail::sinCos(3e7, s, c);  // beyond the reduction's range: the library's result
  EXPECT_EQ(s, std::sin(3e7));
  EXPECT_EQ(c, std::cos(3e7));
}

#if FITBENCH_RECURSIVE_LANES
// The lane kernel against the scalar kernel: the same quantities to rounding,
// on the Panda's chain and on one whose fixed rotations are generic.
detail::RecursiveChain chainOf(const std::string& xml) {
  const RobotModelOptions opt;
  return detail::RecursiveChain::fromUrdf(xml, opt.base_link, opt.tool_link, opt.sensor_link, opt.gravity_B);
}

struct AllOutputs {
  Matrix7 M;
  Vector7 c, g;
  Jacobian J;
  Vector6 Jdot_qdot;
  Isometry3 X_BT, X_BS;
  detail::RecursiveOutput out() { return {&M, &c, &g, &J, &Jdot_qdot, &X_BT, &X_BS}; }
};

class LaneKernelOn : public ::testing::TestWithParam<bool> {};

TEST_P(LaneKernelOn, EqualsTheScalarKernelToRounding) {
  std::string xml;
  if (GetParam()) {
    xml = pandaWithGenericRotations();
  } else {
    std::ifstream in(testing::pandaUrdf());
    std::stringstream ss;
    ss << in.rdbuf();
    xml = ss.str();
  }
  const detail::RecursiveChain ch = chainOf(xml);
  const RobotModel model = RobotModel::fromUrdfFile(testing::pandaUrdf());
  Rng rng(17);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector7 q = testing::randomConfiguration(rng, model.limits());
    Vector7 qd;
    for (int i = 0; i < kNumJoints; ++i) qd(i) = rng.uniform(-2.5, 2.5);
    AllOutputs a, b;
    detail::computeRecursiveLanes(ch, q, qd, a.out());
    detail::computeRecursiveScalar(ch, q, qd, b.out());
    EXPECT_LT((a.M - b.M).cwiseAbs().maxCoeff(), 1e-14 * b.M.cwiseAbs().maxCoeff()) << trial;
    EXPECT_LT((a.c - b.c).cwiseAbs().maxCoeff(), 1e-13 * (1 + b.c.cwiseAbs().maxCoeff())) << trial;
    EXPECT_LT((a.g - b.g).cwiseAbs().maxCoeff(), 1e-14 * b.g.cwiseAbs().maxCoeff()) << trial;
    EXPECT_LT((a.J - b.J).cwiseAbs().maxCoeff(), 1e-15) << trial;
    EXPECT_LT((a.Jdot_qdot - b.Jdot_qdot).cwiseAbs().maxCoeff(), 1e-13 * (1 + b.Jdot_qdot.norm())) << trial;
    EXPECT_LT((a.X_BT.matrix() - b.X_BT.matrix()).cwiseAbs().maxCoeff(), 1e-15) << trial;
    EXPECT_LT((a.X_BS.matrix() - b.X_BS.matrix()).cwiseAbs().maxCoeff(), 1e-15) << trial;
    EXPECT_EQ(a.X_BT.matrix().row(3), Eigen::RowVector4d(0, 0, 0, 1));
    EXPECT_EQ(a.M, a.M.transpose());
    // Each output alone is the same bits as with all of them.
    AllOutputs one;
    const detail::RecursiveOutput all = one.out();
    for (int k = 0; k < 6; ++k) {
      detail::RecursiveOutput o;
      if (k == 0) o.M = all.M;
      if (k == 1) o.c = all.c;
      if (k == 2) o.g = all.g;
      if (k == 3) o.J = all.J;
      if (k == 4) o.Jdot_qdot = all.Jdot_qdot;
      if (k == 5) o.X_BT = all.X_BT, o.X_BS = all.X_BS;
      detail::computeRecursiveLanes(ch, q, qd, o);
    }
    EXPECT_EQ(one.M, a.M);
    EXPECT_EQ(one.c, a.c);
    EXPECT_EQ(one.g, a.g);
    EXPECT_EQ(one.J, a.J);
    EXPECT_EQ(one.Jdot_qdot, a.Jdot_qdot);
    EXPECT_EQ(one.X_BT.matrix(), a.X_BT.matrix());
  }
}

INSTANTIATE_TEST_SUITE_P(Chains, LaneKernelOn, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "GenericRotations" : "Panda"; });

// Four angles at once: the scalar function's bits, lane by lane, and the
// out-of-range lanes reported.
TEST(RecursiveBackend, FourWideSinCosIsTheScalarOneInEveryLane) {
  Rng rng(6);
  alignas(32) double q[4], s[4], c[4];
  int differ = 0;
  for (int i = 0; i < 50000; ++i) {
    for (double& x : q) x = i < 25000 ? rng.uniform(-12.0, 12.0) : rng.uniform(-1e5, 1e5);
    __m256d vs, vc;
    ASSERT_TRUE(detail::sinCos4(_mm256_load_pd(q), vs, vc));
    _mm256_store_pd(s, vs);
    _mm256_store_pd(c, vc);
    for (int k = 0; k < 4; ++k) {
      double ss, cc;
      detail::sinCos(q[k], ss, cc);
      differ += (s[k] != ss) + (c[k] != cc);
      EXPECT_LT(std::abs(s[k] - std::sin(q[k])), 4.5e-16);
      EXPECT_LT(std::abs(c[k] - std::cos(q[k])), 4.5e-16);
    }
  }
  EXPECT_EQ(differ, 0);
  __m256d vs, vc;
  EXPECT_FALSE(detail::sinCos4(_mm256_setr_pd(0.1, 3e7, 0.2, 0.3), vs, vc));
  EXPECT_FALSE(detail::sinCos4(_mm256_setr_pd(0.1, 0.2, std::nan(""), 0.3), vs, vc));
}
#endif

// Selecting a subset computes exactly that subset and leaves the rest alone.
TEST(RecursiveBackend, ComputesOnlyWhatIsAsked) {
  const RobotModel m = RobotModel::fromUrdfFile(testing::pandaUrdf());
  auto d = m.createData();
  d->M.setConstant(7.0);
  d->c.setConstant(7.0);
  const Vector7 q = (Vector7() << 0.1, -0.4, 0.2, -2.0, 0.1, 1.8, 0.5).finished();
  ASSERT_TRUE(m.compute(q, Vector7::Constant(0.3), *d, RobotModel::kJacobian | RobotModel::kGravity));
  EXPECT_EQ(d->M(0, 0), 7.0);
  EXPECT_EQ(d->c(0), 7.0);
  EXPECT_GT(d->J.norm(), 0.1);
  EXPECT_GT(d->g.norm(), 1.0);
}

}  // namespace
}  // namespace fitbench::controllers
