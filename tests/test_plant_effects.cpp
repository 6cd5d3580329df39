// Underwater-arm effects of the plant against hand calculations and mechanics:
// angle-dependent inertia (with the -(1/2) I' w^2 term that Lagrange's equation
// requires), gravity minus buoyancy, quadratic drag; the paper's eq. 3 is used
// unchanged when they are off.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

#include "hydroarc/model/swing_cylinder.hpp"
#include "hydroarc/sim/rk4.hpp"

using namespace hydroarc;
using Vec4 = PlantVector;

namespace {

SwingCylinderParams armParams() {
  SwingCylinderParams p;
  p.added_inertia_kgm2 = 0.05;
  p.added_inertia_variation_kgm2 = 0.01;
  p.added_inertia_phase_rad = 0.5;
  p.link_mass_kg = 1.2;
  p.mass_centre_m = 0.2;
  p.displaced_volume_m3 = 7e-4;
  p.buoyancy_centre_m = 0.18;
  p.water_density_kg_m3 = 1025.0;
  p.gravity_angle_offset_rad = 0.1;
  p.quadratic_drag_Nms2 = 0.09;
  return p;
}

}  // namespace

TEST(PlantEffects, OffByDefaultAndThePaperEquation) {
  const SwingCylinderParams p;
  const SwingCylinder plant(p);
  EXPECT_FALSE(plant.hasArmEffects());
  const PlantState x{0.3, 0.7, 2e6, 0.0};
  // Eq. 3 as printed, bit for bit.
  EXPECT_EQ(plant.derivative(x, 0.2, 25.0).omega_rad_s,
            (0.0078 * 0.00481 * 2e6 - 20.0 * 0.7 + 25.0) / 0.022);
  EXPECT_EQ(plant.inertiaAt(1.0), 0.022);
  EXPECT_EQ(plant.gravityTorque(1.0), 0.0);
  EXPECT_EQ(plant.dragTorque(3.0), 0.0);
}

TEST(PlantEffects, InertiaByHand) {
  const SwingCylinder plant(armParams());
  EXPECT_TRUE(plant.hasArmEffects());
  // I(theta) = 0.022 + 0.05 + 0.01 cos^2(theta + 0.5): largest (0.082) at theta = -0.5,
  // smallest (0.072) a quarter turn away; dI/dtheta = -0.01 sin(2 (theta + 0.5)).
  EXPECT_NEAR(plant.inertiaAt(-0.5), 0.082, 1e-15);
  EXPECT_NEAR(plant.inertiaAt(-0.5 + 3.14159265358979323846), 0.082, 1e-15);
  EXPECT_NEAR(plant.inertiaAt(1.5707963267948966 - 0.5), 0.072, 1e-15);
  EXPECT_NEAR(plant.inertiaSlope(-0.5 + 0.7853981633974483), -0.01, 1e-15);
  // Slope against a central difference of I(theta).
  const double h = 1e-6;
  EXPECT_NEAR((plant.inertiaAt(0.3 + h) - plant.inertiaAt(0.3 - h)) / (2 * h),
              plant.inertiaSlope(0.3), 1e-9);
}

TEST(PlantEffects, GravityBuoyancyAndDragByHand) {
  const SwingCylinder plant(armParams());
  // g (m l_m - rho V l_b) = 9.80665 (1.2*0.2 - 1025*7e-4*0.18) = 9.80665 * 0.11085 N m.
  const double moment = 9.80665 * 0.11085;
  EXPECT_NEAR(plant.gravityTorque(0.2), -moment * std::cos(0.3), 1e-12);
  EXPECT_NEAR(plant.gravityTorque(-0.1), -moment, 1e-12);                  // horizontal
  EXPECT_NEAR(plant.gravityTorque(1.5707963267948966 - 0.1), 0.0, 1e-12);  // vertical
  // A link lighter than the water it displaces floats up: positive torque.
  SwingCylinderParams light = armParams();
  light.link_mass_kg = 0.3;
  EXPECT_GT(SwingCylinder(light).gravityTorque(0.0), 0.0);
  EXPECT_NEAR(plant.dragTorque(0.7), -0.09 * 0.49, 1e-15);
  EXPECT_NEAR(plant.dragTorque(-0.7), 0.09 * 0.49, 1e-15);
}

