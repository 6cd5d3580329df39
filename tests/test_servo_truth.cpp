// The two-chamber plant's true terms of eq. 10 (ServoPlant::semiStrictTerms, PlantSimulator::
// truth(); docs/plant.md, "True terms") against mathematics: in the symmetric limit they are
// the load-pressure plant's (exactly at theta = 0, with Merritt's C_tp = C_i + C_e/2 for the
// leakage; off centre b3 rises by 1/(1 - eps^2) in closed form), the identities dx3/dt = f3 + b3 q
// and dw/dt = f2 + b2 x3 + d2 hold against the model's derivative at random states and against
// a central difference of an RK4 trajectory; the inlined RK4 step (specialised or generic) has
// the bits of rk4Step, and its shortcuts those of their formulas; the liquid term's series and
// the Stribeck term's inline exp are exp within an ulp.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "hydroarc/model/servo/servo_plant.hpp"
#include "hydroarc/sim/plant_simulator.hpp"
#include "hydroarc/sim/rk4.hpp"
#include "hydroarc/sim/scenario.hpp"

using namespace hydroarc;
using namespace hydroarc::servo_index;

namespace {

constexpr double kScale = 5e6;  // S_c [Pa], the paper's

// The paper's cylinder split into two equal chambers V_t/2, no leakage, air, hose,
// overlap or floor: the two-chamber model's symmetric limit.
ServoPlantParams symmetric(const SwingCylinderParams& c) {
  ServoPlantParams s;
  s.model = PlantModelType::kTwoChamber;
  s.chambers.dead_volume_a_m3 = 0.5 * c.total_volume_m3;
  s.chambers.dead_volume_b_m3 = 0.5 * c.total_volume_m3;
  s.chambers.min_volume_m3 = 1e-7;
  s.oil.floor_width_Pa = 0.0;
  return s;
}

// Every feature on (the values of tests/python/test_servo_scipy.py), with the arm's effects.
void everyFeature(SwingCylinderParams& c, ServoPlantParams& s) {
  c.added_inertia_kgm2 = 0.01;
  c.added_inertia_variation_kgm2 = 0.004;
  c.link_mass_kg = 0.5;
  c.mass_centre_m = 0.1;
  c.quadratic_drag_Nms2 = 0.05;
  s.model = PlantModelType::kTwoChamber;
  s.return_pressure_Pa = 3e5;
  s.chambers.dead_volume_a_m3 = 6e-5;
  s.chambers.dead_volume_b_m3 = 7e-5;
  s.chambers.internal_leakage_m3_per_sPa = 1e-12;
  s.chambers.external_leakage_m3_per_sPa = 2e-13;
  s.valve.overlap_pa_V = 0.02;
  s.valve.overlap_at_V = -0.01;
  s.valve.overlap_pb_V = 0.03;
  s.valve.null_bias_V = 0.01;
  s.valve.null_leakage_m3_s = 2e-6;
  s.valve.natural_frequency_rad_s = 900.0;
  s.valve.damping = 0.6;
  s.friction.bristle_stiffness_N_per_m = 1e6;
  s.friction.bristle_damping_Ns_per_m = 300.0;
  s.friction.viscous_Ns_per_m = 200.0;
  s.friction.coulomb_N = 60.0;
  s.friction.pressure_coefficient_N_per_Pa = 1e-6;
  s.friction.stiction_excess_N = 25.0;
  s.friction.stribeck_velocity_m_s = 0.005;
  s.stops.lower_rad = -0.3;
  s.stops.upper_rad = 0.3;
  s.stops.stiffness_Nm_per_rad = 3e3;
  s.stops.damping_Nms_per_rad = 5.0;
  s.oil.air_fraction = 0.004;
  s.oil.air_polytropic_index = 1.2;
  s.oil.hose_volume_m3 = 2e-5;
  s.oil.hose_bulk_modulus_Pa = 8e8;
}

// A random state of the every-feature plant: anywhere between the stops (and a little past
// them, in contact), pressures over the whole range between return and supply (the floor and
// p_cr included), the spool over its stroke.
ServoVector randomState(std::mt19937_64& rng, const ServoPlant& plant) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double ps = plant.supplyPressure();
  ServoVector x;
  x(kTheta) = -0.32 + 0.64 * unit(rng);
  x(kOmega) = -2.0 + 4.0 * unit(rng);
  x(kPa) = 1e4 + (ps + 2e5) * unit(rng);
  x(kPb) = 1e4 + (ps + 2e5) * unit(rng);
  x(kSpool) = -1.6 + 3.2 * unit(rng);
  x(kSpoolRate) = -200.0 + 400.0 * unit(rng);
  x(kBristle) = (-1.0 + 2.0 * unit(rng)) * 1e-4;
  return x;
}

