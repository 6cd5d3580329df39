// Swing-cylinder plant (eqs. 3-7) and RK4 against mathematics: convergence
// order, the steady flow balance, energy conservation, the orifice law.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <complex>

#include "hydroarc/model/swing_cylinder.hpp"
#include "hydroarc/sim/rk4.hpp"

using namespace hydroarc;
using Vec4 = PlantVector;

namespace {

// Integrates the plant over [0, t_end] with a smooth command u(t) = 0.3 + 0.2 sin(20 t) V
// and a smooth disturbance, with RK4 step h.
Vec4 integrate(const SwingCylinder& plant, double h, double t_end) {
  Vec4 x = Vec4::Zero();
  const long n = std::lround(t_end / h);
  const auto f = [&](double t, const Vec4& v) {
    return toVector(plant.derivative(fromVector(v), 0.3 + 0.2 * std::sin(20.0 * t),
                                     30.0 + 10.0 * std::sin(1.5 * t)));
  };
  for (long k = 0; k < n; ++k) x = rk4Step(f, static_cast<double>(k) * h, x, h);
  return x;
}

}  // namespace

TEST(Rk4, ExactOnCubicPolynomial) {
  // dx/dt = 3 t^2 has x = t^3; RK4 (Simpson in t) integrates it exactly.
  Eigen::Matrix<double, 1, 1> x;
  x << 0.0;
  const auto f = [](double t, const Eigen::Matrix<double, 1, 1>&) {
    return Eigen::Matrix<double, 1, 1>(3.0 * t * t);
  };
  for (int k = 0; k < 10; ++k) x = rk4Step(f, 0.1 * k, x, 0.1);
  EXPECT_NEAR(x(0), 1.0, 1e-14);
}

TEST(Rk4, FourthOrderOnThePlant) {
  // Halving the step must divide the error by ~2^4 = 16 on a smooth input.
  // The error of step h is estimated against h/2 (Richardson).
  const SwingCylinder plant{SwingCylinderParams{}};
  const double t_end = 0.02;
  // Steps small against the hydraulic mode (h w_h <= 0.12): asymptotic regime.
  const Vec4 x1 = integrate(plant, 2e-5, t_end);
  const Vec4 x2 = integrate(plant, 1e-5, t_end);
  const Vec4 x3 = integrate(plant, 5e-6, t_end);
  // Weighted by the natural scales of angle, rate and pressure.
  const Vec4 w(1.0, 1.0, 1e-6, 0.0);
  const double e1 = (x1 - x2).cwiseProduct(w).norm();
  const double e2 = (x2 - x3).cwiseProduct(w).norm();
  ASSERT_GT(e2, 0.0);
  const double ratio = e1 / e2;
  EXPECT_GT(ratio, 13.0);
  EXPECT_LT(ratio, 19.0);
}

TEST(Plant, SteadyStateSatisfiesFlowBalance) {
  // Constant command, no disturbance: at rest in velocity, K_T A p_L = b w
  // and A K_theta w = K_q K_v u sqrt(P_s - p_L). Eliminating w:
  // c p = k u sqrt(P_s - p), c = A^2 K_theta K_T / b  =>  c^2 p^2 + (k u)^2 p - (k u)^2 P_s = 0.
  SwingCylinderParams p;
  const SwingCylinder plant(p);
  const double u = 0.2;
  const double c = p.ram_area_m2 * p.ram_area_m2 * p.displacement_per_rad_m * p.torque_arm_m /
                   p.viscous_Nms_per_rad;
  const double ku2 = std::pow(p.valve_gain * u, 2);
  const double pl =
      (-ku2 + std::sqrt(ku2 * ku2 + 4.0 * c * c * ku2 * p.supply_pressure_Pa)) / (2.0 * c * c);
  const double w = p.torque_arm_m * p.ram_area_m2 * pl / p.viscous_Nms_per_rad;

  Vec4 x = Vec4::Zero();
  const auto f = [&](double, const Vec4& v) {
    return toVector(plant.derivative(fromVector(v), u, 0.0));
  };
  const double h = 1e-5;
  for (int k = 0; k < 20000; ++k) x = rk4Step(f, k * h, x, h);  // 0.2 s >> 1/909 s
  EXPECT_NEAR(x(1), w, 1e-9 * std::fabs(w) + 1e-12);
  EXPECT_NEAR(x(2), pl, 1e-6 * pl);
  // The derivative vanishes there (the flow balance of eq. 5 holds).
  const PlantState dx = plant.derivative(fromVector(x), u, 0.0);
  EXPECT_NEAR(dx.p_load_Pa, 0.0, 1e-3);
  EXPECT_NEAR(dx.omega_rad_s, 0.0, 1e-6);
}

