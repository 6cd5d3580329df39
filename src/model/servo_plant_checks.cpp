// The two-chamber plant's relations between keys and its fast modes for the
// stable-step check (docs/plant.md, "Stable step").
#include <algorithm>
#include <cmath>

#include "hydroarc/model/servo/servo_plant.hpp"

namespace hydroarc {
namespace {

// The upper eigenvalue of lambda^2 + a lambda + b = 0 (the faster one if both are real).
std::complex<double> fasterRoot(double a, double b) {
  const double half = -0.5 * a;
  const double disc = half * half - b;
  if (disc >= 0.0) return {half - std::sqrt(disc), 0.0};
  return {half, std::sqrt(-disc)};
}

double strokeOf(const SwingCylinderParams& c, const ServoPlantParams& s) {
  return s.valve.stroke_V > 0.0 ? s.valve.stroke_V : c.u_max_V;
}

// The largest sum of the openings of chamber A's (or B's) two edges over the
// stroke: a convex function of x, so largest at an end.
double largestOpening(double stroke, double o_in_pos, double o_out_neg) {
  const auto sum = [&](double x) {
    return servo::edgeOpening(x, o_in_pos) + servo::edgeOpening(-x, o_out_neg);
  };
  return std::max(sum(stroke), sum(-stroke));
}

}  // namespace

std::vector<NamedMode> servoPlantModes(const SwingCylinderParams& c, const ServoPlantParams& s) {
  std::vector<NamedMode> modes;
  const double inertia = c.inertia_kgm2 + c.added_inertia_kgm2;
  const double akt = c.ram_area_m2 * c.displacement_per_rad_m;
  const double hose = s.oil.hose_volume_m3;
  // The least volumes of each chamber between the stops, and 1/V_A + 1/V_B at
  // its largest (convex in theta: at a stop).
  const double va_min = s.chambers.dead_volume_a_m3 + hose + akt * s.stops.lower_rad;
  const double vb_min = s.chambers.dead_volume_b_m3 + hose - akt * s.stops.upper_rad;
  const auto inv_sum = [&](double th) {
    return 1.0 / (s.chambers.dead_volume_a_m3 + hose + akt * th) +
           1.0 / (s.chambers.dead_volume_b_m3 + hose - akt * th);
  };
  const double beta = c.bulk_modulus_Pa;  // air, hose and floor only lower it
  const double stiff = beta * std::max(inv_sum(s.stops.lower_rad), inv_sum(s.stops.upper_rad));
  const double sigma2 = s.friction.on() ? s.friction.viscous_Ns_per_m : 0.0;
  // Hydraulic: as plantModes, 4 beta/V_t -> beta (1/V_A + 1/V_B).
  {
    const double kc = c.valve_gain * c.u_max_V / (2.0 * std::sqrt(c.supply_pressure_Pa / 3.0));
    const double m11 =
        -(c.viscous_Nms_per_rad + c.torque_arm_m * sigma2 * c.displacement_per_rad_m) / inertia;
    const double m12 = c.torque_arm_m * c.ram_area_m2 / inertia;
    const double m21 = -stiff * akt;
    const double m22 = -stiff * (s.chambers.internal_leakage_m3_per_sPa +
                                 0.5 * s.chambers.external_leakage_m3_per_sPa + kc);
    modes.push_back({"hydraulic", fasterRoot(-(m11 + m22), m11 * m22 - m12 * m21),
                     "plant.bulk_modulus_Pa, plant.chambers.dead_volume_a_m3, "
                     "plant.chambers.dead_volume_b_m3, plant.stops.lower_rad/upper_rad"});
  }
  // Laminar orifice: each chamber's pressure alone, edges at their laminar slope at zero drop.
  {
    const double k = std::sqrt(2.0) * c.valve_gain;
    const double slope0 = servo::orificeRootSlope(0.0, s.valve.critical_drop_Pa);
    const double g = s.valve.null_leakage_m3_s / c.supply_pressure_Pa;
    const double stroke = strokeOf(c, s);
    const double ci = s.chambers.internal_leakage_m3_per_sPa;
    const double ce = s.chambers.external_leakage_m3_per_sPa;
    const double ga =
        k * largestOpening(stroke, s.valve.overlap_pa_V, s.valve.overlap_at_V) * slope0 + 2.0 * g +
        ci + ce;
    const double gb =
        k * largestOpening(stroke, s.valve.overlap_bt_V, s.valve.overlap_pb_V) * slope0 + 2.0 * g +
        ci + ce;
    const double lam = -beta * std::max(ga / va_min + ci / vb_min, gb / vb_min + ci / va_min);
    modes.push_back({"laminar orifice",
                     {lam, 0.0},
                     "plant.valve.critical_drop_Pa, plant.valve_gain, plant.chambers.*leakage*, "
                     "plant.valve.null_leakage_m3_s, plant.chambers.dead_volume_a_m3/b_m3"});
  }
  // The no-load piston speed bounds the speed the valve can drive [m/s].
  const double v_max = c.valve_gain * c.u_max_V * std::sqrt(c.supply_pressure_Pa) / c.ram_area_m2;
  if (s.friction.on()) {
    const double s0 = s.friction.bristle_stiffness_N_per_m;
    modes.push_back({"bristle (sliding)",
                     {-s0 * v_max / s.friction.coulomb_N, 0.0},
                     "plant.friction.bristle_stiffness_N_per_m, plant.friction.coulomb_N"});
    const double kk = c.torque_arm_m * c.displacement_per_rad_m;  // joint per axial
    modes.push_back(
        {"bristle (pre-sliding)",
         fasterRoot((c.viscous_Nms_per_rad + kk * (s.friction.bristle_damping_Ns_per_m + sigma2)) /
                        inertia,
                    kk * s0 / inertia),
         "plant.friction.bristle_stiffness_N_per_m, plant.friction.bristle_damping_Ns_per_m"});
  }
  if (s.stops.on()) {
    modes.push_back({"end stop",
                     fasterRoot((c.viscous_Nms_per_rad + s.stops.damping_Nms_per_rad) / inertia,
                                s.stops.stiffness_Nm_per_rad / inertia),
                     "plant.stops.stiffness_Nm_per_rad, plant.stops.damping_Nms_per_rad"});
  }
  if (s.valve.natural_frequency_rad_s > 0.0) {
    const double wv = s.valve.natural_frequency_rad_s;
    modes.push_back({"spool", fasterRoot(2.0 * s.valve.damping * wv, wv * wv),
                     "plant.valve.natural_frequency_rad_s, plant.valve.damping"});
  } else if (c.valve_time_constant_s > 0.0) {
    modes.push_back(
        {"spool lag", {-1.0 / c.valve_time_constant_s, 0.0}, "plant.valve_time_constant_s"});
  }
  if (s.oil.floor_width_Pa > 0.0) {
    // d(dp/dt)/dp near the floor: s'(u) <= 3/2 per width, times beta/V and the
    // largest net outflow. Near the floor (below the return) every valve edge
    // and the rod seal feed the chamber; what drains it is the piston's motion
    // (bounded by the no-load speed) and the cross-piston leakage.
    const double ps = s.return_pressure_Pa + c.supply_pressure_Pa;
    const double q_max = akt * v_max / c.displacement_per_rad_m +
                         s.chambers.internal_leakage_m3_per_sPa * (ps - s.oil.vapour_pressure_Pa);
    modes.push_back({"pressure floor",
                     {-1.5 / s.oil.floor_width_Pa * beta / std::min(va_min, vb_min) * q_max, 0.0},
                     "plant.oil.floor_width_Pa, plant.chambers.dead_volume_a_m3/b_m3"});
  }
  return modes;
}

void checkChamberSensors(const ServoPlantParams& s, const ChamberSensorParams& a,
                         const ChamberSensorParams& b) {
  if (s.twoChamber()) return;
  const char* allowed =
      "false unless plant.model = \"two_chamber\" (a chamber sensor needs chambers)";
  if (a.enabled) throw ConfigError("sensors.chamber_a.enabled", "true", allowed);
  if (b.enabled) throw ConfigError("sensors.chamber_b.enabled", "true", allowed);
}

void checkServoRelations(const SwingCylinderParams& c, const ServoPlantParams& s,
                         double initial_angle_rad) {
  const servo::EndStopParams& st = s.stops;
  if (!(st.lower_rad < st.upper_rad)) {
    relationError("plant.stops.upper_rad", st.upper_rad,
                  "> plant.stops.lower_rad = " + formatDouble(st.lower_rad));
  }
  if (!(initial_angle_rad >= st.lower_rad && initial_angle_rad <= st.upper_rad)) {
    relationError("plant.initial_angle_rad", initial_angle_rad,
                  "within the end stops [plant.stops.lower_rad, plant.stops.upper_rad] = [" +
                      formatDouble(st.lower_rad) + ", " + formatDouble(st.upper_rad) + "] rad");
  }
  const double akt = c.ram_area_m2 * c.displacement_per_rad_m;
  const double hose = s.oil.hose_volume_m3;
  const double vmin = s.chambers.min_volume_m3;
  const double need_a = vmin - hose - akt * st.lower_rad;
  if (!(s.chambers.dead_volume_a_m3 >= need_a)) {
    relationError(
        "plant.chambers.dead_volume_a_m3", s.chambers.dead_volume_a_m3,
        ">= " + formatDouble(need_a) + " m^3: chamber A must hold plant.chambers.min_volume_m3 = " +
            formatDouble(vmin) + " m^3 at plant.stops.lower_rad = " + formatDouble(st.lower_rad) +
            " rad (V_A = V_A0 + V_hose + A K_theta theta)");
  }
  const double need_b = vmin - hose + akt * st.upper_rad;
  if (!(s.chambers.dead_volume_b_m3 >= need_b)) {
    relationError(
        "plant.chambers.dead_volume_b_m3", s.chambers.dead_volume_b_m3,
        ">= " + formatDouble(need_b) + " m^3: chamber B must hold plant.chambers.min_volume_m3 = " +
            formatDouble(vmin) + " m^3 at plant.stops.upper_rad = " + formatDouble(st.upper_rad) +
            " rad (V_B = V_B0 + V_hose - A K_theta theta)");
  }
  const double stroke = strokeOf(c, s);
  const std::pair<const char*, double> overlaps[] = {
      {"plant.valve.overlap_pa_V", s.valve.overlap_pa_V},
      {"plant.valve.overlap_at_V", s.valve.overlap_at_V},
      {"plant.valve.overlap_pb_V", s.valve.overlap_pb_V},
      {"plant.valve.overlap_bt_V", s.valve.overlap_bt_V}};
  for (const auto& [key, o] : overlaps) {
    if (!(std::fabs(o) < stroke)) {
      relationError(key, o,
                    "|overlap| < the stroke " + formatDouble(stroke) +
                        " V (plant.valve.stroke_V, 0 = plant.u_max_V)");
    }
  }
  if (!(std::fabs(s.valve.null_bias_V) < stroke)) {
    relationError("plant.valve.null_bias_V", s.valve.null_bias_V,
                  "|bias| < the stroke " + formatDouble(stroke) + " V");
  }
  if (!(s.oil.vapour_pressure_Pa + s.oil.floor_width_Pa < s.return_pressure_Pa)) {
    relationError("plant.oil.vapour_pressure_Pa", s.oil.vapour_pressure_Pa,
                  "vapour_pressure_Pa + plant.oil.floor_width_Pa < plant.return_pressure_Pa = " +
                      formatDouble(s.return_pressure_Pa) + " Pa (vapour < return < supply)");
  }
  if (s.valve.natural_frequency_rad_s > 0.0 && c.valve_time_constant_s > 0.0) {
    relationError("plant.valve.natural_frequency_rad_s", s.valve.natural_frequency_rad_s,
                  "0 while plant.valve_time_constant_s = " + formatDouble(c.valve_time_constant_s) +
                      " s is set (one spool model: first order or second order, not both)");
  }
}

}  // namespace hydroarc
