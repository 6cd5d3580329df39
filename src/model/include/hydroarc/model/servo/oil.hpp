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

/// exp(x) for the liquid term of the air's modulus, whose argument -(p - p_0)/beta_oil is
/// small (|x| <= 1/32 up to 22 MPa from p_0 at beta_oil = 7e8 Pa): there by its Taylor
/// series to x^8/8! in Horner form, whose remainder |x|^9/9! e^|x| < 8e-20 is far below an
/// ulp (1.1e-16), so the result is exp(x) to within the rounding of the sums (at most 1 ulp
/// from std::exp, tested); std::exp beyond. Why: a libm call spills every live register of
/// the plant's derivative and costs ~60 instructions; the series ~20.
inline double liquidExp(double x) {
  if (!(std::fabs(x) <= 0.03125)) return std::exp(x);  // NaN too
  constexpr double c2 = 1.0 / 2.0, c3 = 1.0 / 6.0, c4 = 1.0 / 24.0, c5 = 1.0 / 120.0,
                   c6 = 1.0 / 720.0, c7 = 1.0 / 5040.0, c8 = 1.0 / 40320.0;
  return 1.0 + x * (1.0 + x * (c2 + x * (c3 + x * (c4 + x * (c5 + x * (c6 + x * (c7 + x * c8)))))));
}

/// The oil of one plant, with what depends on the parameters alone formed once (the
/// derivative runs 4 x 10 times per control sample): the same operations, in the same order,
/// as the equations above.
class OilModel {
 public:
  OilModel() = default;
  OilModel(const OilParams& o, double beta_oil_Pa)
      : beta_oil_(beta_oil_Pa),
        air_(o.air_fraction != 0.0),
        isothermal_(o.air_polytropic_index == 1.0),
        a_(air_ ? o.air_fraction / (1.0 - o.air_fraction) : 0.0),
        n_(o.air_polytropic_index),
        inv_n_(1.0 / o.air_polytropic_index),
        p0_(o.air_reference_pressure_Pa),
        hose_(o.hose_volume_m3 > 0.0),
        hose_volume_(o.hose_volume_m3),
        hose_beta_(o.hose_bulk_modulus_Pa),
        floor_(o.floor_width_Pa != 0.0),
        p_v_(o.vapour_pressure_Pa),
        width_(o.floor_width_Pa) {}

  /// Which of the oil's terms are on: the flags air(), floor() and modulus() read, which
  /// ServoPlant may also pass as constants (a step specialised per feature set).
  struct Terms {
    bool air = false, isothermal = true, hose = false, floor = false;
  };
  Terms terms() const { return Terms{air_, isothermal_, hose_, floor_}; }

  /// beta_air(p) [Pa] for the absolute pressure p [Pa] (p <= 0 treated as the floor: the
  /// air term is taken at a tiny positive pressure).
  double air(double p_Pa) const { return air(p_Pa, terms()); }
  [[gnu::always_inline]] double air(double p_Pa, Terms t) const {
    if (!t.air) return beta_oil_;
    const double p = std::max(p_Pa, 1.0);
    const double ratio = p0_ / p;
    // (p_0/p)^(1/n) and n p: isothermal air (n = 1 exactly, the default) without the pow and
    // the product (1 p is p, NaN included: the same bits).
    const double r = t.isothermal ? ratio : std::pow(ratio, inv_n_);
    const double np = t.isothermal ? p : n_ * p;
    const double e = liquidExp(-(p - p0_) / beta_oil_);
    return (e + a_ * r) / (e / beta_oil_ + a_ * r / np);
  }

  /// s((p - p_v)/w): 0 at and below the floor, 1 from p_v + w up (1 when w = 0).
  double floor(double p_Pa) const { return floor(p_Pa, terms()); }
  [[gnu::always_inline]] double floor(double p_Pa, Terms t) const {
    if (!t.floor) return 1.0;
    const double u = (p_Pa - p_v_) / width_;
    if (u >= 1.0) return 1.0;
    if (u <= 0.0) return 0.0;
    return u * u * (3.0 - 2.0 * u);
  }

  /// The chamber's effective bulk modulus [Pa] at pressure p [Pa abs] and total volume V
  /// [m^3]: air, hose in series, floor.
  double modulus(double p_Pa, double volume_m3) const { return modulus(p_Pa, volume_m3, terms()); }
  [[gnu::always_inline]] double modulus(double p_Pa, double volume_m3, Terms t) const {
    double beta = air(p_Pa, t);
    if (t.hose) beta = 1.0 / (1.0 / beta + (hose_volume_ / volume_m3) / hose_beta_);
    return floor(p_Pa, t) * beta;
  }

 private:
  double beta_oil_ = 1.0;
  bool air_ = false, isothermal_ = true;
  double a_ = 0.0, n_ = 1.0, inv_n_ = 1.0, p0_ = 1e5;  // a = eps_0/(1 - eps_0)
  bool hose_ = false;
  double hose_volume_ = 0.0, hose_beta_ = 1.0;
  bool floor_ = false;
  double p_v_ = 0.0, width_ = 1.0;
};

/// The OilModel's parts for one set of parameters (tests, checks; the plant keeps its model).
inline double airBulkModulus(const OilParams& o, double beta_oil_Pa, double p_Pa) {
  return OilModel(o, beta_oil_Pa).air(p_Pa);
}
inline double floorFactor(const OilParams& o, double p_Pa) {
  return OilModel(o, 1.0).floor(p_Pa);
}
inline double effectiveBulkModulus(const OilParams& o, double beta_oil_Pa, double p_Pa,
                                   double volume_m3) {
  return OilModel(o, beta_oil_Pa).modulus(p_Pa, volume_m3);
}

}  // namespace hydroarc::servo
