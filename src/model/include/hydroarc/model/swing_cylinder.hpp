#pragma once
// Valve-controlled swing cylinder: the elbow of the underwater manipulator
// (paper eqs. 3-7). SI units throughout.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>

#include "hydroarc/params/param.hpp"

namespace hydroarc {

/// Physical parameters of the swing cylinder and its servo valve (keys plant.*).
/// Defaults are the paper's Sec. V values; valve_gain is our choice (see README).
/// The underwater-arm effects (added inertia, gravity minus buoyancy, drag) are
/// all off by default, which gives the paper's plant:
///   I(theta) = I + I_a + I_v cos^2(theta + phi_I),
///   tau_g = -g (m l_m - rho V l_b) cos(theta + theta_0),
///   tau_drag = -c_d |w| w.
// X: type, name, default, range, unit, source, description. The ranges are
// wide physical bounds (a 1e-9 kg m^2 load, 1e11 Pa oil, 10 m^2 rams are far
// past any arm) that keep every product of the plant's modes finite: a value
// beyond them is refused by its own key, not by an inf or NaN RK4 bound.
#define HYDROARC_SWING_CYLINDER(X)                                                             \
  X(double, supply_pressure_Pa, 10e6, atLeast(1e4, 1e9), "Pa", "paper", "supply pressure P_s") \
  X(double, inertia_kgm2, 0.022, atLeast(1e-9, 1e6), "kg m^2", "paper", "load inertia I")      \
  X(double, ram_area_m2, 0.00481, atLeast(1e-8, 10.0), "m^2", "paper", "ram area A")           \
  X(double, bulk_modulus_Pa, 7e8, atLeast(1e3, 1e11), "Pa", "paper",                           \
    "effective bulk modulus beta_e")                                                           \
  X(double, total_volume_m3, 7.104e-6, atLeast(1e-12, 10.0), "m^3", "paper",                   \
    "total chamber volume V_t")                                                                \
  X(double, torque_arm_m, 0.0078, atLeast(1e-6, 100.0), "m", "paper",                          \
    "torque arm K_T (torque = K_T A p_L)")                                                     \
  X(double, displacement_per_rad_m, 0.01042, atLeast(1e-6, 100.0), "m/rad", "paper",           \
    "axial displacement per radian K_theta")                                                   \
  X(double, viscous_Nms_per_rad, 20.0, atLeast(0.0, 1e9), "N m s/rad", "paper",                \
    "viscous coefficient b")                                                                   \
  X(double, leakage_m3_per_sPa, 0.0, atLeast(0.0, 1e-3), "m^3/(s Pa)", "paper",                \
    "leakage coefficient C_m (paper: negligible, 0)")                                          \
  X(double, valve_gain, 5.27e-8, above(0.0, 1e-2), "m^3/(s V sqrt(Pa))", "notes",              \
    "K_q K_v: ~15 L/min at 1.5 V and 10 MPa")                                                  \
  X(double, u_max_V, 1.5, above(0.0, 1e3), "V", "paper", "valve command saturation")           \
  X(double, valve_time_constant_s, 0.0, atLeast(0.0, 1.0), "s", "ours",                        \
    "first-order spool lag; 0 = algebraic valve as in eq. 7")                                  \
  X(double, added_inertia_kgm2, 0.0, atLeast(0.0, 1e6), "kg m^2", "ours",                      \
    "payload + hydrodynamic added inertia I_a: I(theta) = I + I_a + I_v cos^2(theta + "        \
    "phi_I) (0 = off)")                                                                        \
  X(double, added_inertia_variation_kgm2, 0.0, atLeast(0.0, 1e6), "kg m^2", "ours",            \
    "angle-dependent part I_v of I(theta) (0 = off)")                                          \
  X(double, added_inertia_phase_rad, 0.0, anyValue(), "rad", "ours",                           \
    "phi_I: I(theta) is largest at theta = -phi_I")                                            \
  X(double, link_mass_kg, 0.0, atLeast(0.0, 1e6), "kg", "ours",                                \
    "dry mass m beyond the joint: tau_g = -g (m l_m - rho V l_b) cos(theta + theta_0) "        \
    "(0 = off)")                                                                               \
  X(double, mass_centre_m, 0.0, atLeast(0.0, 100.0), "m", "ours",                              \
    "l_m: distance of the centre of mass from the joint axis")                                 \
  X(double, displaced_volume_m3, 0.0, atLeast(0.0, 1e3), "m^3", "ours",                        \
    "V: volume of water displaced by links and payload (buoyancy; 0 = off)")                   \
  X(double, buoyancy_centre_m, 0.0, atLeast(0.0, 100.0), "m", "ours",                          \
    "l_b: distance of the centre of buoyancy from the joint axis")                             \
  X(double, water_density_kg_m3, 1025.0, atLeast(0.0, 2000.0), "kg/m^3", "ours",               \
    "rho: 1025 = sea water near the surface")                                                  \
  X(double, gravity_angle_offset_rad, 0.0, anyValue(), "rad", "ours",                          \
    "theta_0: theta + theta_0 is the links' elevation above the horizontal")                   \
  X(double, quadratic_drag_Nms2, 0.0, atLeast(0.0, 1e9), "N m s^2/rad^2", "ours",              \
    "c_d of the hydrodynamic drag torque -c_d |w| w (0 = off)")

struct SwingCylinderParams {
  HYDROARC_PARAMS(SwingCylinderParams, HYDROARC_SWING_CYLINDER)
};

/// The plant's fast modes, from its parameters, linearised at full valve
/// opening and the maximum-power load pressure (drop P_s/3, flow-pressure
/// coefficient K_c = K_q K_v u_max / (2 sqrt(P_s/3))) and at the least inertia
/// I + I_a: the eigenvalues of
///   I dw/dt = K_T A p_L - b w,
///   V_t/(4 beta_e) dp_L/dt = -A K_theta w - (C_m + K_c) p_L
/// and, with a spool lag, -1/tau. Gravity's stiffness and the drag are left
/// out (small beside the oil's). [1/s]
struct PlantModes {
  std::complex<double> hydraulic;  ///< the upper (or, if real, the faster) eigenvalue
  double spool = 0.0;              ///< -1/tau, 0 without a spool lag
};
PlantModes plantModes(const SwingCylinderParams& p);

/// Standard gravity [m/s^2] (CGPM 1901).
inline constexpr double kStandardGravity = 9.80665;

/// Continuous state of the plant. spool_V is the valve opening expressed in
/// volts of command (equal to the held command when there is no spool lag).
struct PlantState {
  double theta_rad = 0.0;
  double omega_rad_s = 0.0;
  double p_load_Pa = 0.0;
  double spool_V = 0.0;
};

/// The state as a vector for the integrators: [theta, omega, p_L, spool].
using PlantVector = Eigen::Matrix<double, 4, 1>;
inline PlantVector toVector(const PlantState& x) {
  return PlantVector(x.theta_rad, x.omega_rad_s, x.p_load_Pa, x.spool_V);
}
inline PlantState fromVector(const PlantVector& v) {
  return PlantState{v(0), v(1), v(2), v(3)};
}

/// Semi-strict-feedback terms of the true plant (paper eq. 10), in the
/// controller's scaled units (x3 = p_L/S_c). Used only to log against the
/// estimates; never handed to a controller.
struct SemiStrictTerms {
  double f2 = 0.0;  ///< -(b/I) x2 [rad/s^2]
  double b2 = 0.0;  ///< K_T A S_c / I [rad/s^2 per unit x3]
  double d2 = 0.0;  ///< tau_d / I [rad/s^2]
  double f3 = 0.0;  ///< -(4 beta_e/(V_t S_c)) (A K_theta x2 + C_m S_c x3) [1/s]
  double b3 = 0.0;  ///< 4 beta_e/(V_t S_c) [1/(m^3)] (per m^3/s of flow, per second)
};

class SwingCylinder {
 public:
  explicit SwingCylinder(const SwingCylinderParams& params);

