#pragma once
// Valve-controlled swing cylinder: the elbow of the underwater manipulator
// (paper eqs. 3-7). SI units throughout.

#include <array>

namespace hydroarc {

/// Physical parameters of the swing cylinder and its servo valve. Defaults are
/// the paper's Sec. V values; valve_gain is our choice (see README).
struct SwingCylinderParams {
  double supply_pressure_Pa = 10e6;         ///< P_s
  double inertia_kgm2 = 0.022;              ///< I
  double ram_area_m2 = 0.00481;             ///< A
  double bulk_modulus_Pa = 7e8;             ///< beta_e
  double total_volume_m3 = 7.104e-6;        ///< V_t
  double torque_arm_m = 0.0078;             ///< K_T
  double displacement_per_rad_m = 0.01042;  ///< K_theta [m/rad]
  double viscous_Nms_per_rad = 20.0;        ///< b
  double leakage_m3_per_sPa = 0.0;          ///< C_m
  /// K_q*K_v [m^3/(s V sqrt(Pa))]: 5.27e-8 gives ~15 L/min at 1.5 V and 10 MPa.
  double valve_gain = 5.27e-8;
  double u_max_V = 1.5;  ///< valve command limit
  /// First-order spool lag; 0 means the paper's algebraic valve (eq. 7).
  double valve_time_constant_s = 0.0;
};

/// Continuous state of the plant. spool_V is the valve opening expressed in
/// volts of command (equal to the held command when there is no spool lag).
struct PlantState {
  double theta_rad = 0.0;
  double omega_rad_s = 0.0;
  double p_load_Pa = 0.0;
  double spool_V = 0.0;
};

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
  PlantState derivative(const PlantState& x, double u_V, double tau_d_Nm) const;

  SemiStrictTerms semiStrictTerms(const PlantState& x, double tau_d_Nm,
                                  double pressure_scale_Pa) const;

  /// Stored energy with the valve closed: kinetic + hydraulic capacitance,
  /// E = I w^2/2 + V_t K_T p_L^2 / (8 beta_e K_theta) [J]. Conserved when b = C_m = 0
  /// and no flow or disturbance acts: a check on eqs. 3-5.
  double storedEnergy(const PlantState& x) const;

 private:
  SwingCylinderParams p_;
};

double saturate(double u, double limit);

}  // namespace hydroarc
