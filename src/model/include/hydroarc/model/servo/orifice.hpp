#pragma once
// Orifice law of one metering edge (turbulent, Merritt 1967; a laminar
// blend near zero drop, a common regularisation, e.g. Jelali & Kroll 2003):
//   Q = k x h(dp),  k = sqrt(2) K_q K_v [m^3/(s V sqrt(Pa))],  x >= 0 the edge's opening [V],
//   h(dp) = sgn(dp) sqrt(|dp|)                     for |dp| >= p_cr,
//   h(dp) = sqrt(p_cr) (5/4 r - 1/4 r^3), r = dp/p_cr  for |dp| <  p_cr.
// The cubic is the odd polynomial a r + b r^3 that meets sqrt at p_cr with the
// same value and slope (a + b = 1, a + 3 b = 1/2): h is C1 at +-p_cr and
// smooth (odd, analytic) through zero, with the laminar slope
// h'(0) = 5 / (4 sqrt(p_cr)) [1/sqrt(Pa)].
// Why sqrt(2) K_q K_v per edge: a symmetric valve between symmetric chambers
// puts half the drop P_s - P_r - p_L across each of its two open edges, so
// Q_L = k x sqrt((P_s - P_r - p_L)/2) = K_q K_v x sqrt(P_s - P_r - p_L), the
// load-pressure law of eqs. 6-7 (Merritt 1967, the critically-centred four-way valve).

#include <algorithm>
#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace hydroarc::servo {

/// sqrt(x) [x's unit^(1/2)] for x >= 0 (or NaN): the one instruction (SSE2's sqrtsd, IEEE's
/// correctly rounded root, as std::sqrt) without the branch to the libm call that std::sqrt
/// keeps for x < 0 to set errno (GCC without -fno-math-errno): the same bits.
inline double rootOfNonNegative(double x) {
#if defined(__SSE2__)
  return _mm_cvtsd_f64(_mm_sqrt_sd(_mm_setzero_pd(), _mm_set_sd(x)));
#else
  return std::sqrt(x);
#endif
}

/// h(dp) [sqrt(Pa)], the signed root with its laminar core below p_cr > 0 [Pa]. sgn(dp)
/// sqrt(|dp|) by the side of dp: for p_cr > 0 the bits of copysign(sqrt(|dp|), dp), +-0 and
/// NaN (to the cubic) included (tested), without the sign's bit operations.
inline double orificeRoot(double dp_Pa, double p_cr_Pa) {
  if (dp_Pa >= p_cr_Pa) return rootOfNonNegative(dp_Pa);
  if (dp_Pa <= -p_cr_Pa) return -rootOfNonNegative(-dp_Pa);
  const double r = dp_Pa / p_cr_Pa;
  return std::sqrt(p_cr_Pa) * r * (1.25 - 0.25 * r * r);
}

/// dh/d(dp) [1/sqrt(Pa)]: 1/(2 sqrt|dp|) above p_cr, (5/4 - 3/4 r^2)/sqrt(p_cr) below.
inline double orificeRootSlope(double dp_Pa, double p_cr_Pa) {
  if (std::fabs(dp_Pa) >= p_cr_Pa) return 0.5 / std::sqrt(std::fabs(dp_Pa));
  const double r = dp_Pa / p_cr_Pa;
  return (1.25 - 0.75 * r * r) / std::sqrt(p_cr_Pa);
}

/// The opening of an edge that starts to open at `overlap_V` of spool travel
/// x [V] in its own direction: max(0, x - overlap). Positive overlap: a
/// deadband; negative: underlap (the edge is open by -overlap at null).
inline double edgeOpening(double x_V, double overlap_V) {
  return std::max(0.0, x_V - overlap_V);
}

/// Flow through one edge from the high side to the low side [m^3/s]:
/// k x h(dp) plus a laminar null leakage g dp [m^3/(s Pa)].
inline double edgeFlow(double k, double opening_V, double dp_Pa, double p_cr_Pa,
                       double leak_conductance) {
  const double leak = leak_conductance * dp_Pa;
  if (opening_V == 0.0) return 0.0 + leak;  // a closed edge: no root to take
  return k * opening_V * orificeRoot(dp_Pa, p_cr_Pa) + leak;
}

}  // namespace hydroarc::servo