  const SwingCylinderParams& params() const { return p_; }

  /// Load flow through the critically-centred valve (eq. 6-7) [m^3/s]. The
  /// square root is guarded: no flow once |p_L| reaches the supply pressure.
  double loadFlow(double spool_V, double p_load_Pa) const;

  /// Right-hand side of eqs. 3-5 for a held command u_V [V] and disturbance
  /// torque tau_d [N m]. The command is saturated here, as the valve driver does.
  /// With the underwater effects on, eq. 3 becomes (Lagrange, T = I(theta) w^2/2)
  ///   I(theta) dw/dt = K_T A p_L - b w - c_d |w| w + tau_g(theta) + tau_d
  ///                    - (1/2) dI/dtheta w^2,
  /// the last term being what makes an angle-dependent inertia conserve energy.
  PlantState derivative(const PlantState& x, double u_V, double tau_d_Nm) const;

  /// I(theta) [kg m^2] and dI/dtheta [kg m^2/rad].
  double inertiaAt(double theta_rad) const;
  double inertiaSlope(double theta_rad) const;
  /// tau_g(theta) [N m], gravity minus buoyancy.
  double gravityTorque(double theta_rad) const;
  /// -c_d |w| w [N m].
  double dragTorque(double omega_rad_s) const;
  /// True when any underwater effect is on (otherwise the paper's eq. 3 is used as printed).
  bool hasArmEffects() const { return arm_effects_; }

