#include "hydroarc/model/servo/servo_plant.hpp"

#include <cmath>

namespace hydroarc {

using namespace servo_index;

ServoPlant::ServoPlant(const SwingCylinderParams& cylinder, const ServoPlantParams& servo)
    : mech_(cylinder),
      s_(servo),
      ps_(servo.return_pressure_Pa + cylinder.supply_pressure_Pa),
      akt_(cylinder.ram_area_m2 * cylinder.displacement_per_rad_m),
      kta_(cylinder.torque_arm_m * cylinder.ram_area_m2) {
  const servo::ServoValveParams& v = servo.valve;
  edges_.k = std::sqrt(2.0) * cylinder.valve_gain;
  edges_.p_cr = v.critical_drop_Pa;
  // Q_n = 2 paths (P->A->T, P->B->T) x g (P_s - P_r)/2 at null between blocked ports.
  edges_.leak_g =
      v.null_leakage_m3_s > 0.0 ? v.null_leakage_m3_s / cylinder.supply_pressure_Pa : 0.0;
  edges_.stroke = v.stroke_V > 0.0 ? v.stroke_V : cylinder.u_max_V;
  edges_.bias = v.null_bias_V;
  edges_.o_pa = v.overlap_pa_V;
  edges_.o_at = v.overlap_at_V;
  edges_.o_pb = v.overlap_pb_V;
  edges_.o_bt = v.overlap_bt_V;
  spool_order_ = v.natural_frequency_rad_s > 0.0 ? 2 : cylinder.valve_time_constant_s > 0.0 ? 1 : 0;
}

ServoVector ServoPlant::initialState(double theta_rad, double omega_rad_s, double p_load_Pa,
                                     double spool_V) const {
  const double mid = 0.5 * (ps_ + s_.return_pressure_Pa);
  ServoVector x = ServoVector::Zero();
  x(kTheta) = theta_rad;
  x(kOmega) = omega_rad_s;
  x(kPa) = mid + 0.5 * p_load_Pa;
  x(kPb) = mid - 0.5 * p_load_Pa;
  x(kSpool) = spool_order_ > 0 ? spool_V : 0.0;
  return x;
}

ServoVector ServoPlant::derivative(const ServoVector& x, double u_V, double tau_d_Nm,
                                   ServoTerms* terms) const {
  const SwingCylinderParams& c = mech_.params();
  const double u = saturate(u_V, c.u_max_V);
  const double theta = x(kTheta), w = x(kOmega), pa = x(kPa), pb = x(kPb);
  const double pr = s_.return_pressure_Pa;
  ServoVector dx = ServoVector::Zero();

  // Spool (servo_valve.hpp).
  double spool = u;
  if (spool_order_ == 1) {
    spool = x(kSpool);
    dx(kSpool) = (u - spool) / c.valve_time_constant_s;
  } else if (spool_order_ == 2) {
    spool = x(kSpool);
    const double wv = s_.valve.natural_frequency_rad_s;
    dx(kSpool) = x(kSpoolRate);
    dx(kSpoolRate) = wv * wv * (u - spool) - 2.0 * s_.valve.damping * wv * x(kSpoolRate);
  }
  const servo::ValveFlows q = edges_.flows(spool, ps_, pr, pa, pb);

  // Chambers (chamber.hpp, oil.hpp).
  const double hose = s_.oil.hose_volume_m3;
  const double va = s_.chambers.dead_volume_a_m3 + hose + akt_ * theta;
  const double vb = s_.chambers.dead_volume_b_m3 + hose - akt_ * theta;
  const double beta_a = servo::effectiveBulkModulus(s_.oil, c.bulk_modulus_Pa, pa, va);
  const double beta_b = servo::effectiveBulkModulus(s_.oil, c.bulk_modulus_Pa, pb, vb);
  const double qi = s_.chambers.internal_leakage_m3_per_sPa * (pa - pb);
  const double qea = s_.chambers.external_leakage_m3_per_sPa * (pa - pr);
  const double qeb = s_.chambers.external_leakage_m3_per_sPa * (pb - pr);
  const double kinematic = akt_ * w;  // A dx/dt [m^3/s]
  dx(kPa) = servo::chamberPressureRate(beta_a, va, q.into_a - kinematic - qi - qea);
  dx(kPb) = servo::chamberPressureRate(beta_b, vb, q.into_b + kinematic + qi - qeb);

  // Seal friction (lugre_friction.hpp) at the piston speed K_theta w.
  double friction = 0.0;
  if (s_.friction.on()) {
    const servo::LugreOutput f =
        servo::lugre(s_.friction, x(kBristle), c.displacement_per_rad_m * w, pa + pb);
    dx(kBristle) = f.dz;
    friction = f.force;
  }
  const double stop = s_.stops.on() ? servo::endStopTorque(s_.stops, theta, w) : 0.0;

  // Mechanics (swing_cylinder.hpp's eq. 3 with the arm's effects).
  dx(kTheta) = w;
  double torque =
      kta_ * (pa - pb) - c.viscous_Nms_per_rad * w + tau_d_Nm - c.torque_arm_m * friction + stop;
  if (!mech_.hasArmEffects()) {
    dx(kOmega) = torque / c.inertia_kgm2;  // I(theta) = I: no cos to take
  } else {
    torque +=
        mech_.gravityTorque(theta) + mech_.dragTorque(w) - 0.5 * mech_.inertiaSlope(theta) * w * w;
    dx(kOmega) = torque / mech_.inertiaAt(theta);
  }

  if (terms != nullptr) {
    terms->volume_a_m3 = va;
    terms->volume_b_m3 = vb;
    terms->beta_a_Pa = beta_a;
    terms->beta_b_Pa = beta_b;
    terms->valve = q;
    terms->internal_leak_m3_s = qi;
    terms->external_leak_a_m3_s = qea;
    terms->external_leak_b_m3_s = qeb;
    terms->friction_N = friction;
    terms->stop_torque_Nm = stop;
  }
  return dx;
}

}  // namespace hydroarc
