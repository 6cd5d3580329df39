// The two-chamber servo plant (plant.model = two_chamber) against mathematics:
// the orifice law against sqrt and its C1 joins, the valve's load flow against
// the paper's eq. 6 at full opening, overlap and null leakage, the chambers'
// mass balance, energy (orifices, leakage, friction and stops only dissipate),
// the symmetric small-motion limit against the load-pressure plant, LuGre's
// steady sliding against the Stribeck curve and its pre-sliding under a
// constant torque, the pressure floor, the oil's modulus against its
// definition, the spool's step response, RK4's order with every feature on,
// and the refusals of validate(). Equations: docs/plant.md.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "hydroarc/control/measurement_guard.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/model/servo/servo_plant.hpp"
#include "hydroarc/params/param.hpp"
#include "hydroarc/sim/controller_factory.hpp"
#include "hydroarc/sim/plant_simulator.hpp"
#include "hydroarc/sim/rk4.hpp"
#include "hydroarc/sim/scenario.hpp"

using namespace hydroarc;
using namespace hydroarc::servo_index;

namespace {

ServoPlantParams twoChamber() {
  ServoPlantParams s;
  s.model = PlantModelType::kTwoChamber;
  return s;
}

// The largest step-to-step relative rise of a sequence (0 if it never rises).
struct Series {
  std::vector<double> v;
  double worstRise() const {
    double w = 0.0;
    for (std::size_t i = 1; i < v.size(); ++i) w = std::max(w, (v[i] - v[i - 1]) / v[0]);
    return w;
  }
};

// RK4 of the plant over n steps of h with command u(t) and torque tau(t).
ServoVector run(const ServoPlant& plant, ServoVector x, double h, long n,
                const std::function<double(double)>& u, const std::function<double(double)>& tau,
                const std::function<void(double, const ServoVector&)>& each = {}) {
  const auto f = [&](double t, const ServoVector& y) { return plant.derivative(y, u(t), tau(t)); };
  for (long k = 0; k < n; ++k) {
    x = rk4Step(f, static_cast<double>(k) * h, x, h);
    if (each) each(static_cast<double>(k + 1) * h, x);
  }
  return x;
}

double zero(double) {
  return 0.0;
}

}  // namespace

// ---------------------------------------------------------------- orifice

TEST(ServoOrifice, EqualsTheTurbulentLawAboveTheCriticalDrop) {
  const double pcr = 1e5;
  for (double dp : {1e5, 1.5e5, 1e6, 9.9e6}) {
    EXPECT_EQ(servo::orificeRoot(dp, pcr), std::sqrt(dp)) << dp;
    EXPECT_EQ(servo::orificeRoot(-dp, pcr), -std::sqrt(dp)) << dp;
    EXPECT_EQ(servo::orificeRootSlope(dp, pcr), 0.5 / std::sqrt(dp)) << dp;
  }
}

TEST(ServoOrifice, IsC1AtTheCriticalDropAndThroughZero) {
  const double pcr = 1e5, d = 1e-4 * pcr;
  // Value and slope meet sqrt at p_cr from below (one-sided differences, O(d) accurate).
  const double below = servo::orificeRoot(pcr - d, pcr);
  const double exact = 0.5 / std::sqrt(pcr);
  EXPECT_NEAR(below, std::sqrt(pcr) - exact * d, 1e-3 * exact * d);
  const double left_slope = (servo::orificeRoot(pcr, pcr) - below) / d;
  const double right_slope = (servo::orificeRoot(pcr + d, pcr) - servo::orificeRoot(pcr, pcr)) / d;
  EXPECT_NEAR(left_slope / exact, 1.0, 1e-3);
  EXPECT_NEAR(right_slope / exact, 1.0, 1e-3);
  EXPECT_NEAR(servo::orificeRootSlope(pcr - 1e-9 * pcr, pcr) / exact, 1.0, 1e-8);
  // Odd through zero, with the laminar slope 5 / (4 sqrt(p_cr)) from both sides.
  EXPECT_EQ(servo::orificeRoot(0.0, pcr), 0.0);
  const double lam = 1.25 / std::sqrt(pcr), e = 1e-3;
  EXPECT_NEAR(servo::orificeRoot(e, pcr) / e / lam, 1.0, 1e-12);
  EXPECT_NEAR(servo::orificeRoot(-e, pcr) / -e / lam, 1.0, 1e-12);
  EXPECT_EQ(servo::orificeRootSlope(0.0, pcr), lam);
  // Increasing on the whole cubic.
  for (double r = -1.0; r < 1.0; r += 0.01) {
    EXPECT_LT(servo::orificeRoot(r * pcr, pcr), servo::orificeRoot((r + 0.01) * pcr, pcr));
  }
}

// ---------------------------------------------------------------- valve

TEST(ServoValve, LoadFlowAtFullOpeningIsTheLoadPressureLaw) {
  const SwingCylinderParams c;
  const ServoPlant plant(c, twoChamber());
  const SwingCylinder today(c);
  const double pr = plant.returnPressure(), ps = plant.supplyPressure();
  EXPECT_EQ(ps, pr + c.supply_pressure_Pa);
  for (double u : {c.u_max_V, -c.u_max_V, 0.7, -0.3}) {
    for (double pl : {-6e6, 0.0, 3e6, 9.5e6}) {
      ServoVector x = plant.initialState(0.0, 0.0, pl, 0.0);
      EXPECT_EQ(x(kPa) - x(kPb), pl);
      ServoTerms t;
      plant.derivative(x, u, 0.0, &t);
      // Q_L = (Q_A - Q_B)/2 for symmetric chambers; eq. 6 with P_s - P_r the pump's rise.
      const double ql = 0.5 * (t.valve.into_a - t.valve.into_b);
      // Equal but for rounding (sqrt(2) sqrt(d/2) against sqrt(d)): within 5 ulp.
      EXPECT_NEAR(ql, today.loadFlow(u, pl), 1e-15 * std::fabs(today.loadFlow(u, pl)))
          << u << " " << pl;
      // And with symmetric pressures the two flows are equal and opposite.
      EXPECT_NEAR(t.valve.into_a, -t.valve.into_b, 1e-15 * std::fabs(t.valve.into_a));
    }
  }
}

TEST(ServoValve, NoFlowInsideTheOverlapButTheNullLeakage) {
  const SwingCylinderParams c;
  ServoPlantParams s = twoChamber();
  s.valve.overlap_pa_V = s.valve.overlap_at_V = s.valve.overlap_pb_V = s.valve.overlap_bt_V = 0.2;
  s.valve.null_leakage_m3_s = 1e-6;  // 0.06 L/min
  const ServoPlant plant(c, s);
  const double ps = plant.supplyPressure(), pr = plant.returnPressure();
  const double g = 1e-6 / c.supply_pressure_Pa;
  const double pa = pr + 6.5e6, pb = pr + 2e6;
  ServoVector x = plant.initialState(0.0, 0.0, 0.0, 0.0);
  x(kPa) = pa;
  x(kPb) = pb;
  for (double u : {-0.199, -0.1, 0.0, 0.05, 0.199}) {
    ServoTerms t;
    plant.derivative(x, u, 0.0, &t);
    EXPECT_NEAR(t.valve.into_a, g * (ps - pa) - g * (pa - pr), 1e-21) << u;
    EXPECT_NEAR(t.valve.into_b, g * (ps - pb) - g * (pb - pr), 1e-21) << u;
  }
  // At null between equal pressures the supply-to-return leakage is Q_n.
  ServoVector mid = plant.initialState(0.0, 0.0, 0.0, 0.0);
  const double pm = mid(kPa);
  EXPECT_NEAR(2.0 * g * (ps - pm), 1e-6, 1e-20);
  // Past the overlap the P->A and B->T edges open by u - 0.2.
  ServoTerms t;
  plant.derivative(x, 0.25, 0.0, &t);
  const double k = std::sqrt(2.0) * c.valve_gain;
  EXPECT_NEAR(t.valve.into_a, k * 0.05 * std::sqrt(ps - pa) + g * (ps - pa) - g * (pa - pr),
              1e-15 * k * std::sqrt(ps));
  EXPECT_NEAR(t.valve.into_b, -k * 0.05 * std::sqrt(pb - pr) + g * (ps - pb) - g * (pb - pr),
              1e-15 * k * std::sqrt(ps));
}