  SemiStrictTerms semiStrictTerms(const PlantState& x, double tau_d_Nm,
                                  double pressure_scale_Pa) const;

  /// Stored energy with the valve closed: kinetic + hydraulic capacitance,
  /// E = I w^2/2 + V_t K_T p_L^2 / (8 beta_e K_theta) [J], plus, with the arm
  /// effects, I(theta) for I and the potential g (m l_m - rho V l_b) sin(theta + theta_0).
  /// Conserved when b = C_m = c_d = 0 and no flow or disturbance acts: a check on eqs. 3-5.
  double storedEnergy(const PlantState& x) const;

 private:
  SwingCylinderParams p_;
  double gravity_moment_Nm_ = 0.0;  ///< g (m l_m - rho V l_b)
  bool arm_effects_ = false;
  double torque_per_Pa_ = 0.0;          ///< K_T A [N m/Pa]
  double stiffness_Pa_per_m3_ = 0.0;    ///< 4 beta_e / V_t [Pa/m^3]
  double neg_kinematic_flow_m3_ = 0.0;  ///< -A K_theta [m^3/rad]
};

/// u clipped to [-limit, limit]; NaN gives 0 (std::clamp lets NaN through; a
/// valve driver must not).
inline double saturate(double u, double limit) {
  if (std::isnan(u)) return 0.0;
  return std::clamp(u, -limit, limit);
}

// derivative() and loadFlow() run at every RK4 stage (4 x 10 per control
// sample in the paper scenario): inline, so that the integrator keeps the state
// in registers.

inline double SwingCylinder::loadFlow(double spool_V, double p_load_Pa) const {
  // Eq. 6: Q_L = K_q x_v sqrt(P_s - sgn(x_v) p_L), x_v = K_v u (eq. 7). The
  // pressure drop across the metering edge cannot go negative: max(., 0).
  // P_s - sgn(x_v) p_L, with the sign taken by a branch rather than a product
  // (it is the same all period long, and the product sits on the integrator's
  // critical path): P_s - 1 p_L = P_s - p_L and P_s - (-1) p_L = P_s + p_L
  // exactly, a NaN p_L included.
  const double ps = p_.supply_pressure_Pa;
  const double signed_drop = (spool_V > 0.0)   ? ps - p_load_Pa
                             : (spool_V < 0.0) ? ps + p_load_Pa
                                               : ps - 0.0 * p_load_Pa;
  const double drop = std::max(signed_drop, 0.0);
  return p_.valve_gain * spool_V * std::sqrt(drop);
}

inline PlantState SwingCylinder::derivative(const PlantState& x, double u_V,
                                            double tau_d_Nm) const {
  const double u = saturate(u_V, p_.u_max_V);
  const bool has_lag = p_.valve_time_constant_s > 0.0;
  const double spool = has_lag ? x.spool_V : u;
  PlantState dx;
  dx.theta_rad = x.omega_rad_s;
  // Eq. 3-4: I dw/dt = K_T A p_L - b w + tau_d.
  const double torque =
      torque_per_Pa_ * x.p_load_Pa - p_.viscous_Nms_per_rad * x.omega_rad_s + tau_d_Nm;
  if (!arm_effects_) {
    dx.omega_rad_s = torque / p_.inertia_kgm2;
  } else {
    // d/dt (I w) - (1/2) I' w^2 = torques  =>  I w' = torques - (1/2) I' w^2.
    const double w = x.omega_rad_s;
    dx.omega_rad_s = (torque + gravityTorque(x.theta_rad) + dragTorque(w) -
                      0.5 * inertiaSlope(x.theta_rad) * w * w) /
                     inertiaAt(x.theta_rad);
  }
  // Eq. 5: V_t/(4 beta_e) dp_L/dt = -A K_theta w - C_m p_L + Q_L.
  const double q = loadFlow(spool, x.p_load_Pa);
  dx.p_load_Pa = stiffness_Pa_per_m3_ *
                 (neg_kinematic_flow_m3_ * x.omega_rad_s - p_.leakage_m3_per_sPa * x.p_load_Pa + q);
  dx.spool_V = has_lag ? (u - x.spool_V) / p_.valve_time_constant_s : 0.0;
  return dx;
}

}  // namespace hydroarc