double rel(double a, double b) {
  return std::fabs(a - b) / std::fabs(b);
}

}  // namespace

TEST(ServoTruth, SymmetricCentredPlantHasTheLoadPressureTerms) {
  // V_A = V_B = V_t/2 at theta = 0: a = b = 2 beta/V_t, so b3 = 4 beta/(V_t S_c) and
  // f3 = -b3 A K_theta w, the paper's; f2, b2, d2 are the mechanics', the same formulas. The
  // bound is rounding: a few operations, 1e-14 relative.
  const SwingCylinderParams c;
  const ServoPlant servo(c, symmetric(c));
  const SwingCylinder lp(c);
  for (double w : {-0.7, 0.0, 0.3}) {
    for (double pl : {-4e6, 0.0, 2.5e6}) {
      const SemiStrictTerms t =
          servo.semiStrictTerms(servo.initialState(0.0, w, pl, 0.0), 30.0, kScale);
      const SemiStrictTerms r = lp.semiStrictTerms(PlantState{0.0, w, pl, 0.0}, 30.0, kScale);
      EXPECT_LT(rel(t.b3, r.b3), 1e-14) << w << " " << pl;
      EXPECT_LT(rel(t.b2, r.b2), 1e-14);
      EXPECT_LT(rel(t.d2, r.d2), 1e-14);
      if (w != 0.0) {
        EXPECT_LT(rel(t.f3, r.f3), 1e-14);
        EXPECT_LT(rel(t.f2, r.f2), 1e-14);
      } else {
        EXPECT_EQ(t.f3, 0.0);
        EXPECT_EQ(t.f2, 0.0);
      }
    }
  }
}

TEST(ServoTruth, SymmetricLeakageIsMerrittsTotalCoefficient) {
  // With leakage, f3 = -b3 (A K_theta w + (C_i + C_e/2) p_L): the load-pressure plant's with
  // C_m = C_tp = C_i + C_e/2 (Merritt 1967, the total leakage coefficient), for any mean
  // pressure (the external leaks' P_r terms cancel between equal chambers).
  SwingCylinderParams c;
  ServoPlantParams s = symmetric(c);
  s.chambers.internal_leakage_m3_per_sPa = 3e-12;
  s.chambers.external_leakage_m3_per_sPa = 1e-12;
  c.leakage_m3_per_sPa = 3e-12 + 0.5e-12;
  const ServoPlant servo(c, s);
  const SwingCylinder lp(c);
  for (double pl : {-4e6, 1e6, 6e6}) {
    ServoVector x = servo.initialState(0.0, 0.4, pl, 0.0);
    x(kPa) += 7e5;  // a mean pressure off the mid pressure
    x(kPb) += 7e5;
    const SemiStrictTerms t = servo.semiStrictTerms(x, 0.0, kScale);
    const SemiStrictTerms r = lp.semiStrictTerms(PlantState{0.0, 0.4, pl, 0.0}, 0.0, kScale);
    EXPECT_LT(rel(t.b3, r.b3), 1e-14) << pl;
    EXPECT_LT(rel(t.f3, r.f3), 1e-12) << pl;  // two leak terms of 1e-2 the kinematic one
  }
}

TEST(ServoTruth, OffCentreB3RisesAsItsClosedForm) {
  // V_A,B = V_0 (1 +- eps), eps = A K_theta theta / V_0: a + b = (beta/V_0)(2/(1 - eps^2)),
  // so b3 = 4 beta/(V_t S_c) / (1 - eps^2), the load-pressure b3 only to O(eps^2).
  const SwingCylinderParams c;
  const ServoPlant servo(c, symmetric(c));
  const SwingCylinder lp(c);
  const double v0 = 0.5 * c.total_volume_m3;
  const double b3_lp = lp.semiStrictTerms(PlantState{}, 0.0, kScale).b3;
  for (double theta : {-0.05, 0.01, 0.06}) {  // eps up to 0.84: V_B = 0.16 V_0
    const double eps = c.ram_area_m2 * c.displacement_per_rad_m * theta / v0;
    const SemiStrictTerms t =
        servo.semiStrictTerms(servo.initialState(theta, 0.0, 0.0, 0.0), 0.0, kScale);
    EXPECT_LT(rel(t.b3, b3_lp / (1.0 - eps * eps)), 1e-13) << theta;
    EXPECT_GT(t.b3, b3_lp);
  }
}