TEST(ServoValve, NullBiasShiftsTheSpoolAndTheStrokeLimitsIt) {
  const SwingCylinderParams c;
  ServoPlantParams s = twoChamber();
  s.valve.null_bias_V = 0.125;
  s.valve.stroke_V = 1.0;
  const ServoPlant biased(c, s);
  const ServoPlant plain(c, twoChamber());
  ServoVector x = plain.initialState(0.0, 0.0, 1e6, 0.0);
  ServoTerms a, b;
  biased.derivative(x, 0.25, 0.0, &a);
  plain.derivative(x, 0.375, 0.0, &b);
  EXPECT_EQ(a.valve.into_a, b.valve.into_a);
  EXPECT_GT(a.valve.into_a, 0.0);
  biased.derivative(x, -0.125, 0.0, &a);
  EXPECT_EQ(a.valve.into_a, 0.0);  // zero-lapped edges all closed at the biased null
  biased.derivative(x, 1.5, 0.0, &a);
  plain.derivative(x, 1.0, 0.0, &b);
  EXPECT_EQ(a.valve.into_a, b.valve.into_a);  // 1.5 + 0.125 clipped to the 1 V stroke
}

TEST(ServoValve, SecondOrderSpoolStepResponse) {
  SwingCylinderParams c;
  ServoPlantParams s = twoChamber();
  s.valve.natural_frequency_rad_s = 600.0;
  s.valve.damping = 0.5;
  const ServoPlant plant(c, s);
  EXPECT_EQ(plant.spoolOrder(), 2);
  ServoVector x = plant.initialState(0.0, 0.0, 0.0, 0.0);
  const double h = 1e-6, t_end = 5e-3;
  x = run(
      plant, x, h, static_cast<long>(t_end / h), [](double) { return 1.0; }, zero);
  // x(t) = 1 - e^{-zeta w t} (cos(w_d t) + zeta/sqrt(1 - zeta^2) sin(w_d t)).
  const double w = 600.0, z = 0.5, wd = w * std::sqrt(1 - z * z);
  const double exact =
      1.0 - std::exp(-z * w * t_end) *
                (std::cos(wd * t_end) + z / std::sqrt(1 - z * z) * std::sin(wd * t_end));
  EXPECT_NEAR(x(kSpool), exact, 1e-9);
}

TEST(ServoValve, TheSpoolIsAStateOnlyWithItsOwnDynamics) {
  // Without a lag or a 2nd-order spool the valve follows u at once: the spool
  // slot is not a state and must read 0, whatever start is asked for (the
  // logs report it as the spool position).
  SwingCylinderParams c;
  c.valve_time_constant_s = 0.0;
  const ServoPlant instant(c, twoChamber());
  ASSERT_EQ(instant.spoolOrder(), 0);
  EXPECT_EQ(instant.initialState(0.0, 0.0, 0.0, 0.7)(kSpool), 0.0);
  c.valve_time_constant_s = 1e-3;
  const ServoPlant lag(c, twoChamber());
  ASSERT_EQ(lag.spoolOrder(), 1);
  EXPECT_EQ(lag.initialState(0.0, 0.0, 0.0, 0.7)(kSpool), 0.7);
}

// ---------------------------------------------------------------- oil

TEST(ServoOil, BulkModulusIsMinusVdpdVOfTheMixture) {
  servo::OilParams o;
  o.air_fraction = 0.01;
  o.air_reference_pressure_Pa = 1e5;
  const double beta = 1.5e9;
  // Isothermal (n = 1, the default's shortcut), adiabatic-like and a large index.
  for (const double n : {1.0, 1.2, 10.0}) {
    o.air_polytropic_index = n;
    for (double p : {2e5, 1e6, 8e6}) {
      // V(p) = (1 - eps) exp(-(p - p0)/beta) + eps (p0/p)^(1/n), per unit mixture volume at p0.
      const auto vol = [&](double q) {
        return (1 - 0.01) * std::exp(-(q - 1e5) / beta) + 0.01 * std::pow(1e5 / q, 1 / n);
      };
      const double d = 1e-4 * p;
      const double dvdp = (vol(p + d) - vol(p - d)) / (2 * d);
      EXPECT_NEAR(servo::airBulkModulus(o, beta, p) / (-vol(p) / dvdp), 1.0, 1e-6)
          << "n " << n << ", p " << p;
    }
  }
  o.air_fraction = 0.0;
  EXPECT_EQ(servo::airBulkModulus(o, beta, 3e6), beta);
  // Hose in series, weighted by its share: 1/beta = 1/beta_oil + (V_h/V)/beta_h.
  o.hose_volume_m3 = 2e-5;
  o.hose_bulk_modulus_Pa = 5e8;
  o.floor_width_Pa = 0.0;
  EXPECT_NEAR(servo::effectiveBulkModulus(o, beta, 3e6, 8e-5) / (1.0 / (1.0 / beta + 0.25 / 5e8)),
              1.0, 1e-14);
}

TEST(ServoOil, FloorFactorIsSmoothAndZeroBelowTheFloor) {
  servo::OilParams o;
  o.vapour_pressure_Pa = 2e3;
  o.floor_width_Pa = 5e4;
  EXPECT_EQ(servo::floorFactor(o, 1e3), 0.0);
  EXPECT_EQ(servo::floorFactor(o, 2e3), 0.0);
  EXPECT_EQ(servo::floorFactor(o, 5.2e4), 1.0);
  EXPECT_EQ(servo::floorFactor(o, 1e6), 1.0);
  EXPECT_NEAR(servo::floorFactor(o, 2e3 + 2.5e4), 0.5, 1e-15);
  // C1 at both ends: slope 6 u (1 - u)/w -> 0.
  const double d = 1.0;
  EXPECT_LT(servo::floorFactor(o, 2e3 + d) / d, 1e-8);
  EXPECT_LT((1.0 - servo::floorFactor(o, 5.2e4 - d)) / d, 1e-8);
}

TEST(ServoOil, PressureFloorIsNeverCrossed) {
  // The valve closed (overlapped), both chambers at the return pressure, and a
  // torque pulling the arm open against chamber A: A cavitates. Its pressure
  // must approach the floor and never pass it, at every RK4 step.
  const SwingCylinderParams c;
  ServoPlantParams s = twoChamber();
  s.valve.overlap_pa_V = s.valve.overlap_at_V = s.valve.overlap_pb_V = s.valve.overlap_bt_V = 0.2;
  const ServoPlant plant(c, s);
  ServoVector x = plant.initialState(0.0, 0.0, 0.0, 0.0);
  x(kPa) = x(kPb) = plant.returnPressure();
  double lowest = x(kPa);
  run(
      plant, x, 1e-5, 5000, zero, [](double) { return 60.0; },
      [&](double, const ServoVector& y) { lowest = std::min(lowest, y(kPa)); });
  EXPECT_GE(lowest, s.oil.vapour_pressure_Pa);
  EXPECT_LT(lowest, s.oil.vapour_pressure_Pa + 0.5 * s.oil.floor_width_Pa);  // it got there
}

