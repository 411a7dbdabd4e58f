// Discrete filters against their continuous-time definitions at 1 kHz.
#include <gtest/gtest.h>

#include <complex>

#include "fitbench/controllers/filters.h"

namespace fitbench::controllers {
namespace {

constexpr double T = 1e-3;

std::complex<double> response(const FirstOrderCoefficients& c, double f_hz) {
  const std::complex<double> zinv = std::polar(1.0, -2 * M_PI * f_hz * T);
  return (c.b0 + c.b1 * zinv) / (1.0 + c.a1 * zinv);
}

TEST(Filters, LowPassDcGainIsOne) {
  for (double fc : {1.0, 15.0, 100.0, 400.0}) {
    auto q = makeLowPass<1>(fc, T);
    Eigen::Matrix<double, 1, 1> u;
    u << 3.7;
    for (int k = 0; k < 20000; ++k) q.step(u);
    EXPECT_NEAR(q.output()(0), 3.7, 1e-12) << fc;
    EXPECT_NEAR(std::abs(response(lowPassCoefficients(fc, T), 0.0)), 1.0, 1e-14);
    EXPECT_NEAR(std::abs(response(differentiatorCoefficients(fc, T), 0.0)), 0.0, 1e-12);
  }
}

// Tustin maps ω to the continuous ω_a = (2/T) tan(ωT/2): at the cutoff the
// discrete filters have exactly the continuous response at ω_a, which is within
// 2.2 % (magnitude) and 1 degree (phase) of the ideal 1/√2 and ∓45° at 100 Hz.
TEST(Filters, MagnitudeAndPhaseAtTheCutoff) {
  for (double fc : {15.0, 100.0}) {
    const double w = 2 * M_PI * fc;
    const double wa = 2 / T * std::tan(w * T / 2);
    const std::complex<double> Q_cont = w / std::complex<double>(w, wa);
    const auto Q = response(lowPassCoefficients(fc, T), fc);
    EXPECT_NEAR(std::abs(Q - Q_cont), 0.0, 1e-12) << fc;
    EXPECT_NEAR(std::abs(Q), 1 / std::sqrt(2.0), 0.022 / std::sqrt(2.0)) << fc;
    EXPECT_NEAR(std::arg(Q), -M_PI / 4, M_PI / 180) << fc;
    const auto H = response(differentiatorCoefficients(fc, T), fc);
    const std::complex<double> H_cont = std::complex<double>(0, wa) * Q_cont;
    EXPECT_NEAR(std::abs(H - H_cont), 0.0, 1e-9 * w) << fc;
    EXPECT_NEAR(std::abs(H), w / std::sqrt(2.0), 0.04 * w) << fc;
    EXPECT_NEAR(std::arg(H), M_PI / 4, M_PI / 180) << fc;
  }
}

// Step response of Q against 1 − e^{−ωt}. Tustin's error is largest in the first
// samples (the bilinear map averages the step over one sample): bounded by ωT/2.
TEST(Filters, LowPassStepResponseMatchesContinuousTime) {
  for (double fc : {15.0, 100.0}) {
    const double w = 2 * M_PI * fc;
    auto q = makeLowPass<1>(fc, T);
    Eigen::Matrix<double, 1, 1> u;
    u << 1.0;
    double max_err = 0.0;
    for (int k = 0; k <= 1000; ++k) {
      const double y = q.step(u)(0);
      max_err = std::max(max_err, std::abs(y - (1 - std::exp(-w * k * T))));
    }
    EXPECT_LT(max_err, w * T / 2) << fc;
    if (fc == 15.0) {
      EXPECT_LT(max_err, 0.05);
    }
  }
}

// A ramp (constant velocity v) is differentiated exactly in steady state; the
// transient follows the continuous response v (1 − e^{−ωt}).
TEST(Filters, DifferentiatorReadsARampExactly) {
  for (double fc : {15.0, 100.0}) {
    const double w = 2 * M_PI * fc;
    const double v = 0.37;
    auto h = makeDifferentiator<1>(fc, T);
    Eigen::Matrix<double, 1, 1> u;
    double max_err = 0.0, y = 0.0;
    for (int k = 0; k <= 3000; ++k) {
      u << v * k * T;
      y = h.step(u)(0);
      max_err = std::max(max_err, std::abs(y - v * (1 - std::exp(-w * k * T))));
    }
    EXPECT_NEAR(y, v, 1e-9 * v) << fc;
    EXPECT_LT(max_err, v * w * T / 2) << fc;
  }
}

TEST(Filters, CascadeIsTheProductOfItsStages) {
  const auto c1 = lowPassCoefficients(100.0, T), c2 = lowPassCoefficients(15.0, T);
  FirstOrderFilter<1> f1(c1), f2(c2);
  // Impulse response of the cascade, then its DFT at 20 Hz against the product.
  std::complex<double> acc = 0;
  Eigen::Matrix<double, 1, 1> u;
  for (int k = 0; k < 20000; ++k) {
    u << (k == 0 ? 1.0 : 0.0);
    const double y = f2.step(f1.step(u))(0);
    acc += y * std::polar(1.0, -2 * M_PI * 20.0 * k * T);
  }
  const auto expected = response(c1, 20.0) * response(c2, 20.0);
  EXPECT_NEAR(std::abs(acc - expected), 0.0, 1e-9);
}

TEST(Filters, BadCutoffIsRejected) {
  EXPECT_THROW(checkCutoff(-1.0, T, "q_cutoff_hz"), std::invalid_argument);
  EXPECT_THROW(checkCutoff(0.0, T, "q_cutoff_hz"), std::invalid_argument);
  EXPECT_THROW(checkCutoff(600.0, T, "q_cutoff_hz"), std::invalid_argument);
  EXPECT_THROW(checkCutoff(std::nan(""), T, "q_cutoff_hz"), std::invalid_argument);
  try {
    checkCutoff(-1.0, T, "q_cutoff_hz");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("q_cutoff_hz"), std::string::npos);
  }
}

}  // namespace
}  // namespace fitbench::controllers
