// sin and cos of the seven joint angles at once, inlined: glibc's sincos is a
// call of ~120 instructions each, 6 % of a task-space control cycle (callgrind).
// Range reduction q = k π/2 + r, |r| <= π/4, with π/2 split in three parts whose
// first two have 24 significant bits (k P exact for |k| < 2^29); then the Taylor
// series of sin to r^15 and cos to r^16, whose truncation error on |r| <= π/4 is
// below (π/4)^17/17! = 4.6e-17. Accurate to 2 ulp (tested); beyond |q| = 1e5 rad
// it falls back to std::sin/std::cos.
#pragma once

#include <cmath>

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#endif

namespace fitbench::controllers::detail {

constexpr double kTwoOverPi = 0.63661977236758134308;
// π/2 = P1 + P2 + P3 + O(1e-31): P1, P2 the nearest floats, P3 the double
// nearest the rest (from π's decimal expansion; a double π/2 would leave an
// error of 6e-17 per unit of k).
constexpr double kP1 = 1.5707963705062866;
constexpr double kP2 = -4.371138828673793e-08;
constexpr double kP3 = -1.7151244994428829e-15;

// sin and cos of r, |r| <= π/4: Horner in r², coefficients ±1/n!. T is a
// double or a vector of doubles with the same operators.
template <typename T>
inline void sinCosReduced(const T& r, T& s, T& c) {
  const T r2 = r * r;
  s =
      r + r * r2 *
              (-1.0 / 6 +
               r2 * (1.0 / 120 +
                     r2 * (-1.0 / 5040 +
                           r2 * (1.0 / 362880 +
                                 r2 * (-1.0 / 39916800 +
                                       r2 * (1.0 / 6227020800.0 + r2 * (-1.0 / 1307674368000.0)))))));
  c =
      1.0 +
      r2 * (-0.5 +
            r2 * (1.0 / 24 +
                  r2 * (-1.0 / 720 +
                        r2 * (1.0 / 40320 +
                              r2 * (-1.0 / 3628800 +
                                    r2 * (1.0 / 479001600.0 +
                                          r2 * (-1.0 / 87178291200.0 + r2 * (1.0 / 20922789888000.0))))))));
}

inline void sinCos(double q, double& s, double& c) {
  if (!(std::fabs(q) < 1e5)) {
    s = std::sin(q);
    c = std::cos(q);
    return;
  }
  const double y = q * kTwoOverPi;
  const int k = static_cast<int>(y + (y >= 0.0 ? 0.5 : -0.5));
  const double kd = k;
  const double r = ((q - kd * kP1) - kd * kP2) - kd * kP3;
  double sr, cr;
  sinCosReduced(r, sr, cr);
  // Quadrant k mod 4: (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s).
  const bool odd = (k & 1) != 0;
  s = odd ? cr : sr;
  c = odd ? sr : cr;
  if (k & 2) s = -s;
  if ((k + 1) & 2) c = -c;
}

#if defined(__AVX2__) && defined(__FMA__)
// The same for four angles, lane by lane the same operations. Returns false
// when a lane lies beyond the reduction's range (or is NaN); s and c are then
// not to be used for that lane.
inline bool sinCos4(__m256d q, __m256d& s, __m256d& c) {
  const __m256d sign = _mm256_set1_pd(-0.0);
  const bool in_range =
      _mm256_movemask_pd(_mm256_cmp_pd(_mm256_andnot_pd(sign, q), _mm256_set1_pd(1e5), _CMP_LT_OQ)) == 0xF;
  const __m256d y = q * kTwoOverPi;
  // k = y rounded half away from zero, as the scalar's int conversion of y ± 0.5
  const __m256d kd =
      _mm256_round_pd(y + _mm256_or_pd(_mm256_and_pd(y, sign), _mm256_set1_pd(0.5)), _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);
  const __m256d r = ((q - kd * kP1) - kd * kP2) - kd * kP3;
  __m256d sr, cr;
  sinCosReduced(r, sr, cr);
  const __m256i k = _mm256_cvtepi32_epi64(_mm256_cvttpd_epi32(kd));
  const __m256d odd = _mm256_castsi256_pd(_mm256_slli_epi64(k, 63));  // bit 0 of k in the sign bit
  const __m256d flip_s = _mm256_castsi256_pd(_mm256_slli_epi64(_mm256_srli_epi64(k, 1), 63));
  const __m256d flip_c =
      _mm256_castsi256_pd(_mm256_slli_epi64(_mm256_srli_epi64(_mm256_add_epi64(k, _mm256_set1_epi64x(1)), 1), 63));
  s = _mm256_xor_pd(_mm256_blendv_pd(sr, cr, odd), flip_s);
  c = _mm256_xor_pd(_mm256_blendv_pd(cr, sr, odd), flip_c);
  return in_range;
}
#endif

}  // namespace fitbench::controllers::detail
