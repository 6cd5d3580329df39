// The two-chamber servo plant (plant.model = two_chamber) against mathematics, its
// balances: the chambers' mass balance, energy (orifices, leakage, friction and
// stops only dissipate), and the symmetric small-motion limit against the
// load-pressure plant. Equations: docs/plant.md.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "hydroarc/model/servo/servo_plant.hpp"
#include "hydroarc/sim/rk4.hpp"
#include "servo_support.hpp"

using namespace hydroarc;
using namespace hydroarc::servo_index;
using namespace hydroarc::servo_test;

namespace {

// The largest step-to-step relative rise of a sequence (0 if it never rises).
struct Series {
  std::vector<double> v;
  double worstRise() const {
    double w = 0.0;
    for (std::size_t i = 1; i < v.size(); ++i) w = std::max(w, (v[i] - v[i - 1]) / v[0]);
    return w;
  }
};

}  // namespace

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