TEST(Plant, EnergyConservedWithoutDampingFlowOrDisturbance) {
  SwingCylinderParams p;
  p.viscous_Nms_per_rad = 0.0;
  p.leakage_m3_per_sPa = 0.0;
  const SwingCylinder plant(p);
  Vec4 x(0.0, 0.5, 1e6, 0.0);
  const double e0 = plant.storedEnergy(fromVector(x));
  const auto f = [&](double, const Vec4& v) {
    return toVector(plant.derivative(fromVector(v), 0.0, 0.0));
  };
  const double h = 1e-6;
  for (int k = 0; k < 10000; ++k) x = rk4Step(f, k * h, x, h);  // ~9 hydraulic periods
  EXPECT_NEAR(plant.storedEnergy(fromVector(x)) / e0, 1.0, 1e-9);
  // And energy is exchanged, not frozen: the rate has changed.
  EXPECT_GT(std::fabs(x(1) - 0.5), 1e-3);
}

TEST(Plant, OrificeFlowSignAndGuard) {
  const SwingCylinderParams p;
  const SwingCylinder plant(p);
  const double ps = p.supply_pressure_Pa;
  EXPECT_DOUBLE_EQ(plant.loadFlow(1.0, 2e6), p.valve_gain * std::sqrt(ps - 2e6));
  EXPECT_DOUBLE_EQ(plant.loadFlow(-1.0, 2e6), -p.valve_gain * std::sqrt(ps + 2e6));
  EXPECT_EQ(plant.loadFlow(1.0, 1.2 * ps), 0.0);  // guard: no flow against the supply
  EXPECT_EQ(plant.loadFlow(0.0, 0.0), 0.0);
  // ~15 L/min no-load flow at 1.5 V (design notes).
  EXPECT_NEAR(plant.loadFlow(1.5, 0.0) * 60e3, 15.0, 0.1);
}

TEST(Plant, CommandIsSaturatedAndNaNSafe) {
  const SwingCylinderParams p;
  const SwingCylinder plant(p);
  const PlantState x{};
  EXPECT_EQ(plant.derivative(x, 10.0, 0.0).p_load_Pa, plant.derivative(x, 1.5, 0.0).p_load_Pa);
  EXPECT_EQ(plant.derivative(x, -10.0, 0.0).p_load_Pa, plant.derivative(x, -1.5, 0.0).p_load_Pa);
  EXPECT_EQ(plant.derivative(x, std::nan(""), 0.0).p_load_Pa, 0.0);
  EXPECT_EQ(saturate(std::nan(""), 1.5), 0.0);
  EXPECT_EQ(saturate(INFINITY, 1.5), 1.5);
}

TEST(Plant, SpoolLagIsFirstOrder) {
  SwingCylinderParams p;
  p.valve_time_constant_s = 1e-3;
  const SwingCylinder plant(p);
  Vec4 x = Vec4::Zero();
  const auto f = [&](double, const Vec4& v) {
    return toVector(plant.derivative(fromVector(v), 1.0, 0.0));
  };
  const double h = 1e-6;
  for (int k = 0; k < 1000; ++k) x = rk4Step(f, k * h, x, h);  // one time constant
  EXPECT_NEAR(x(3), 1.0 - std::exp(-1.0), 1e-9);
}