TEST(ServoTruth, TermsAddUpToTheModelsDerivativeAtRandomStates) {
  // dx3/dt = f3 + b3 q and dw/dt = f2 + b2 x3 + d2 at 2000 random states of the plant with
  // every feature on (air, hose, floor, leakage, overlap, bias, null leakage, spool, LuGre,
  // stops, arm effects), against derivative(): the decomposition drops and double-counts
  // nothing. Bound: rounding relative to the largest of the summed terms, 1e-12.
  SwingCylinderParams c;
  ServoPlantParams s;
  everyFeature(c, s);
  const ServoPlant plant(c, s);
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> cmd(-1.5, 1.5);
  for (int i = 0; i < 2000; ++i) {
    const ServoVector x = randomState(rng, plant);
    const double u = cmd(rng), tau = 10.0 * cmd(rng);
    const ServoVector dx = plant.derivative(x, u, tau);
    const SemiStrictTerms t = plant.semiStrictTerms(x, tau, kScale);
    const double q = plant.loadFlow(x, u);
    const double dx3 = (dx(kPa) - dx(kPb)) / kScale;
    const double size3 = std::fabs(t.f3) + std::fabs(t.b3 * q) + std::fabs(dx(kPa) / kScale) +
                         std::fabs(dx(kPb) / kScale);
    ASSERT_LE(std::fabs(t.f3 + t.b3 * q - dx3), 1e-12 * size3) << i;
    const double x3 = (x(kPa) - x(kPb)) / kScale;
    const double size2 = std::fabs(t.f2) + std::fabs(t.b2 * x3) + std::fabs(t.d2);
    ASSERT_LE(std::fabs(t.f2 + t.b2 * x3 + t.d2 - dx(kOmega)), 1e-12 * size2) << i;
  }
}

TEST(ServoTruth, TermsMatchACentralDifferenceOfTheTrajectory) {
  // Along the trajectory with the command held, (p_L(t + d) - p_L(t - d))/(2 d) =
  // S_c (f3 + b3 q) + O(d^2) and likewise for w: the terms describe the motion, not only the
  // code's own derivative. One RK4 step of d = 1e-8 s each way (local error O(d^5)); the
  // difference's error d^2/6 |p'''| is below 1e-5 of the rate for modes slower than 1e-6 s,
  // rounding ulp(p)/(2 d) ~ 0.1 Pa/s. States with a kink inside +-d (an edge opening, the
  // laminar join, a stop's contact, the floor, v = 0 in LuGre) are skipped, being few.
  SwingCylinderParams c;
  ServoPlantParams s;
  everyFeature(c, s);
  const ServoPlant plant(c, s);
  const double u = 0.6, tau = 3.0, d = 1e-8;
  const auto f = [&](double, const ServoVector& y) { return plant.derivative(y, u, tau); };
  const auto g = [&](double t, const ServoVector& y) { return ServoVector(-f(t, y)); };
  std::mt19937_64 rng(7);
  int checked = 0;
  for (int i = 0; i < 200; ++i) {
    const ServoVector x = randomState(rng, plant);
    const ServoVector fwd = rk4Step(f, 0.0, x, d), back = rk4Step(g, 0.0, x, d);  // t +- d
    const ServoVector mid = f(0.0, x), df = f(0.0, fwd), db = f(0.0, back);
    const auto smooth = [&](int j) {
      return std::fabs(df(j) - 2.0 * mid(j) + db(j)) <= 1e-4 * std::fabs(mid(j)) + 1e-9;
    };
    if (!smooth(kPa) || !smooth(kPb) || !smooth(kOmega)) continue;
    ++checked;
    const SemiStrictTerms t = plant.semiStrictTerms(x, tau, kScale);
    const double flow = kScale * t.b3 * plant.loadFlow(x, u);
    const double rate3 = kScale * t.f3 + flow;
    const double fd3 = ((fwd(kPa) - fwd(kPb)) - (back(kPa) - back(kPb))) / (2.0 * d);
    const double size3 = std::fabs(kScale * t.f3) + std::fabs(flow);
    EXPECT_LE(std::fabs(fd3 - rate3), 1e-5 * size3 + 10.0) << i << " " << rate3;
    const double x3 = (x(kPa) - x(kPb)) / kScale;
    const double rate2 = t.f2 + t.b2 * x3 + t.d2;
    const double fd2 = (fwd(kOmega) - back(kOmega)) / (2.0 * d);
    const double size2 = std::fabs(t.f2) + std::fabs(t.b2 * x3) + std::fabs(t.d2);
    EXPECT_LE(std::fabs(fd2 - rate2), 1e-5 * size2 + 1e-6) << i << " " << rate2;
  }
  EXPECT_GE(checked, 150);
}