// ---------------------------------------------------------------- balances

TEST(ServoChambers, MassBalancePerChamber) {
  // Each chamber: the integral of its net inflow (valve, leakage) equals its
  // volume change plus the integral of (V/beta_eff) dp/dt, with V and beta_eff
  // written here from their definitions. Every flow and oil feature on.
  SwingCylinderParams c;
  ServoPlantParams s = twoChamber();
  s.chambers.internal_leakage_m3_per_sPa = 2e-12;
  s.chambers.external_leakage_m3_per_sPa = 1e-12;
  s.valve.null_leakage_m3_s = 2e-6;
  s.valve.overlap_pa_V = 0.05;
  s.valve.overlap_at_V = -0.03;
  s.oil.air_fraction = 0.005;
  s.oil.hose_volume_m3 = 3e-5;
  s.friction.bristle_stiffness_N_per_m = 1e6;
  s.friction.coulomb_N = 80.0;
  const ServoPlant plant(c, s);
  const double pr = plant.returnPressure(), akt = c.ram_area_m2 * c.displacement_per_rad_m;
  const auto volA = [&](double th) { return 8e-5 + 3e-5 + akt * th; };
  const auto volB = [&](double th) { return 8e-5 + 3e-5 - akt * th; };
  const auto beta = [&](double p, double v) {
    const double a = 0.005 / 0.995, r = 1e5 / p, e = std::exp(-(p - 1e5) / c.bulk_modulus_Pa);
    const double b_air = (e + a * r) / (e / c.bulk_modulus_Pa + a * r / p);
    const double b = 1.0 / (1.0 / b_air + (3e-5 / v) / 1e9);
    const double u = std::clamp((p - 2e3) / 5e4, 0.0, 1.0);
    return u * u * (3 - 2 * u) * b;
  };
  // Augmented state: the plant, then for A and B the integral of the inflow
  // and the integral of V dp / beta.
  using V11 = Eigen::Matrix<double, 11, 1>;
  const auto u = [](double t) { return 0.6 * std::sin(2 * M_PI * 20 * t); };
  const auto tau = [](double t) { return 20.0 * std::cos(2 * M_PI * 7 * t); };
  const auto f = [&](double t, const V11& y) {
    const ServoVector x = y.head<7>();
    ServoTerms terms;
    const ServoVector dx = plant.derivative(x, u(t), tau(t), &terms);
    const double pa = x(kPa), pb = x(kPb);
    const double qi = 2e-12 * (pa - pb);
    V11 d;
    d.head<7>() = dx;
    d(7) = terms.valve.into_a - qi - 1e-12 * (pa - pr);
    d(8) = volA(x(kTheta)) * dx(kPa) / beta(pa, volA(x(kTheta)));
    d(9) = terms.valve.into_b + qi - 1e-12 * (pb - pr);
    d(10) = volB(x(kTheta)) * dx(kPb) / beta(pb, volB(x(kTheta)));
    return d;
  };
  V11 y = V11::Zero();
  y.head<7>() = plant.initialState(0.0, 0.0, 1e6, 0.0);
  const double h = 2e-6;
  for (int k = 0; k < 50000; ++k) y = rk4Step(f, k * h, y, h);  // 0.1 s
  const double dva = volA(y(kTheta)) - volA(0.0), dvb = volB(y(kTheta)) - volB(0.0);
  ASSERT_GT(std::fabs(dva), 1e-7);  // the arm moved
  EXPECT_NEAR(y(7), dva + y(8), 1e-9 * std::fabs(dva));
  EXPECT_NEAR(y(9), dvb + y(10), 1e-9 * std::fabs(dvb));
}

namespace {

// phi(p) = beta (e^x - 1 - x), x = (p - P_r)/beta: the oil's stored energy per
// unit volume for dp/dt = (beta/V)(Q - dV/dt), so that d(V phi)/dt =
// -(p - P_r) dV/dt + beta (e^x - 1) Q (docs/plant.md, energy).
double phi(double p, double pr, double beta) {
  const double x = (p - pr) / beta;
  return beta * (std::expm1(x) - x);
}

struct EnergyCase {
  SwingCylinderParams c;
  ServoPlantParams s = twoChamber();
  EnergyCase() {
    c.supply_pressure_Pa = 0.0;  // P_s = P_r: every edge leads to the return
    s.oil.floor_width_Pa = 0.0;
    s.stops.lower_rad = -0.3;
    s.stops.upper_rad = 0.3;
  }
  // I w^2/2 + (K_T/K_theta)(V_A phi_A + V_B phi_B + sigma_0 z^2/2) + k d^2/2.
  double energy(const ServoVector& x) const {
    const double akt = c.ram_area_m2 * c.displacement_per_rad_m, pr = s.return_pressure_Pa;
    const double va = s.chambers.dead_volume_a_m3 + akt * x(kTheta);
    const double vb = s.chambers.dead_volume_b_m3 - akt * x(kTheta);
    const double oil = va * phi(x(kPa), pr, c.bulk_modulus_Pa) +
                       vb * phi(x(kPb), pr, c.bulk_modulus_Pa) +
                       0.5 * s.friction.bristle_stiffness_N_per_m * x(kBristle) * x(kBristle);
    const double d = std::max({0.0, x(kTheta) - s.stops.upper_rad, s.stops.lower_rad - x(kTheta)});
    return 0.5 * c.inertia_kgm2 * x(kOmega) * x(kOmega) +
           c.torque_arm_m / c.displacement_per_rad_m * oil +
           0.5 * s.stops.stiffness_Nm_per_rad * d * d;
  }
};

}  // namespace

TEST(ServoEnergy, ConservedWithoutLossesAndTheValveClosed) {
  // The check of the energy function itself: no b, no leakage, no friction,
  // the zero-lapped valve at null: the oil and the inertia exchange energy.
  EnergyCase e;
  e.c.viscous_Nms_per_rad = 0.0;
  const ServoPlant plant(e.c, e.s);
  ServoVector x = plant.initialState(0.0, 1.0, 0.0, 0.0);
  x(kPa) = e.s.return_pressure_Pa + 2e6;
  const double e0 = e.energy(x);
  x = run(plant, x, 1e-6, 20000, zero, zero);
  EXPECT_NEAR(e.energy(x) / e0, 1.0, 1e-9);
  EXPECT_GT(std::fabs(x(kOmega) - 1.0), 0.1);
}

TEST(ServoEnergy, OrificesLeakageFrictionAndStopsOnlyDissipate) {
  EnergyCase e;
  e.c.viscous_Nms_per_rad = 2.0;
  e.s.chambers.internal_leakage_m3_per_sPa = 1e-12;
  e.s.chambers.external_leakage_m3_per_sPa = 5e-13;
  e.s.valve.overlap_pa_V = -0.02;  // underlapped: the edges leak at null
  e.s.valve.critical_drop_Pa = 2e5;
  e.s.friction.bristle_stiffness_N_per_m = 2e6;
  e.s.friction.bristle_damping_Ns_per_m = 0.0;  // passive for sigma_1 = 0 (docs/plant.md)
  e.s.friction.viscous_Ns_per_m = 50.0;
  e.s.friction.coulomb_N = 60.0;
  e.s.friction.stiction_excess_N = 30.0;
  e.s.friction.pressure_coefficient_N_per_Pa = 2e-6;
  e.s.stops.stiffness_Nm_per_rad = 2e3;
  e.s.stops.damping_Nms_per_rad = 5.0;
  const ServoPlant plant(e.c, e.s);
  ServoVector x = plant.initialState(0.305, 4.0, 0.0, 0.0);  // into the upper stop
  x(kPa) = e.s.return_pressure_Pa + 3e6;
  x(kPb) = e.s.return_pressure_Pa + 1e6;
  Series es{{e.energy(x)}};
  bool hit_stop = false;
  run(
      plant, x, 1e-6, 100000, [](double t) { return 0.5 * std::sin(2 * M_PI * 30 * t); }, zero,
      [&](double, const ServoVector& y) {
        es.v.push_back(e.energy(y));
        hit_stop = hit_stop || y(kTheta) > e.s.stops.upper_rad;
      });
  EXPECT_TRUE(hit_stop);
  EXPECT_LE(es.worstRise(), 1e-12);
  EXPECT_LT(es.v.back(), 0.5 * es.v.front());  // and it did dissipate
}

