// Discrete first-order filters for the 1 kHz loop, per channel, fixed size.
//
//   LowPass          Q(s) = ω / (s + ω)
//   Differentiator   H(s) = ω s / (s + ω)   (a filtered derivative)
//
// Discretisation: Tustin (bilinear), s -> (2/T)(z - 1)/(z + 1), without
// pre-warping. Why: the DC gain of Q is exactly 1; a ramp (constant velocity) is
// differentiated exactly in steady state (a zero-order-hold H misreads it by ωT/2,
// 31 % at 100 Hz and 1 kHz; pre-warping by 1 − (ωT/2)/tan(ωT/2), 1.1 %); and a
// cascade of differentiators equals the same discrete s_d² times the cascade of
// their low-passes, so DW-DOB's L(s) on the wrench paths matches its acceleration
// path exactly. The price is frequency warping: the discrete filter at ω behaves as
// the continuous one at (2/T) tan(ωT/2), so a 100 Hz cutoff lands at 96.9 Hz and a
// 15 Hz cutoff at 14.99 Hz (1 kHz).
// Each filter is a pair of coefficients plus one state per channel; step() does
// not allocate.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "fitbench/controllers/params.h"
#include "fitbench/common/input_error.h"

namespace fitbench::controllers {

// Coefficients of y_k = b0 u_k + b1 u_{k-1} - a1 y_{k-1}.
struct FirstOrderCoefficients {
  double b0 = 1.0, b1 = 0.0, a1 = 0.0;
};

// cutoff_hz > 0 and below Nyquist; period_s > 0. Throws InputError.
inline void checkCutoff(double cutoff_hz, double period_s, const std::string& field) {
  if (!(period_s > 0.0) || !std::isfinite(period_s))
    throw InputError(field + ": sample period must be > 0 s, got " + std::to_string(period_s));
  if (!(cutoff_hz > 0.0) || !std::isfinite(cutoff_hz) || cutoff_hz >= 0.5 / period_s)
    throw InputError(field + ": cutoff must be in (0, " + std::to_string(0.5 / period_s) +
                                ") Hz, got " + std::to_string(cutoff_hz));
}

// checkCutoff for a controller parameter: a ConfigError naming it.
inline void checkCutoffParam(double cutoff_hz, double period_s, const std::string& field) {
  try {
    checkCutoff(cutoff_hz, period_s, field);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("controller parameter ") + e.what());
  }
}

inline FirstOrderCoefficients lowPassCoefficients(double cutoff_hz, double period_s) {
  const double w = 2.0 * M_PI * cutoff_hz;
  const double k = 2.0 / period_s;
  return {w / (k + w), w / (k + w), (w - k) / (k + w)};
}

inline FirstOrderCoefficients differentiatorCoefficients(double cutoff_hz, double period_s) {
  const double w = 2.0 * M_PI * cutoff_hz;
  const double k = 2.0 / period_s;
  return {w * k / (k + w), -w * k / (k + w), (w - k) / (k + w)};
}

// A first-order discrete filter on N channels.
template <int N>
class FirstOrderFilter {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;
  FirstOrderFilter() { reset(Vec::Zero(), Vec::Zero()); }
  explicit FirstOrderFilter(const FirstOrderCoefficients& c) : c_(c) { reset(Vec::Zero(), Vec::Zero()); }

  // Initialise as if input u0 and output y0 had been held forever.
  void reset(const Vec& u0, const Vec& y0) {
    u_prev_ = u0;
    y_prev_ = y0;
  }
  const Vec& step(const Vec& u) {
    y_prev_ = c_.b0 * u + c_.b1 * u_prev_ - c_.a1 * y_prev_;
    u_prev_ = u;
    return y_prev_;
  }
  const Vec& output() const { return y_prev_; }
  const FirstOrderCoefficients& coefficients() const { return c_; }

 private:
  FirstOrderCoefficients c_;
  Vec u_prev_, y_prev_;
};

template <int N>
FirstOrderFilter<N> makeLowPass(double cutoff_hz, double period_s) {
  return FirstOrderFilter<N>(lowPassCoefficients(cutoff_hz, period_s));
}
template <int N>
FirstOrderFilter<N> makeDifferentiator(double cutoff_hz, double period_s) {
  return FirstOrderFilter<N>(differentiatorCoefficients(cutoff_hz, period_s));
}

}  // namespace fitbench::controllers