TEST(Plant, SemiStrictTermsMatchDesignNotes) {
  const SwingCylinderParams p;
  const SwingCylinder plant(p);
  const auto s = plant.semiStrictTerms(PlantState{0.1, 0.5, 1e6, 0.0}, 30.0, 5e6);
  EXPECT_NEAR(s.b2, 8526.8, 0.1);    // K_T A S_c / I
  EXPECT_NEAR(s.b3, 7.8829e7, 1e3);  // 4 beta_e / (V_t S_c)
  EXPECT_NEAR(s.f2, -20.0 / 0.022 * 0.5, 1e-9);
  EXPECT_NEAR(s.d2, 30.0 / 0.022, 1e-9);
  EXPECT_NEAR(s.f3, -s.b3 * 0.00481 * 0.01042 * 0.5, 1e-6);
}

// Eq. 10's terms with every coefficient non-zero (leakage, arm effects off),
// by hand: f3 = -(4 beta_e / (V_t S_c)) (A K_theta x2 + C_m S_c x3), and the
// same x3 from p_L in the derivative: dp_L/dt = S_c (f3 + b3 Q_L).
TEST(Plant, SemiStrictTermsWithLeakageByHand) {
  SwingCylinderParams p;
  p.leakage_m3_per_sPa = 2e-12;
  const SwingCylinder plant(p);
  const double sc = 5e6, w = 0.5, pl = 1e6;
  const auto s = plant.semiStrictTerms(PlantState{0.1, w, pl, 0.0}, 30.0, sc);
  const double b3 = 4.0 * 7e8 / (7.104e-6 * sc);
  const double kinematic = 0.00481 * 0.01042 * w;  // A K_theta x2 [m^3/s]
  const double leakage = 2e-12 * sc * (pl / sc);   // C_m S_c x3 [m^3/s]
  ASSERT_GT(leakage, 0.01 * kinematic);            // the leakage term matters here
  EXPECT_NEAR(s.b3, b3, 1e-12 * b3);
  EXPECT_NEAR(s.f3, -b3 * (kinematic + leakage), 1e-12 * b3 * (kinematic + leakage));
  // The plant's own pressure equation with the valve closed: dp_L/dt = S_c f3.
  const PlantState d = plant.derivative(PlantState{0.1, w, pl, 0.0}, 0.0, 30.0);
  EXPECT_NEAR(d.p_load_Pa, sc * s.f3, 1e-9 * std::fabs(sc * s.f3));
}

// The fastest linearised mode against the closed form of the 2x2 system
// d/dt [w, p_L] = M [w, p_L]: a complex pair (the paper's plant) and, with a
// stiff oil, a real pair, whose faster root is the one that limits RK4.
TEST(Plant, FastestModeIsTheClosedFormRootOfTheLinearisedSystem) {
  for (const double beta : {7e8, 1e11}) {
    SwingCylinderParams p;
    p.bulk_modulus_Pa = beta;
    const double I = p.inertia_kgm2, stiff = 4.0 * beta / p.total_volume_m3;
    const double kc = p.valve_gain * p.u_max_V / (2.0 * std::sqrt(p.supply_pressure_Pa / 3.0));
    const double m11 = -p.viscous_Nms_per_rad / I, m12 = p.torque_arm_m * p.ram_area_m2 / I;
    const double m21 = -stiff * p.ram_area_m2 * p.displacement_per_rad_m;
    const double m22 = -stiff * (p.leakage_m3_per_sPa + kc);
    const double tr = m11 + m22, det = m11 * m22 - m12 * m21;
    const double disc = tr * tr / 4.0 - det;
    const std::complex<double> want =
        disc < 0.0 ? std::complex<double>(tr / 2.0, std::sqrt(-disc))
                   : std::complex<double>(tr / 2.0 - std::sqrt(disc), 0.0);  // the faster
    const std::complex<double> got = plantModes(p).hydraulic;
    EXPECT_NEAR(got.real(), want.real(), 1e-9 * std::abs(want)) << beta;
    EXPECT_NEAR(got.imag(), want.imag(), 1e-9 * std::abs(want)) << beta;
    EXPECT_EQ(beta > 1e10, disc > 0.0) << "the stiff oil's pair is real";
  }
}