// ---------------------------------------------------------------- limits

TEST(ServoEquivalence, SymmetricSmallMotionIsTheLoadPressurePlant) {
  // V_A0 = V_B0 = V_t/2, no leakage, a small motion: beta (1/V_A + 1/V_B) =
  // (4 beta/V_t)(1 + O((A K_theta theta / V_0)^2)), and p_A + p_B stays at
  // P_s + P_r to first order, so the two models agree to O(A K_theta theta / V_0).
  const SwingCylinderParams c;
  ServoPlantParams s = twoChamber();
  s.chambers.dead_volume_a_m3 = s.chambers.dead_volume_b_m3 = 0.5 * c.total_volume_m3;
  s.stops.lower_rad = -0.02;
  s.stops.upper_rad = 0.02;
  s.valve.critical_drop_Pa = 1e3;
  const ServoPlant two(c, s);
  const SwingCylinder one(c);
  const auto u = [](double t) { return 0.005 * std::sin(2 * M_PI * 20 * t); };
  ServoVector x = two.initialState(0.0, 0.0, 0.0, 0.0);
  PlantVector y = PlantVector::Zero();
  const auto g = [&](double t, const PlantVector& v) {
    return toVector(one.derivative(fromVector(v), u(t), 0.0));
  };
  const double h = 1e-6;
  double worst_theta = 0.0, peak_theta = 0.0, worst_pl = 0.0, peak_pl = 0.0, peak_dv = 0.0;
  run(two, x, h, 100000, u, zero, [&](double t, const ServoVector& xs) {
    y = rk4Step(g, t - h, y, h);
    worst_theta = std::max(worst_theta, std::fabs(xs(kTheta) - y(0)));
    peak_theta = std::max(peak_theta, std::fabs(y(0)));
    worst_pl = std::max(worst_pl, std::fabs(xs(kPa) - xs(kPb) - y(2)));
    peak_pl = std::max(peak_pl, std::fabs(y(2)));
    peak_dv = std::max(peak_dv, std::fabs(c.ram_area_m2 * c.displacement_per_rad_m * y(0)));
  });
  const double eps = peak_dv / (0.5 * c.total_volume_m3);  // A K_theta theta / V_0
  ASSERT_GT(peak_theta, 1e-5);
  ASSERT_LT(eps, 0.01);
  EXPECT_LT(worst_theta, eps * peak_theta);
  EXPECT_LT(worst_pl, eps * peak_pl);
  RecordProperty("relative_theta_difference", std::to_string(worst_theta / peak_theta));
}

// ---------------------------------------------------------------- friction

TEST(ServoFriction, SteadySlidingIsTheStribeckCurve) {
  servo::LugreParams f;
  f.bristle_stiffness_N_per_m = 1e6;
  f.bristle_damping_Ns_per_m = 300.0;
  f.viscous_Ns_per_m = 400.0;
  f.coulomb_N = 70.0;
  f.stiction_excess_N = 40.0;
  f.stribeck_velocity_m_s = 0.005;
  f.pressure_coefficient_N_per_Pa = 3e-6;
  const double psum = 1.2e7;
  for (double v : {-0.05, -0.004, -1e-4, 2e-4, 0.003, 0.01, 0.08}) {
    // dz/dt = v - sigma_0 |v| z/g at constant v: z -> g sgn(v)/sigma_0.
    double z = 0.0;
    const double h = 0.05 * 70.0 / (1e6 * std::fabs(v));
    const auto dz = [&](double, double zz) { return servo::lugre(f, zz, v, psum).dz; };
    for (int k = 0; k < 2000; ++k) z = rk4Step(dz, 0.0, z, h);
    const double fc = 70.0 + 3e-6 * psum;
    const double stribeck =
        (fc + 40.0 * std::exp(-std::pow(v / 0.005, 2))) * (v > 0 ? 1 : -1) + 400.0 * v;
    EXPECT_NEAR(servo::lugre(f, z, v, psum).force, stribeck, 1e-9 * std::fabs(stribeck)) << v;
  }
}

namespace {

// Vented chambers (a large leakage across the piston), valve at null: only the
// seals can hold the arm against tau.
struct FrictionRig {
  SwingCylinderParams c;
  ServoPlantParams s = twoChamber();
  FrictionRig() {
    s.chambers.internal_leakage_m3_per_sPa = 1e-8;
    s.friction.bristle_stiffness_N_per_m = 1e7;
    s.friction.bristle_damping_Ns_per_m = 2e3;
    s.friction.coulomb_N = 100.0;
    s.friction.stiction_excess_N = 50.0;
    s.friction.stribeck_velocity_m_s = 0.01;
  }
  double breakAwayTorque() const {  // K_T F_s
    return c.torque_arm_m * (s.friction.coulomb_N + s.friction.stiction_excess_N);
  }
  // Pre-sliding under a force F < F_s, v << v_s (g = F_s): dz/dx = 1 - sigma_0 z/F_s
  // gives z(x) = (F_s/sigma_0)(1 - exp(-sigma_0 x/F_s)), so the piston comes to rest
  // at x = (F_s/sigma_0) ln(F_s/(F_s - F)) [m], here through K_theta [rad].
  double preSlidingBoundRad(double torque_Nm) const {
    const double fs = s.friction.coulomb_N + s.friction.stiction_excess_N;
    const double f = torque_Nm / c.torque_arm_m;
    return fs / s.friction.bristle_stiffness_N_per_m * std::log(fs / (fs - f)) /
           c.displacement_per_rad_m;
  }
};

}  // namespace

TEST(ServoFriction, ConstantTorqueBelowBreakAwayStaysInPreSliding) {
  const FrictionRig rig;
  const ServoPlant plant(rig.c, rig.s);
  const double tau = 0.9 * rig.breakAwayTorque();
  const ServoVector x0 = plant.initialState(0.0, 0.0, 0.0, 0.0);
  double worst = 0.0, worst_pl = 0.0;
  const ServoVector x = run(
      plant, x0, 1e-5, 1000000, zero, [&](double) { return tau; },
      [&](double, const ServoVector& y) {
        worst = std::max(worst, std::fabs(y(kTheta)));
        worst_pl = std::max(worst_pl, std::fabs(y(kPa) - y(kPb)));
      });  // 10 s
  // Within the pre-sliding bound plus 5 % over the 10 s, and most of it used
  // (the bristles did deflect), at rest at the end, and the vented oil held
  // (almost) nothing: |K_T A p_L| < 2 % of tau.
  const double bound = rig.preSlidingBoundRad(tau);
  EXPECT_LT(worst, 1.05 * bound);
  EXPECT_GT(std::fabs(x(kTheta)), 0.8 * bound);
  EXPECT_LT(std::fabs(x(kOmega)), 1e-6);
  EXPECT_LT(rig.c.torque_arm_m * rig.c.ram_area_m2 * worst_pl, 0.02 * tau);
  // No creep: the last 5 s add less than 1e-3 of the bound.
  const ServoVector x5 = run(plant, x0, 1e-5, 500000, zero, [&](double) { return tau; });
  EXPECT_LT(std::fabs(x(kTheta) - x5(kTheta)), 1e-3 * bound);
}

