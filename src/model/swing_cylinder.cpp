#include "hydroarc/model/swing_cylinder.hpp"

#include <algorithm>
#include <cmath>

namespace hydroarc {

SwingCylinder::SwingCylinder(const SwingCylinderParams& params)
    : p_(params),
      gravity_moment_Nm_(
          kStandardGravity *
          (params.link_mass_kg * params.mass_centre_m -
           params.water_density_kg_m3 * params.displaced_volume_m3 * params.buoyancy_centre_m)),
      arm_effects_(params.added_inertia_kgm2 != 0.0 || params.added_inertia_variation_kgm2 != 0.0 ||
                   gravity_moment_Nm_ != 0.0 || params.quadratic_drag_Nms2 != 0.0),
      // The products derivative() would otherwise form at every call, formed
      // here with the same operations in the same order (the same bits).
      torque_per_Pa_(params.torque_arm_m * params.ram_area_m2),
      stiffness_Pa_per_m3_(4.0 * params.bulk_modulus_Pa / params.total_volume_m3),
      neg_kinematic_flow_m3_(-params.ram_area_m2 * params.displacement_per_rad_m) {}

double SwingCylinder::inertiaAt(double theta_rad) const {
  const double c = std::cos(theta_rad + p_.added_inertia_phase_rad);
  return p_.inertia_kgm2 + p_.added_inertia_kgm2 + p_.added_inertia_variation_kgm2 * c * c;
}

double SwingCylinder::inertiaSlope(double theta_rad) const {
  // d/dtheta cos^2(theta + phi) = -sin(2 (theta + phi)).
  return -p_.added_inertia_variation_kgm2 *
         std::sin(2.0 * (theta_rad + p_.added_inertia_phase_rad));
}

double SwingCylinder::gravityTorque(double theta_rad) const {
  return -gravity_moment_Nm_ * std::cos(theta_rad + p_.gravity_angle_offset_rad);
}

double SwingCylinder::dragTorque(double omega_rad_s) const {
  return -p_.quadratic_drag_Nms2 * std::fabs(omega_rad_s) * omega_rad_s;
}

SemiStrictTerms SwingCylinder::semiStrictTerms(const PlantState& x, double tau_d_Nm,
                                               double pressure_scale_Pa) const {
  // Eq. 10 with x3 = p_L / S_c.
  SemiStrictTerms s;
  const double x3 = x.p_load_Pa / pressure_scale_Pa;
  if (!arm_effects_) {
    s.b2 = p_.torque_arm_m * p_.ram_area_m2 * pressure_scale_Pa / p_.inertia_kgm2;
    s.f2 = -(p_.viscous_Nms_per_rad / p_.inertia_kgm2) * x.omega_rad_s;
    s.d2 = tau_d_Nm / p_.inertia_kgm2;
  } else {
    // b2(x1) and f2(x1, x2) of eq. 10 with I(theta): everything but tau_d.
    const double inertia = inertiaAt(x.theta_rad);
    const double w = x.omega_rad_s;
    s.b2 = p_.torque_arm_m * p_.ram_area_m2 * pressure_scale_Pa / inertia;
    s.f2 = (-p_.viscous_Nms_per_rad * w + gravityTorque(x.theta_rad) + dragTorque(w) -
            0.5 * inertiaSlope(x.theta_rad) * w * w) /
           inertia;
    s.d2 = tau_d_Nm / inertia;
  }
  s.b3 = 4.0 * p_.bulk_modulus_Pa / (p_.total_volume_m3 * pressure_scale_Pa);
  s.f3 = -s.b3 * (p_.ram_area_m2 * p_.displacement_per_rad_m * x.omega_rad_s +
                  p_.leakage_m3_per_sPa * pressure_scale_Pa * x3);
  return s;
}

double SwingCylinder::storedEnergy(const PlantState& x) const {
  const double hydraulic = p_.total_volume_m3 * p_.torque_arm_m * x.p_load_Pa * x.p_load_Pa /
                           (8.0 * p_.bulk_modulus_Pa * p_.displacement_per_rad_m);
  if (!arm_effects_) return 0.5 * p_.inertia_kgm2 * x.omega_rad_s * x.omega_rad_s + hydraulic;
  // tau_g = -dU/dtheta with U = g (m l_m - rho V l_b) sin(theta + theta_0).
  const double potential = gravity_moment_Nm_ * std::sin(x.theta_rad + p_.gravity_angle_offset_rad);
  return 0.5 * inertiaAt(x.theta_rad) * x.omega_rad_s * x.omega_rad_s + hydraulic + potential;
}

PlantModes plantModes(const SwingCylinderParams& p) {
  const double inertia = p.inertia_kgm2 + p.added_inertia_kgm2;
  const double stiff = 4.0 * p.bulk_modulus_Pa / p.total_volume_m3;
  // d/dt [w, p_L] = M [w, p_L]
  const double m11 = -p.viscous_Nms_per_rad / inertia;
  const double m12 = p.torque_arm_m * p.ram_area_m2 / inertia;
  const double m21 = -stiff * p.ram_area_m2 * p.displacement_per_rad_m;
  // The valve's flow-pressure coefficient dQ/dp_L at full opening and the
  // maximum-power load pressure (2/3 P_s, so a drop of P_s/3): the oil's
  // damping that the orifice adds, and with it the fastest real mode.
  const double valve_coeff =
      p.valve_gain * p.u_max_V / (2.0 * std::sqrt(p.supply_pressure_Pa / 3.0));
  const double m22 = -stiff * (p.leakage_m3_per_sPa + valve_coeff);
  const double half_trace = 0.5 * (m11 + m22);
  const double det = m11 * m22 - m12 * m21;
  PlantModes modes;
  modes.hydraulic = half_trace + std::sqrt(std::complex<double>(half_trace * half_trace - det));
  // A real pair: the faster of the two is the one that limits the step.
  if (modes.hydraulic.imag() == 0.0) {
    modes.hydraulic = half_trace - std::sqrt(half_trace * half_trace - det);
  }
  if (p.valve_time_constant_s > 0.0) modes.spool = -1.0 / p.valve_time_constant_s;
  return modes;
}

}  // namespace hydroarc
