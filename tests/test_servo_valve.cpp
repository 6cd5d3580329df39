// The two-chamber servo plant (plant.model = two_chamber) against mathematics, its
// valve and its oil: the orifice law against sqrt and its C1 joins, the valve's load
// flow against the paper's eq. 6 at full opening, overlap and null leakage, the null
// bias and the stroke, the spool's step response, the oil's modulus against its
// definition, the floor factor and the pressure floor. Equations: docs/plant.md.
#include <gtest/gtest.h>

#include <cmath>

#include "hydroarc/model/servo/servo_plant.hpp"
#include "servo_support.hpp"

using namespace hydroarc;
using namespace hydroarc::servo_index;
using namespace hydroarc::servo_test;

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