TEST(ServoFriction, BreaksAwayAboveTheStictionTorque) {
  const FrictionRig rig;
  const ServoPlant plant(rig.c, rig.s);
  const ServoVector x0 = plant.initialState(0.0, 0.0, 0.0, 0.0);
  const auto moved = [&](double factor) {
    const double tau = factor * rig.breakAwayTorque();
    return run(plant, x0, 1e-5, 1000000, zero, [&](double) { return tau; })(kTheta);  // 10 s
  };
  const double bound = rig.preSlidingBoundRad(0.97 * rig.breakAwayTorque());
  EXPECT_LT(std::fabs(moved(0.97)), 1.05 * bound);
  // Above: sliding at about (tau - K_T F_s)/b = 0.006 rad/s (the speed stays far
  // below v_s, so g ~ F_s), some 0.06 rad in 10 s: over ten times the bound.
  EXPECT_GT(std::fabs(moved(1.1)), 10.0 * bound);
}

TEST(ServoStops, PushNeverPull) {
  servo::EndStopParams s;
  s.lower_rad = -0.5;
  s.upper_rad = 0.5;
  s.stiffness_Nm_per_rad = 1e4;
  s.damping_Nms_per_rad = 100.0;
  EXPECT_EQ(servo::endStopTorque(s, 0.2, 5.0), 0.0);
  EXPECT_NEAR(servo::endStopTorque(s, 0.51, 0.5), -(1e4 * 0.01 + 100.0 * 0.5), 1e-9);
  EXPECT_NEAR(servo::endStopTorque(s, -0.51, -0.5), 1e4 * 0.01 + 100.0 * 0.5, 1e-9);
  // Leaving fast: k d + c d' < 0, and the stop does not pull.
  EXPECT_EQ(servo::endStopTorque(s, 0.51, -5.0), 0.0);
  EXPECT_EQ(servo::endStopTorque(s, -0.51, 5.0), 0.0);
}

// ---------------------------------------------------------------- integration

TEST(ServoRk4, FourthOrderWithEveryFeatureOn) {
  // A smooth stretch with every feature on: the arm moving into the upper stop
  // (contact throughout), the spool open past P->A's overlap, the seals
  // sliding one way, both pressures far from p_cr and the floor.
  SwingCylinderParams c;
  c.added_inertia_kgm2 = 0.01;
  c.link_mass_kg = 0.5;
  c.mass_centre_m = 0.1;
  c.quadratic_drag_Nms2 = 0.05;
  ServoPlantParams s = twoChamber();
  s.chambers.internal_leakage_m3_per_sPa = 1e-12;
  s.chambers.external_leakage_m3_per_sPa = 2e-13;
  s.valve.overlap_pa_V = 0.05;
  s.valve.overlap_at_V = 0.02;
  s.valve.overlap_pb_V = -0.01;
  s.valve.overlap_bt_V = 0.03;
  s.valve.null_bias_V = 0.02;
  s.valve.null_leakage_m3_s = 1e-6;
  s.valve.natural_frequency_rad_s = 800.0;
  s.friction.bristle_stiffness_N_per_m = 1e6;
  s.friction.bristle_damping_Ns_per_m = 500.0;
  s.friction.viscous_Ns_per_m = 100.0;
  s.friction.coulomb_N = 80.0;
  s.friction.stiction_excess_N = 20.0;
  s.friction.pressure_coefficient_N_per_Pa = 1e-6;
  s.stops.upper_rad = 0.3;
  s.stops.stiffness_Nm_per_rad = 2e3;
  s.stops.damping_Nms_per_rad = 2.0;
  s.oil.air_fraction = 0.003;
  s.oil.hose_volume_m3 = 2e-5;
  const ServoPlant plant(c, s);
  ServoVector x0 = plant.initialState(0.3002, 0.6, 2e6, 0.7);
  x0(kBristle) = 80.0 / 1e6;  // sliding already
  const auto u = [](double t) { return 0.8 + 0.1 * std::sin(2 * M_PI * 100 * t); };
  const auto tau = [](double t) { return 2.0 * std::cos(2 * M_PI * 50 * t); };
  const double t_end = 2e-3;
  const auto at = [&](double h, bool check) {
    return run(plant, x0, h, std::lround(t_end / h), u, tau, [&](double, const ServoVector& y) {
      if (!check) return;
      ASSERT_GT(y(kOmega), 0.0);                // sliding one way: |v| smooth
      ASSERT_GT(y(kTheta), s.stops.upper_rad);  // in contact throughout
      ASSERT_GT(y(kSpool) + 0.02, 0.05);        // P->A and B->T open, the others shut
      ASSERT_GT(plant.supplyPressure() - y(kPa), 1e6);
      ASSERT_GT(y(kPb) - plant.returnPressure(), 1e6);
    });
  };
  at(1e-6, true);
  const ServoVector a = at(4e-5, false), b = at(2e-5, false), d = at(1e-5, false);
  const ServoVector scale = (ServoVector() << 1e-3, 1.0, 1e6, 1e6, 1.0, 1e3, 1e-4).finished();
  const double e1 = ((a - b).array() / scale.array()).abs().maxCoeff();
  const double e2 = ((b - d).array() / scale.array()).abs().maxCoeff();
  ASSERT_GT(e2, 1e-12);  // above round-off
  EXPECT_NEAR(e1 / e2, 16.0, 3.0);
}

// ---------------------------------------------------------------- refusals

namespace {

Scenario twoChamberScenario() {
  Scenario sc;
  sc.servo = twoChamber();
  return sc;
}

std::string refusedKey(const Scenario& sc, std::string* message = nullptr) {
  try {
    validate(sc);
  } catch (const ConfigError& e) {
    if (message != nullptr) *message = e.what();
    return e.key();
  }
  return "";
}

}  // namespace

TEST(ServoValidate, DefaultsAreAcceptedAndTheLoadPressurePlantIgnoresTheNewKeys) {
  EXPECT_EQ(refusedKey(twoChamberScenario()), "");
  Scenario lp;
  lp.servo.chambers.dead_volume_a_m3 = 1e-7;  // would be refused by two_chamber
  EXPECT_EQ(refusedKey(lp), "");
}

TEST(ServoValidate, RefusesRelationsNamingTheKeys) {
  Scenario sc = twoChamberScenario();
  sc.servo.chambers.dead_volume_a_m3 = 3.552e-6;  // the paper's V_t/2: empties at -0.07 rad
  EXPECT_EQ(refusedKey(sc), "plant.chambers.dead_volume_a_m3");
  sc = twoChamberScenario();
  sc.servo.chambers.dead_volume_b_m3 = 5e-5;
  EXPECT_EQ(refusedKey(sc), "plant.chambers.dead_volume_b_m3");
  sc = twoChamberScenario();
  sc.initial.theta_rad = 1.2;
  EXPECT_EQ(refusedKey(sc), "plant.initial_angle_rad");
  sc = twoChamberScenario();
  sc.servo.stops.upper_rad = -1.5;
  EXPECT_EQ(refusedKey(sc), "plant.stops.upper_rad");
  sc = twoChamberScenario();
  sc.servo.valve.overlap_bt_V = 1.5;
  EXPECT_EQ(refusedKey(sc), "plant.valve.overlap_bt_V");
  sc = twoChamberScenario();
  sc.servo.valve.null_bias_V = sc.plant.u_max_V;  // a bias of the whole stroke: refused
  EXPECT_EQ(refusedKey(sc), "plant.valve.null_bias_V");
  sc.servo.valve.null_bias_V = std::nextafter(sc.plant.u_max_V, 0.0);
  EXPECT_EQ(refusedKey(sc), "");
  sc = twoChamberScenario();
  sc.servo.oil.vapour_pressure_Pa = 3e5;
  EXPECT_EQ(refusedKey(sc), "plant.oil.vapour_pressure_Pa");
  sc = twoChamberScenario();
  sc.servo.valve.natural_frequency_rad_s = 500.0;
  sc.plant.valve_time_constant_s = 1e-3;
  std::string msg;
  EXPECT_EQ(refusedKey(sc, &msg), "plant.valve.natural_frequency_rad_s");
  EXPECT_NE(msg.find("plant.valve_time_constant_s"), std::string::npos) << msg;
}

