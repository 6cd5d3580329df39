#include "hydroarc/model/swing_cylinder.hpp"

#include <algorithm>
#include <cmath>

namespace hydroarc {

double saturate(double u, double limit) {
  // std::clamp lets NaN through; a valve driver must not.
  if (std::isnan(u)) return 0.0;
  return std::clamp(u, -limit, limit);
}

SwingCylinder::SwingCylinder(const SwingCylinderParams& params) : p_(params) {}

double SwingCylinder::loadFlow(double spool_V, double p_load_Pa) const {
  // Eq. 6: Q_L = K_q x_v sqrt(P_s - sgn(x_v) p_L), x_v = K_v u (eq. 7). The
  // pressure drop across the metering edge cannot go negative: max(., 0).
  const double sgn = (spool_V > 0.0) ? 1.0 : ((spool_V < 0.0) ? -1.0 : 0.0);
  const double drop = std::max(p_.supply_pressure_Pa - sgn * p_load_Pa, 0.0);
  return p_.valve_gain * spool_V * std::sqrt(drop);
}

PlantState SwingCylinder::derivative(const PlantState& x, double u_V, double tau_d_Nm) const {
  const double u = saturate(u_V, p_.u_max_V);
  const bool has_lag = p_.valve_time_constant_s > 0.0;
  const double spool = has_lag ? x.spool_V : u;
  PlantState dx;
  dx.theta_rad = x.omega_rad_s;
  // Eq. 3-4: I dw/dt = K_T A p_L - b w + tau_d.
  dx.omega_rad_s = (p_.torque_arm_m * p_.ram_area_m2 * x.p_load_Pa -
                    p_.viscous_Nms_per_rad * x.omega_rad_s + tau_d_Nm) /
                   p_.inertia_kgm2;
  // Eq. 5: V_t/(4 beta_e) dp_L/dt = -A K_theta w - C_m p_L + Q_L.
  const double q = loadFlow(spool, x.p_load_Pa);
  dx.p_load_Pa = 4.0 * p_.bulk_modulus_Pa / p_.total_volume_m3 *
                 (-p_.ram_area_m2 * p_.displacement_per_rad_m * x.omega_rad_s -
                  p_.leakage_m3_per_sPa * x.p_load_Pa + q);
  dx.spool_V = has_lag ? (u - x.spool_V) / p_.valve_time_constant_s : 0.0;
  return dx;
}

SemiStrictTerms SwingCylinder::semiStrictTerms(const PlantState& x, double tau_d_Nm,
                                               double pressure_scale_Pa) const {
  // Eq. 10 with x3 = p_L / S_c.
  SemiStrictTerms s;
  const double x3 = x.p_load_Pa / pressure_scale_Pa;
  s.b2 = p_.torque_arm_m * p_.ram_area_m2 * pressure_scale_Pa / p_.inertia_kgm2;
  s.f2 = -(p_.viscous_Nms_per_rad / p_.inertia_kgm2) * x.omega_rad_s;
  s.d2 = tau_d_Nm / p_.inertia_kgm2;
  s.b3 = 4.0 * p_.bulk_modulus_Pa / (p_.total_volume_m3 * pressure_scale_Pa);
  s.f3 = -s.b3 * (p_.ram_area_m2 * p_.displacement_per_rad_m * x.omega_rad_s +
                  p_.leakage_m3_per_sPa * pressure_scale_Pa * x3);
  return s;
}

double SwingCylinder::storedEnergy(const PlantState& x) const {
  return 0.5 * p_.inertia_kgm2 * x.omega_rad_s * x.omega_rad_s +
         p_.total_volume_m3 * p_.torque_arm_m * x.p_load_Pa * x.p_load_Pa /
             (8.0 * p_.bulk_modulus_Pa * p_.displacement_per_rad_m);
}

}  // namespace hydroarc