TEST(ServoTruth, PlantSimulatorLogsTheTwoChamberTerms) {
  // truth() on the two-chamber plant is semiStrictTerms of its state (not the load-pressure
  // model's V_t and beta): with chambers of 8e-5 m^3 b3 is 2 beta/(V_0 S_c), far below the
  // paper's 4 beta/(V_t S_c).
  Scenario sc;
  sc.servo.model = PlantModelType::kTwoChamber;
  PlantSimulator sim(sc);
  for (int k = 0; k < 50; ++k) sim.advance(0.3);
  const ServoPlant plant(sc.plant, sc.servo);
  const SemiStrictTerms want = plant.semiStrictTerms(sim.servoState(), sim.disturbanceTorque(),
                                                     sc.controller.nominal.pressure_scale_Pa);
  const SemiStrictTerms got = sim.truth();
  EXPECT_EQ(got.b3, want.b3);
  EXPECT_EQ(got.f3, want.f3);
  EXPECT_EQ(got.f2, want.f2);
  EXPECT_EQ(got.b2, want.b2);
  EXPECT_EQ(got.d2, want.d2);
  EXPECT_LT(got.b3, 0.2 * 4.0 * sc.plant.bulk_modulus_Pa /
                        (sc.plant.total_volume_m3 * sc.controller.nominal.pressure_scale_Pa));
}

TEST(ServoRk4, InlinedStepHasTheBitsOfRk4Step) {
  // ServoPlant::rk4Step (derivative() inlined into the stages, used by PlantSimulator) against
  // sim/rk4.hpp's rk4Step of derivative(), bit for bit, every feature on, random states: the
  // steps specialised (the 2nd-order spool with isothermal air and hoses, or with neither)
  // and the generic one (n = 1.2, no spool state), with and without the arm's effects.
  SwingCylinderParams with_arm, without_arm;
  ServoPlantParams every;
  everyFeature(with_arm, every);
  for (int variant = 0; variant < 12; ++variant) {
    const bool spool = variant % 2 == 0, arm = variant % 4 < 2, isothermal = variant >= 4;
    ServoPlantParams s = every;
    s.valve.natural_frequency_rad_s = spool ? 900.0 : 0.0;
    s.oil.air_polytropic_index = isothermal ? 1.0 : 1.2;
    if (variant >= 8) s.oil.air_fraction = s.oil.hose_volume_m3 = 0.0;  // neither
    const ServoPlant plant(arm ? with_arm : without_arm, s);
    ASSERT_EQ(plant.hasSpecialisedStep(), spool && isothermal) << variant;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> cmd(-1.7, 1.7);
    for (int i = 0; i < 500; ++i) {
      ServoVector x = randomState(rng, plant);
      const double u = cmd(rng), h = 1e-5, t = 1e-3 * i;
      const auto tau = [](double tt) { return 2.0 + 3.0 * std::sin(40.0 * tt); };
      const auto f = [&](double tt, const ServoVector& y) {
        return plant.derivative(y, u, tau(tt));
      };
      const ServoVector want = rk4Step(f, t, x, h);
      ServoPlant::StageTorques st;
      st.start = tau(t);
      st.mid = tau(t + 0.5 * h);
      st.end = tau(t + h);
      const ServoVector got = plant.rk4Step(x, u, h, st);
      for (int j = 0; j < 7; ++j) ASSERT_EQ(got(j), want(j)) << variant << " " << i << " " << j;
    }
  }
}