TEST(ServoValidate, RefusesAStepOutsideTheFastestModeNamingItsKeys) {
  // Each case makes one mode the fastest unstable one at its plant step (the
  // floor is softened first, so that it is not the one named).
  struct Case {
    std::function<void(Scenario&)> set;
    double step_s;
    std::string key;
  };
  const Case cases[] = {
      {[](Scenario& sc) { sc.servo.stops.stiffness_Nm_per_rad = 1e9; }, 2e-5,
       "plant.stops.stiffness_Nm_per_rad"},
      {[](Scenario& sc) { sc.servo.friction.bristle_stiffness_N_per_m = 1e9; }, 1e-5,
       "plant.friction.bristle_stiffness_N_per_m"},
      {[](Scenario& sc) { sc.servo.valve.natural_frequency_rad_s = 1e5; }, 5e-5,
       "plant.valve.natural_frequency_rad_s"},
      {[](Scenario& sc) { sc.servo.valve.critical_drop_Pa = 100.0; }, 1e-5,
       "plant.valve.critical_drop_Pa"},
      {[](Scenario& sc) { sc.servo.oil.floor_width_Pa = 100.0; }, 1e-5, "plant.oil.floor_width_Pa"},
  };
  for (const Case& c : cases) {
    Scenario sc = twoChamberScenario();
    sc.servo.oil.floor_width_Pa = 1.9e5;
    sc.simulation.plant_step_s = c.step_s;
    EXPECT_EQ(refusedKey(sc), "") << c.key;  // the baseline is accepted at that step
    c.set(sc);
    std::string msg;
    EXPECT_EQ(refusedKey(sc, &msg), "simulation.plant_step_s") << c.key;
    EXPECT_NE(msg.find(c.key), std::string::npos) << msg;
    // And a step small enough for that mode is accepted.
    sc.simulation.plant_step_s = 1e-9;
    sc.simulation.duration_s = 0.01;
    sc.simulation.window_start_s = 0.0;
    EXPECT_EQ(refusedKey(sc, &msg), "") << c.key << ": " << msg;
  }
}

TEST(ServoSimulator, RunsTheTwoChamberPlantAndShowsPLAsPaMinusPb) {
  Scenario sc = twoChamberScenario();
  sc.initial.p_load_Pa = 1e6;
  validate(sc);
  PlantSimulator sim(sc);
  const ServoVector x0 = sim.servoState();
  EXPECT_EQ(x0(kPa) - x0(kPb), 1e6);
  EXPECT_NEAR(x0(kPa) + x0(kPb), 2.0 * sc.servo.return_pressure_Pa + sc.plant.supply_pressure_Pa,
              1e-8);
  for (int k = 0; k < 200; ++k) sim.advance(0.3);
  const ServoVector x = sim.servoState();
  EXPECT_EQ(sim.state().p_load_Pa, x(kPa) - x(kPb));
  EXPECT_EQ(sim.state().theta_rad, x(kTheta));
  EXPECT_EQ(sim.measure().p_load_Pa, x(kPa) - x(kPb));  // ideal sensors
  EXPECT_GT(x(kTheta), 0.0);
}

// ---------------------------------------------------------------- sensors

TEST(ServoSensors, AbsentChamberSensorsReadNaNAndChangeNothingElse) {
  Scenario lp;  // the paper's plant
  PlantSimulator a(lp);
  EXPECT_TRUE(std::isnan(a.measure().p_A_Pa));
  EXPECT_TRUE(std::isnan(a.measure().p_B_Pa));
  Scenario tc = twoChamberScenario();
  PlantSimulator b(tc);
  b.advance(0.2);
  EXPECT_TRUE(std::isnan(b.measure().p_A_Pa));
  EXPECT_TRUE(std::isnan(b.measure().p_B_Pa));
  // Turning them on leaves theta and p_L's readings as they were.
  tc.sensors.chamber_a.enabled = tc.sensors.chamber_b.enabled = true;
  tc.sensors.chamber_a.noise_std_Pa = 1e4;
  PlantSimulator c(tc);
  c.advance(0.2);
  EXPECT_EQ(c.measure().theta_rad, b.measure().theta_rad);
  EXPECT_EQ(c.measure().p_load_Pa, b.measure().p_load_Pa);
}

TEST(ServoSensors, OffsetResolutionAndOwnNoiseStreams) {
  Scenario sc = twoChamberScenario();
  sc.sensors.chamber_a.enabled = sc.sensors.chamber_b.enabled = true;
  sc.sensors.chamber_a.offset_Pa = 2e4;
  sc.sensors.chamber_b.resolution_Pa = 1e3;
  validate(sc);
  PlantSimulator sim(sc);
  for (int k = 0; k < 10; ++k) sim.advance(0.4);
  const ServoVector x = sim.servoState();
  EXPECT_EQ(sim.measure().p_A_Pa, x(kPa) + 2e4);
  EXPECT_EQ(sim.measure().p_B_Pa, 1e3 * std::round(x(kPb) / 1e3));
  EXPECT_LE(std::fabs(sim.measure().p_B_Pa - x(kPb)), 500.0);
  // Noise: mean 0 and the stated std over 4000 samples (5 sigma bounds), and
  // B's stream is its own: A's seed does not change B's readings.
  sc.sensors.chamber_a = sc.sensors.chamber_b = ChamberSensorParams{};
  sc.sensors.chamber_a.enabled = sc.sensors.chamber_b.enabled = true;
  sc.sensors.chamber_a.noise_std_Pa = sc.sensors.chamber_b.noise_std_Pa = 5e3;
  Scenario other = sc;
  other.sensors.chamber_a.noise_seed = 77;
  PlantSimulator s1(sc), s2(other);
  double sum = 0.0, sum2 = 0.0, corr = 0.0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const double ea = s1.measure().p_A_Pa - s1.servoState()(kPa);
    const double eb = s1.measure().p_B_Pa - s1.servoState()(kPb);
    sum += ea;
    sum2 += ea * ea;
    corr += ea * eb;
    EXPECT_EQ(s1.measure().p_B_Pa, s2.measure().p_B_Pa);
    if (k < 3) {
      EXPECT_NE(s1.measure().p_A_Pa, s2.measure().p_A_Pa);
    }
    s1.advance(0.0);
    s2.advance(0.0);
  }
  EXPECT_LT(std::fabs(sum / n), 5.0 * 5e3 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum2 / n), 5e3, 5.0 * 5e3 / std::sqrt(2.0 * n));
  EXPECT_LT(std::fabs(corr / n), 5.0 * 5e3 * 5e3 / std::sqrt(n));  // A and B independent
}

TEST(ServoSensors, RefusedOnTheLoadPressurePlant) {
  Scenario sc;
  sc.sensors.chamber_b.enabled = true;
  EXPECT_EQ(refusedKey(sc), "sensors.chamber_b.enabled");
  Scenario a;  // each sensor on its own
  a.sensors.chamber_a.enabled = true;
  EXPECT_EQ(refusedKey(a), "sensors.chamber_a.enabled");
}

// ---------------------------------------------------------------- controllers

