#pragma once
// LuGre seal friction (Canudas de Wit, Olsson, Astrom & Lischinsky 1995, eqs.
// 1-4), written for the piston's axial motion v = K_theta w [m/s] with a
// pressure-dependent Coulomb level (the seal's contact load rises with the
// chamber pressures, as in the hydraulic-servo literature, e.g. Jelali & Kroll 2003):
//   g(v, p) = F_c(p) + (F_s - F_c) exp(-(v/v_s)^2),  F_c(p) = F_c0 + k_p (p_A + p_B),
//   dz/dt = v - sigma_0 |v| z / g(v, p),
//   F = sigma_0 z + sigma_1 dz/dt + sigma_2 v           [N, opposing v],
// with F_s - F_c = stiction_excess_N >= 0 and pressures absolute. On the joint
// it acts as the torque -K_T F, through the torque arm as the oil's force does
// (torque = K_T A p_L). Steady sliding (dz/dt = 0) gives the Stribeck curve
// F_ss(v) = g(v) sgn(v) + sigma_2 v; at rest the bristles behave as a spring
// sigma_0 with |z| <= max g / sigma_0, the pre-sliding displacement.

#include <bit>
#include <cmath>
#include <cstdint>

#include "hydroarc/params/param.hpp"

namespace hydroarc::servo {

// Keys plant.friction.* (X: type, name, default, range, unit, source, description).
#define HYDROARC_SERVO_FRICTION(X)                                                  \
  X(double, bristle_stiffness_N_per_m, 0.0, atLeast(0.0, 1e10), "N/m", "ours",      \
    "LuGre sigma_0 (0 = no seal friction)")                                         \
  X(double, bristle_damping_Ns_per_m, 0.0, atLeast(0.0, 1e7), "N s/m", "ours",      \
    "LuGre sigma_1, the bristles' micro-damping")                                   \
  X(double, viscous_Ns_per_m, 0.0, atLeast(0.0, 1e7), "N s/m", "ours",              \
    "LuGre sigma_2, the seals' viscous part (beside plant.viscous_Nms_per_rad)")    \
  X(double, coulomb_N, 50.0, above(0.0, 1e5), "N", "ours",                          \
    "F_c0: Coulomb force of the seals at zero absolute pressure (their pre-load)")  \
  X(double, pressure_coefficient_N_per_Pa, 0.0, atLeast(0.0, 1e-2), "N/Pa", "ours", \
    "k_p: rise of the Coulomb force per Pa of p_A + p_B (absolute)")                \
  X(double, stiction_excess_N, 0.0, atLeast(0.0, 1e5), "N", "ours",                 \
    "F_s - F_c: break-away force above the Coulomb level")                          \
  X(double, stribeck_velocity_m_s, 0.01, above(0.0, 10.0), "m/s", "ours",           \
    "v_s of the Stribeck curve, at the piston")

struct LugreParams {
  HYDROARC_PARAMS(LugreParams, HYDROARC_SERVO_FRICTION)
  bool on() const { return bristle_stiffness_N_per_m > 0.0; }
};

/// fdlibm's exp method of stribeckExp alone, for x in (-708, 0].
inline double stribeckExpKernel(double x) {
  constexpr double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10,
                   inv_ln2 = 1.44269504088896338700e+00, p1 = 1.66666666666666019037e-01,
                   p2 = -2.77777777770155933842e-03, p3 = 6.61375632143793436117e-05,
                   p4 = -1.65339022054652515390e-06, p5 = 4.13813679705723846039e-08;
  const int k = static_cast<int>(inv_ln2 * x - 0.5);  // round to nearest, x <= 0
  const double kd = static_cast<double>(k);
  const double hi = x - kd * ln2_hi, lo = kd * ln2_lo, r = hi - lo;
  const double t = r * r;
  const double c = r - t * (p1 + t * (p2 + t * (p3 + t * (p4 + t * p5))));
  const double y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi);
  return y * std::bit_cast<double>(static_cast<std::uint64_t>(k + 1023) << 52);  // y 2^k
}

/// exp(x) for the Stribeck term's x = -(v/v_s)^2 in (-708, 0], inline: the method of fdlibm's
/// e_exp.c (Sun Microsystems 1993; Cody & Waite's reduction x = k ln2 + r, |r| <= ln2/2,
/// exp(r) by its Remez rational form, error below 1 ulp), scaled by 2^k through the exponent
/// bits; std::exp elsewhere (positive, subnormal results, NaN). Within 1 ulp of std::exp
/// (tested). Why: a libm call spills every live register of the plant's derivative.
inline double stribeckExp(double x) {
  if (!(x > -708.0 && x <= 0.0)) return std::exp(x);
  return stribeckExpKernel(x);
}
/// stribeckExp(x) for x = -r r, never above 0 (-0 at most, or NaN): one range check less.
inline double stribeckExpOfNegativeSquare(double x) {
  if (!(x > -708.0)) return std::exp(x);  // NaN too
  return stribeckExpKernel(x);
}

/// g(v, p) [N] for the piston speed v [m/s] and p_A + p_B [Pa abs] (a sum below
/// zero, impossible with the pressure floor on, counts as zero).
inline double lugreLevel(const LugreParams& f, double v_m_s, double p_sum_Pa) {
  // max(p_sum, 0) as a select, NaN to 0 as fmax does: fmax is a libm call here.
  const double p_sum = p_sum_Pa > 0.0 ? p_sum_Pa : 0.0;
  const double fc = f.coulomb_N + f.pressure_coefficient_N_per_Pa * p_sum;
  const double r = v_m_s / f.stribeck_velocity_m_s;
  return fc + f.stiction_excess_N * stribeckExpOfNegativeSquare(-r * r);
}

/// The bristle rate dz/dt [m/s] and the friction force F [N].
struct LugreOutput {
  double dz = 0.0;
  double force = 0.0;
};

inline LugreOutput lugre(const LugreParams& f, double z_m, double v_m_s, double p_sum_Pa) {
  const double g = lugreLevel(f, v_m_s, p_sum_Pa);
  LugreOutput o;
  o.dz = v_m_s - f.bristle_stiffness_N_per_m * std::fabs(v_m_s) * z_m / g;
  o.force = f.bristle_stiffness_N_per_m * z_m + f.bristle_damping_Ns_per_m * o.dz +
            f.viscous_Ns_per_m * v_m_s;
  return o;
}

}  // namespace hydroarc::servo