TEST(ServoRk4, ShortcutsHaveTheBitsOfTheirFormulas) {
  // The orifice's signed root by the side of dp (copysign(sqrt|dp|, dp) as written before, the
  // same bits), the Stribeck exp of -r r with one range check, isothermal air without n p.
  const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  for (const double pcr : {1e5, 100.0, 1e-300}) {
    std::vector<double> dps = {0.0, -0.0, pcr, -pcr, inf, -inf, nan, 5e-324, -5e-324};
    for (int i = 0; i < 100000; ++i) dps.push_back(unit(rng) * std::pow(10.0, 12.0 * unit(rng)));
    for (const double dp : dps) {
      const double want = std::fabs(dp) >= pcr ? std::copysign(std::sqrt(std::fabs(dp)), dp)
                                               : servo::orificeRoot(dp, pcr);
      EXPECT_EQ(bits(servo::orificeRoot(dp, pcr)), bits(want)) << dp << " " << pcr;
    }
  }
  for (const double r : {0.0, -0.0, 1e-200, 1.0, -3.0, 26.6, 27.0, -1e200, inf, nan}) {
    EXPECT_EQ(bits(servo::stribeckExpOfNegativeSquare(-r * r)), bits(servo::stribeckExp(-r * r)));
  }
  servo::OilParams o;
  o.air_fraction = 0.004;
  const double beta = 7e8, a = o.air_fraction / (1.0 - o.air_fraction), p0 = 1e5;
  for (const double p : {-1.0, 0.5, 1.0, 2e3, 1e5, 3.3e5, 2.1e7, 1e9, inf, nan}) {
    const double q = std::max(p, 1.0), r = p0 / q, e = servo::liquidExp(-(q - p0) / beta);
    const double want = (e + a * r) / (e / beta + a * r / (1.0 * q));
    EXPECT_EQ(bits(servo::airBulkModulus(o, beta, p)), bits(want)) << p;
  }
}

TEST(ServoOil, LiquidExpIsExpWithinAnUlp) {
  // The series of the liquid term (oil.hpp) against std::exp over its whole range |x| <= 1/32
  // (a million points, the ends and 0) and beyond (std::exp itself): within 1 ulp.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> x(-0.03125, 0.03125);
  const auto ulps = [](double a, double b) {
    return std::fabs(a - b) / (std::nextafter(b, 2.0 * b + 1.0) - b);
  };
  double worst = 0.0;
  for (int i = 0; i < 1000000; ++i) {
    const double v = x(rng);
    worst = std::max(worst, ulps(servo::liquidExp(v), std::exp(v)));
  }
  for (double v : {-0.03125, 0.03125, 0.0, -1e-300, 1e-17}) {
    worst = std::max(worst, ulps(servo::liquidExp(v), std::exp(v)));
  }
  EXPECT_LE(worst, 1.0);
  for (double v : {-0.04, 0.5, -20.0}) EXPECT_EQ(servo::liquidExp(v), std::exp(v));
  EXPECT_TRUE(std::isnan(servo::liquidExp(std::nan(""))));
}

TEST(ServoLugre, StribeckExpIsExpWithinAnUlp) {
  // The inline exp of the Stribeck term (lugre_friction.hpp, fdlibm's method) against
  // std::exp over (-708, 0]: -(v/v_s)^2 for |v/v_s| up to 10 (the usual range, densely) and
  // the whole range; beyond it (positive, subnormal results, NaN) std::exp itself.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ratio(-10.0, 10.0), wide(-707.99, 0.0);
  const auto ulps = [](double a, double b) {
    return std::fabs(a - b) / (std::nextafter(b, 2.0 * b + 1.0) - b);
  };
  double worst = 0.0;
  for (int i = 0; i < 1000000; ++i) {
    const double r = ratio(rng), x = (i % 4 == 0) ? wide(rng) : -r * r;
    worst = std::max(worst, ulps(servo::stribeckExp(x), std::exp(x)));
  }
  for (double x : {0.0, -0.0, -1e-300, -0.5 * std::log(2.0), -std::log(2.0), -707.99}) {
    worst = std::max(worst, ulps(servo::stribeckExp(x), std::exp(x)));
  }
  EXPECT_LE(worst, 1.0);
  for (double x : {-708.0, -720.0, -800.0, 0.5, 3.0}) {
    EXPECT_EQ(servo::stribeckExp(x), std::exp(x));
  }
  EXPECT_TRUE(std::isnan(servo::stribeckExp(std::nan(""))));
}