namespace {

Measurement chamberReading(double t, double theta, double pa, double pb, double p_load) {
  Measurement m;
  m.t_s = t;
  m.theta_rad = theta;
  m.p_load_Pa = p_load;
  m.p_A_Pa = pa;
  m.p_B_Pa = pb;
  return m;
}

}  // namespace

TEST(ServoControllers, FormTheLoadPressureFromTheChamberSensors) {
  // Every controller type: fed chamber readings and a wrong p_L reading, it
  // commands exactly what it commands when fed p_L = p_A - p_B alone.
  for (ControllerType type : kAllControllerTypes) {
    Scenario sc;
    sc.controller.type = type;
    auto with_chambers = makeController(sc).controller;
    auto plain = makeController(sc).controller;
    ReferenceSample r;
    for (int k = 0; k < 50; ++k) {
      const double t = k * 1e-4, th = 1e-3 * k, pa = 5.3e6 + 1e4 * k, pb = 4.9e6 - 3e3 * k;
      r.theta_rad = 0.002 * k;
      const ValveCommand a = with_chambers->step(chamberReading(t, th, pa, pb, -7e6), r);
      const ValveCommand b = plain->step(chamberReading(t, th, NAN, NAN, pa - pb), r);
      ASSERT_EQ(a.u_V, b.u_V) << controllerName(type) << " " << k;
      ASSERT_EQ(a.status, b.status) << controllerName(type) << " " << k;
    }
  }
}

TEST(ServoControllers, GuardChecksEachChamberSensor) {
  Scenario sc;
  auto c = makeController(sc).controller;
  ReferenceSample r;
  for (int k = 0; k < 5; ++k) c->step(chamberReading(k * 1e-4, 0.0, 5.3e6, 5.1e6, 0.0), r);
  // p_B fails (NaN) while p_A is good: a fault, the valve centred.
  const ValveCommand f = c->step(chamberReading(5e-4, 0.0, 5.3e6, NAN, 0.0), r);
  EXPECT_NE(f.status & kFaultNonFinite, 0u);
  EXPECT_NE(f.status & kStatusSafeState, 0u);
  EXPECT_EQ(f.u_V, 0.0);
  const ValveCommand g = c->step(chamberReading(6e-4, 0.0, INFINITY, 5.1e6, 0.0), r);
  EXPECT_NE(g.status & kFaultNonFinite, 0u);
}

TEST(ServoControllers, GuardFaultsOneBadChamberSensorEvenWithAGoodLoadReading) {
  MeasurementGuard guard(GuardParams{}, 1e-4);
  const ReferenceSample r;
  EXPECT_EQ(guard.check(chamberReading(0.0, 0.0, 5.3e6, 5.1e6, 2e5), r).status & kFaultNonFinite,
            0u);
  EXPECT_NE(guard.check(chamberReading(1e-4, 0.0, 5.3e6, NAN, 2e5), r).status & kFaultNonFinite,
            0u);
  EXPECT_NE(
      guard.check(chamberReading(2e-4, 0.0, -INFINITY, 5.1e6, 2e5), r).status & kFaultNonFinite,
      0u);
  // Without chamber sensors (both NaN) nothing changes.
  MeasurementGuard plain(GuardParams{}, 1e-4);
  EXPECT_EQ(plain.check(chamberReading(0.0, 0.0, NAN, NAN, 2e5), r).status, 0u);
}

TEST(ServoConfig, TheExampleScenarioLoadsAndStatesItsHydraulicFrequency) {
  const Scenario sc = loadScenarioFile(HYDROARC_SOURCE_DIR "/configs/plant/two_chamber.toml");
  ASSERT_TRUE(sc.servo.twoChamber());
  validate(sc);
  EXPECT_TRUE(sc.sensors.chamber_a.enabled && sc.sensors.chamber_b.enabled);
  // The file's comment: w_h ~ 1.1e3 rad/s at theta = 0, from the oil and the hoses in series.
  const SwingCylinderParams& c = sc.plant;
  const double v = sc.servo.chambers.dead_volume_a_m3 + sc.servo.oil.hose_volume_m3;
  const double beta = servo::effectiveBulkModulus(sc.servo.oil, c.bulk_modulus_Pa, 5.3e6, v);
  const double wh = std::sqrt(c.torque_arm_m * c.ram_area_m2 * c.ram_area_m2 *
                              c.displacement_per_rad_m * beta * (2.0 / v) / c.inertia_kgm2);
  EXPECT_NEAR(wh, 1.1e3, 0.05e3);
}

TEST(ServoSimulator, ClosedLoopOnSymmetricPaperChambersIsThePaperRun) {
  // The paper's NNARC closed loop, small reference: the two-chamber plant with V_A0 = V_B0 =
  // V_t/2, no leakage, no floor tracks as the load-pressure plant does (the limit above, end to
  // end through the simulator, the sensors and the controller): RMS within 1 %.
  Scenario lp;
  lp.reference.amplitude_rad = 0.02;
  lp.simulation.duration_s = 2.0;
  lp.simulation.window_start_s = 1.0;
  lp.simulation.plant_step_s = 5e-6;  // the paper chambers' laminar mode needs < 9.4e-6 s
  Scenario tc = lp;
  tc.servo = twoChamber();
  tc.servo.chambers.dead_volume_a_m3 = tc.servo.chambers.dead_volume_b_m3 =
      0.5 * tc.plant.total_volume_m3;
  tc.servo.chambers.min_volume_m3 = 1e-6;
  tc.servo.stops.lower_rad = -0.05;
  tc.servo.stops.upper_rad = 0.05;
  tc.servo.oil.floor_width_Pa = 0.0;
  validate(tc);
  const RunSummary a = simulateSummary(lp), b = simulateSummary(tc);
  ASSERT_EQ(b.non_finite_values, 0);
  EXPECT_GT(a.rms_error_rad, 0.0);
  EXPECT_NEAR(b.rms_error_rad / a.rms_error_rad, 1.0, 0.01);
  EXPECT_EQ(b.saturated_fraction, a.saturated_fraction);
}

namespace {

// The faster root of lambda^2 + a lambda + b (the upper one of a complex pair).
std::complex<double> rootOf(double a, double b) {
  const double d = 0.25 * a * a - b;
  return d >= 0.0 ? std::complex<double>(-0.5 * a - std::sqrt(d), 0.0)
                  : std::complex<double>(-0.5 * a, std::sqrt(-d));
}

std::complex<double> modeNamed(const std::vector<NamedMode>& modes, const std::string& name) {
  for (const NamedMode& m : modes)
    if (m.name == name) return m.lambda;
  ADD_FAILURE() << "no mode '" << name << "'";
  return {};
}

}  // namespace

