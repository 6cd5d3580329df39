// The two-chamber servo plant (plant.model = two_chamber) against mathematics, its
// mechanics and its integration: LuGre's steady sliding against the Stribeck curve
// and its pre-sliding under a constant torque (break-away above it), the end stops
// pushing and never pulling, and RK4's order with every feature on.
// Equations: docs/plant.md.
#include <gtest/gtest.h>

#include <cmath>

#include "hydroarc/model/servo/servo_plant.hpp"
#include "hydroarc/sim/rk4.hpp"
#include "servo_support.hpp"

using namespace hydroarc;
using namespace hydroarc::servo_index;
using namespace hydroarc::servo_test;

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