TEST(PlantEffects, DerivativeByHand) {
  const SwingCylinder plant(armParams());
  const PlantState x{0.2, 0.7, 1e6, 0.0};
  const double torque = 0.0078 * 0.00481 * 1e6 - 20.0 * 0.7 + 5.0;  // K_T A p_L - b w + tau_d
  const double tau_g = -9.80665 * 0.11085 * std::cos(0.3);
  const double tau_drag = -0.09 * 0.7 * 0.7;
  const double inertia = 0.072 + 0.01 * std::pow(std::cos(0.7), 2);
  const double slope = -0.01 * std::sin(1.4);
  const double expected = (torque + tau_g + tau_drag - 0.5 * slope * 0.49) / inertia;
  const PlantState dx = plant.derivative(x, 0.0, 5.0);
  EXPECT_NEAR(dx.omega_rad_s, expected, 1e-12 * std::fabs(expected));
  // The logged semi-strict terms are those of the same equation: dw/dt = b2 x3 + f2 + d2.
  const double sc = 5e6;
  const SemiStrictTerms s = plant.semiStrictTerms(x, 5.0, sc);
  EXPECT_NEAR(s.b2, 0.0078 * 0.00481 * sc / inertia, 1e-9);
  EXPECT_NEAR(s.b2 * (1e6 / sc) + s.f2 + s.d2, expected, 1e-10 * std::fabs(expected));
  EXPECT_NEAR(s.d2, 5.0 / inertia, 1e-12);
}

TEST(PlantEffects, EnergyConservedWithAngleDependentInertiaAndGravity) {
  // b = C_m = c_d = 0, valve closed, no disturbance: kinetic I(theta) w^2/2,
  // hydraulic and gravity-buoyancy potential energy exchange, the sum is constant.
  // A soft hydraulic spring (K_theta = 1e-7 m/rad, ~8 rad/s) lets the arm swing
  // by tenths of a radian, so that the inertia really changes along the way.
  SwingCylinderParams p = armParams();
  p.viscous_Nms_per_rad = 0.0;
  p.quadratic_drag_Nms2 = 0.0;
  p.displacement_per_rad_m = 1e-7;
  p.added_inertia_variation_kgm2 = 0.05;  // a strong variation makes the check sharp
  const SwingCylinder plant(p);
  Vec4 x(0.0, 3.0, 0.0, 0.0);
  const double e0 = plant.storedEnergy(fromVector(x));
  const auto f = [&](double, const Vec4& v) {
    return toVector(plant.derivative(fromVector(v), 0.0, 0.0));
  };
  // Without the -(1/2) I' w^2 term the same run does not conserve energy.
  const auto naive = [&](double, const Vec4& v) {
    Vec4 d = toVector(plant.derivative(fromVector(v), 0.0, 0.0));
    d(1) += 0.5 * plant.inertiaSlope(v(0)) * v(1) * v(1) / plant.inertiaAt(v(0));
    return d;
  };
  Vec4 y = x;
  double max_angle = 0.0;
  const double h = 1e-5;
  for (int k = 0; k < 50000; ++k) {  // 0.5 s
    x = rk4Step(f, k * h, x, h);
    y = rk4Step(naive, k * h, y, h);
    max_angle = std::max(max_angle, std::fabs(x(0)));
  }
  EXPECT_GT(max_angle, 0.2);  // I(theta) varied by ~20 % along the way
  EXPECT_NEAR(plant.storedEnergy(fromVector(x)) / e0, 1.0, 1e-9);
  EXPECT_GT(std::fabs(plant.storedEnergy(fromVector(y)) / e0 - 1.0), 1e-3);
}

TEST(PlantEffects, QuadraticDragDecayIsAnalytic) {
  // Mechanics alone (K_theta = 0 decouples the pressure, b = 0):
  // I dw/dt = -c |w| w  =>  w(t) = w0 / (1 + c w0 t / I) for w0 > 0.
  SwingCylinderParams p;
  p.displacement_per_rad_m = 0.0;
  p.viscous_Nms_per_rad = 0.0;
  p.quadratic_drag_Nms2 = 0.09;
  const SwingCylinder plant(p);
  for (double w0 : {2.0, -2.0}) {
    Vec4 x(0.0, w0, 0.0, 0.0);
    const auto f = [&](double, const Vec4& v) {
      return toVector(plant.derivative(fromVector(v), 0.0, 0.0));
    };
    const double h = 1e-4;
    for (int k = 0; k < 5000; ++k) x = rk4Step(f, k * h, x, h);  // 0.5 s
    const double w = w0 / (1.0 + 0.09 * std::fabs(w0) * 0.5 / 0.022);
    EXPECT_NEAR(x(1), w, 1e-9 * std::fabs(w0)) << w0;
    EXPECT_NEAR(x(0), std::copysign(0.022 / 0.09 * std::log(1.0 + 0.09 * 2.0 * 0.5 / 0.022), w0),
                1e-9);
  }
}

TEST(PlantEffects, GravityHeldByTheMatchingLoadPressure) {
  // Statics: K_T A p_L = g (m l_m - rho V l_b) cos(theta + theta_0) gives dw/dt = 0.
  const SwingCylinder plant(armParams());
  const double theta = 0.4;
  const double p_hold = 9.80665 * 0.11085 * std::cos(0.5) / (0.0078 * 0.00481);
  const PlantState dx = plant.derivative(PlantState{theta, 0.0, p_hold, 0.0}, 0.0, 0.0);
  EXPECT_NEAR(dx.omega_rad_s, 0.0, 1e-10);
}