// Every fast mode of the stable-step check against its closed form (docs/plant.md,
// "Stable step"), written out here, on a plant where every term of every mode is
// non-zero and the two chambers differ: added inertia, asymmetric dead volumes,
// overlaps and stops, leakage, hoses, friction, stops, a 2nd-order spool, the floor.
TEST(ServoModes, EachModeIsItsClosedForm) {
  SwingCylinderParams c;
  c.added_inertia_kgm2 = 0.01;
  ServoPlantParams s;
  s.model = PlantModelType::kTwoChamber;
  s.chambers.dead_volume_a_m3 = 6e-5;
  s.chambers.dead_volume_b_m3 = 9e-5;
  s.chambers.internal_leakage_m3_per_sPa = 2e-12;
  s.chambers.external_leakage_m3_per_sPa = 1e-12;
  s.oil.hose_volume_m3 = 1e-5;
  s.stops.lower_rad = -0.6;
  s.stops.upper_rad = 0.8;
  s.stops.stiffness_Nm_per_rad = 1e5;
  s.stops.damping_Nms_per_rad = 30.0;
  s.valve.overlap_pa_V = 0.05;
  s.valve.overlap_at_V = -0.02;
  s.valve.overlap_pb_V = 0.01;
  s.valve.overlap_bt_V = 0.03;
  s.valve.null_leakage_m3_s = 1e-6;
  s.valve.critical_drop_Pa = 2e5;
  s.valve.natural_frequency_rad_s = 600.0;
  s.valve.damping = 0.6;
  s.friction.bristle_stiffness_N_per_m = 1e6;
  s.friction.bristle_damping_Ns_per_m = 300.0;
  s.friction.viscous_Ns_per_m = 50.0;
  s.friction.coulomb_N = 80.0;
  const std::vector<NamedMode> modes = servoPlantModes(c, s);

  const double I = 0.022 + 0.01, akt = c.ram_area_m2 * c.displacement_per_rad_m;
  const double va0 = 6e-5 + 1e-5, vb0 = 9e-5 + 1e-5;
  const double va_min = va0 + akt * (-0.6), vb_min = vb0 - akt * 0.8;
  const double inv_lo = 1.0 / (va0 - 0.6 * akt) + 1.0 / (vb0 + 0.6 * akt);
  const double inv_hi = 1.0 / (va0 + 0.8 * akt) + 1.0 / (vb0 - 0.8 * akt);
  const double stiff = c.bulk_modulus_Pa * std::max(inv_lo, inv_hi);
  const double rel = 1e-12;
  const auto near = [&](std::complex<double> got, std::complex<double> want, const char* what) {
    EXPECT_NEAR(got.real(), want.real(), rel * std::abs(want)) << what;
    EXPECT_NEAR(got.imag(), want.imag(), rel * std::abs(want)) << what;
  };
  {  // hydraulic: [w, p_L] with the stiffest chambers, K_c at full opening and P_s/3
    const double kc = c.valve_gain * c.u_max_V / (2.0 * std::sqrt(c.supply_pressure_Pa / 3.0));
    const double m11 =
        -(c.viscous_Nms_per_rad + c.torque_arm_m * 50.0 * c.displacement_per_rad_m) / I;
    const double m12 = c.torque_arm_m * c.ram_area_m2 / I, m21 = -stiff * akt;
    const double m22 = -stiff * (2e-12 + 0.5 * 1e-12 + kc);
    near(modeNamed(modes, "hydraulic"), rootOf(-(m11 + m22), m11 * m22 - m12 * m21), "hydraulic");
  }
  {  // laminar orifice: each chamber alone, both its edges at their widest, slope 5/(4 sqrt p_cr)
    const double k = std::sqrt(2.0) * c.valve_gain * 1.25 / std::sqrt(2e5);
    const double stroke = c.u_max_V, g = 1e-6 / c.supply_pressure_Pa;
    // A: P->A opens for x > 0.05, A->T for -x > -0.02 (underlapped); at x = +-stroke.
    const double open_a = std::max((stroke - 0.05) + 0.0, 0.0 + (stroke + 0.02));
    const double open_b = std::max((stroke - 0.03) + 0.0, 0.0 + (stroke - 0.01));
    const double ga = k * open_a + 2.0 * g + 2e-12 + 1e-12;
    const double gb = k * open_b + 2.0 * g + 2e-12 + 1e-12;
    const double lam =
        -c.bulk_modulus_Pa * std::max(ga / va_min + 2e-12 / vb_min, gb / vb_min + 2e-12 / va_min);
    near(modeNamed(modes, "laminar orifice"), {lam, 0.0}, "laminar orifice");
  }
  const double v_max = c.valve_gain * c.u_max_V * std::sqrt(c.supply_pressure_Pa) / c.ram_area_m2;
  near(modeNamed(modes, "bristle (sliding)"), {-1e6 * v_max / 80.0, 0.0}, "bristle (sliding)");
  const double kk = c.torque_arm_m * c.displacement_per_rad_m;
  near(modeNamed(modes, "bristle (pre-sliding)"),
       rootOf((c.viscous_Nms_per_rad + kk * (300.0 + 50.0)) / I, kk * 1e6 / I), "pre-sliding");
  near(modeNamed(modes, "end stop"), rootOf((c.viscous_Nms_per_rad + 30.0) / I, 1e5 / I), "stop");
  near(modeNamed(modes, "spool"), rootOf(2.0 * 0.6 * 600.0, 600.0 * 600.0), "spool");
  {  // floor: slope 3/2 per width x beta / V_min x the largest draining flow
    const double ps = s.return_pressure_Pa + c.supply_pressure_Pa;
    const double q =
        akt * v_max / c.displacement_per_rad_m + 2e-12 * (ps - s.oil.vapour_pressure_Pa);
    near(modeNamed(modes, "pressure floor"),
         {-1.5 / s.oil.floor_width_Pa * c.bulk_modulus_Pa / std::min(va_min, vb_min) * q, 0.0},
         "pressure floor");
  }
  // A first-order lag instead of the 2nd-order spool: its own mode, and no spool mode.
  s.valve.natural_frequency_rad_s = 0.0;
  c.valve_time_constant_s = 2e-3;
  const std::vector<NamedMode> lag = servoPlantModes(c, s);
  near(modeNamed(lag, "spool lag"), {-500.0, 0.0}, "spool lag");
  for (const NamedMode& m : lag) EXPECT_NE(m.name, "spool");
}

TEST(ServoModes, TheLaminarModeIsTheFasterChambersWhicheverItIs) {
  // The laminar mode takes the larger of chamber A's and B's rates: each
  // chamber's branch is checked where it is the larger one (mirrored plants).
  SwingCylinderParams c;
  const double akt = c.ram_area_m2 * c.displacement_per_rad_m;
  const double k = std::sqrt(2.0) * c.valve_gain * 1.25 / std::sqrt(2e5);
  const double stroke = c.u_max_V;
  for (const bool small_b : {false, true}) {
    ServoPlantParams s;
    s.model = PlantModelType::kTwoChamber;
    s.chambers.dead_volume_a_m3 = small_b ? 9e-5 : 3e-5;
    s.chambers.dead_volume_b_m3 = small_b ? 3e-5 : 9e-5;
    s.stops.lower_rad = -0.5;
    s.stops.upper_rad = 0.5;
    // Each chamber's edges overlapped, the small chamber's least (its opening the widest).
    s.valve.overlap_pa_V = small_b ? 0.2 : 0.05;
    s.valve.overlap_bt_V = small_b ? 0.05 : 0.2;
    s.valve.overlap_at_V = 0.3;
    s.valve.overlap_pb_V = 0.3;
    s.valve.critical_drop_Pa = 2e5;
    const double va_min = s.chambers.dead_volume_a_m3 - 0.5 * akt;
    const double vb_min = s.chambers.dead_volume_b_m3 - 0.5 * akt;
    // Each chamber's opening at its widest: one edge at +stroke, the other at -stroke.
    const double ga = k * std::max(stroke - s.valve.overlap_pa_V, stroke - s.valve.overlap_at_V);
    const double gb = k * std::max(stroke - s.valve.overlap_bt_V, stroke - s.valve.overlap_pb_V);
    const double rate_a = ga / va_min, rate_b = gb / vb_min;
    ASSERT_EQ(small_b, rate_b > rate_a);
    const std::complex<double> got = modeNamed(servoPlantModes(c, s), "laminar orifice");
    EXPECT_NEAR(got.real(), -c.bulk_modulus_Pa * std::max(rate_a, rate_b),
                1e-12 * c.bulk_modulus_Pa * std::max(rate_a, rate_b))
        << (small_b ? "B" : "A");
  }
}
