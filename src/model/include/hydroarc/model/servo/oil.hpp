#pragma once
// The oil of the two-chamber plant: entrained air and the pressure floor.
// Effective bulk modulus of oil with a free-air volume fraction eps_0 at the
// reference pressure p_0 (Merritt 1967, on fluid properties; Jelali & Kroll
// 2003, on modelling): liquid of constant modulus beta_oil, V_l = V_l0 exp(-(p - p_0)/beta_oil),
// and polytropic air, V_g = V_g0 (p_0/p)^(1/n); beta = -V dp/dV of the mixture,
// with a = eps_0/(1 - eps_0), r = (p_0/p)^(1/n), e = exp(-(p - p_0)/beta_oil):
//   beta_air(p) = (e + a r) / (e/beta_oil + a r/(n p)),
// which is beta_oil exactly when eps_0 = 0. Wall compliance of a hose in
// series (Merritt 1967: the effective bulk modulus of oil in a compliant container), weighted by
// the hose's share of the chamber volume: 1/beta = 1/beta_air(p) + (V_hose/V)/beta_hose. Pressure
// floor: near the vapour pressure the oil cannot be stretched further; the modulus falls smoothly
// to zero over a width w above p_v,
//   beta_eff = s((p - p_v)/w) beta,  s(u) = 3u^2 - 2u^3 on [0,1], 0 below, 1 above,
// so that dp/dt -> 0 at the floor and p never crosses it (the volume the
// oil cannot fill is the cavity; the mass balance V dp/beta_eff = Q dt - dV
// holds as written). No state is clamped.

#include <algorithm>
#include <cmath>

#include "hydroarc/params/param.hpp"

namespace hydroarc::servo {

// Keys plant.oil.* (X: type, name, default, range, unit, source, description).
#define HYDROARC_SERVO_OIL(X)                                                           \
  X(double, air_fraction, 0.0, within(0.0, 0.5), "", "ours",                            \
    "volume fraction eps_0 of free air at air_reference_pressure_Pa (0 = none, beta = " \
    "plant.bulk_modulus_Pa)")                                                           \
  X(double, air_reference_pressure_Pa, 1e5, above(0.0, 1e8), "Pa abs", "ours",          \
    "absolute pressure p_0 at which air_fraction is stated")                            \
  X(double, air_polytropic_index, 1.0, within(1.0, 1.4), "", "ours",                    \
    "n of the air's p V^n = const (1 = isothermal, 1.4 = adiabatic)")                   \
  X(double, vapour_pressure_Pa, 2e3, atLeast(0.0, 1e6), "Pa abs", "ours",               \
    "pressure floor p_v: the oil's vapour (air-release) pressure")                      \
  X(double, floor_width_Pa, 5e4, atLeast(0.0, 1e7), "Pa", "ours",                       \
    "width w above p_v over which the bulk modulus falls smoothly to 0 (0 = no floor)") \
  X(double, hose_volume_m3, 0.0, atLeast(0.0, 1e-2), "m^3", "ours",                     \
    "oil volume of each chamber's hose, added to both chambers (0 = none)")             \
  X(double, hose_bulk_modulus_Pa, 1e9, above(0.0, 1e12), "Pa", "ours",                  \
    "wall compliance of the hoses as a bulk modulus, in series with the oil's")

struct OilParams {
  HYDROARC_PARAMS(OilParams, HYDROARC_SERVO_OIL)
};

/// beta_air(p) [Pa] for the absolute pressure p [Pa] (p <= 0 treated as the
/// floor: the air term is taken at a tiny positive pressure).
inline double airBulkModulus(const OilParams& o, double beta_oil_Pa, double p_Pa) {
  if (o.air_fraction == 0.0) return beta_oil_Pa;
  const double p = std::max(p_Pa, 1.0);
  const double a = o.air_fraction / (1.0 - o.air_fraction);
  const double ratio = o.air_reference_pressure_Pa / p;
  // (p_0/p)^(1/n): isothermal air (n = 1, the default) without the pow.
  const double r =
      o.air_polytropic_index == 1.0 ? ratio : std::pow(ratio, 1.0 / o.air_polytropic_index);
  const double e = std::exp(-(p - o.air_reference_pressure_Pa) / beta_oil_Pa);
  return (e + a * r) / (e / beta_oil_Pa + a * r / (o.air_polytropic_index * p));
}

/// s((p - p_v)/w): 0 at and below the floor, 1 from p_v + w up (1 when w = 0).
inline double floorFactor(const OilParams& o, double p_Pa) {
  if (o.floor_width_Pa == 0.0) return 1.0;
  const double u = (p_Pa - o.vapour_pressure_Pa) / o.floor_width_Pa;
  if (u >= 1.0) return 1.0;
  if (u <= 0.0) return 0.0;
  return u * u * (3.0 - 2.0 * u);
}

/// The chamber's effective bulk modulus [Pa] at pressure p [Pa abs] and total
/// volume V [m^3]: air, hose in series, floor.
inline double effectiveBulkModulus(const OilParams& o, double beta_oil_Pa, double p_Pa,
                                   double volume_m3) {
  double beta = airBulkModulus(o, beta_oil_Pa, p_Pa);
  if (o.hose_volume_m3 > 0.0) {
    beta = 1.0 / (1.0 / beta + (o.hose_volume_m3 / volume_m3) / o.hose_bulk_modulus_Pa);
  }
  return floorFactor(o, p_Pa) * beta;
}

}  // namespace hydroarc::servo
