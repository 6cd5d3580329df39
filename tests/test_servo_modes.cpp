// The two-chamber servo plant's fast modes (servoPlantModes, what the stable-step
// check of validate() bounds the plant step by) against their closed forms, written
// out here. Equations: docs/plant.md, "Stable step".
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "hydroarc/model/servo/servo_plant.hpp"

using namespace hydroarc;

namespace {

// The faster root of lambda^2 + a lambda + b (the upper one of a complex pair).
std::complex<double> rootOf(double a, double b) {
  const double d = 0.25 * a * a - b;
  return d >= 0.0 ? std::complex<double>(-0.5 * a - std::sqrt(d), 0.0)
                  : std::complex<double>(-0.5 * a, std::sqrt(-d));
}

std::complex<double> modeNamed(const std::vector<NamedMode>& modes, const std::string& name) {
  for (const NamedMode& m : modes)
    if (m.name == name) return m.lambda;
  ADD_FAILURE() << "no mode '" << name << "'";
  return {};
}

}  // namespace

// Every fast mode of the stable-step check against its closed form (docs/plant.md,
// "Stable step"), written out here, on a plant where every term of every mode is
// non-zero and the two chambers differ: added inertia, asymmetric dead volumes,
// overlaps and stops, leakage, hoses, friction, stops, a 2nd-order spool, the floor.
TEST(ServoModes, EachModeIsItsClosedForm) {
  SwingCylinderParams c;
  c.added_inertia_kgm2 = 0.01;
  ServoPlantParams s;
  s.model = PlantModelType::kTwoChamber;
  s.chambers.dead_volume_a_m3 = 6e-5;
  s.chambers.dead_volume_b_m3 = 9e-5;
  s.chambers.internal_leakage_m3_per_sPa = 2e-12;
  s.chambers.external_leakage_m3_per_sPa = 1e-12;
  s.oil.hose_volume_m3 = 1e-5;
  s.stops.lower_rad = -0.6;
  s.stops.upper_rad = 0.8;
  s.stops.stiffness_Nm_per_rad = 1e5;
  s.stops.damping_Nms_per_rad = 30.0;
  s.valve.overlap_pa_V = 0.05;
  s.valve.overlap_at_V = -0.02;
  s.valve.overlap_pb_V = 0.01;
  s.valve.overlap_bt_V = 0.03;
  s.valve.null_leakage_m3_s = 1e-6;
  s.valve.critical_drop_Pa = 2e5;
  s.valve.natural_frequency_rad_s = 600.0;
  s.valve.damping = 0.6;
  s.friction.bristle_stiffness_N_per_m = 1e6;
  s.friction.bristle_damping_Ns_per_m = 300.0;
  s.friction.viscous_Ns_per_m = 50.0;
  s.friction.coulomb_N = 80.0;
  const std::vector<NamedMode> modes = servoPlantModes(c, s);

  const double I = 0.022 + 0.01, akt = c.ram_area_m2 * c.displacement_per_rad_m;
  const double va0 = 6e-5 + 1e-5, vb0 = 9e-5 + 1e-5;
  const double va_min = va0 + akt * (-0.6), vb_min = vb0 - akt * 0.8;
  const double inv_lo = 1.0 / (va0 - 0.6 * akt) + 1.0 / (vb0 + 0.6 * akt);
  const double inv_hi = 1.0 / (va0 + 0.8 * akt) + 1.0 / (vb0 - 0.8 * akt);
  const double stiff = c.bulk_modulus_Pa * std::max(inv_lo, inv_hi);
  const double rel = 1e-12;
  const auto near = [&](std::complex<double> got, std::complex<double> want, const char* what) {
    EXPECT_NEAR(got.real(), want.real(), rel * std::abs(want)) << what;
    EXPECT_NEAR(got.imag(), want.imag(), rel * std::abs(want)) << what;
  };
  {  // hydraulic: [w, p_L] with the stiffest chambers, K_c at full opening and P_s/3
    const double kc = c.valve_gain * c.u_max_V / (2.0 * std::sqrt(c.supply_pressure_Pa / 3.0));
    const double m11 =
        -(c.viscous_Nms_per_rad + c.torque_arm_m * 50.0 * c.displacement_per_rad_m) / I;
    const double m12 = c.torque_arm_m * c.ram_area_m2 / I, m21 = -stiff * akt;
    const double m22 = -stiff * (2e-12 + 0.5 * 1e-12 + kc);
    near(modeNamed(modes, "hydraulic"), rootOf(-(m11 + m22), m11 * m22 - m12 * m21), "hydraulic");
  }
  {  // laminar orifice: each chamber alone, both its edges at their widest, slope 5/(4 sqrt p_cr)
    const double k = std::sqrt(2.0) * c.valve_gain * 1.25 / std::sqrt(2e5);
    const double stroke = c.u_max_V, g = 1e-6 / c.supply_pressure_Pa;
    // A: P->A opens for x > 0.05, A->T for -x > -0.02 (underlapped); at x = +-stroke.
    const double open_a = std::max((stroke - 0.05) + 0.0, 0.0 + (stroke + 0.02));
    const double open_b = std::max((stroke - 0.03) + 0.0, 0.0 + (stroke - 0.01));
    const double ga = k * open_a + 2.0 * g + 2e-12 + 1e-12;
    const double gb = k * open_b + 2.0 * g + 2e-12 + 1e-12;
    const double lam =
        -c.bulk_modulus_Pa * std::max(ga / va_min + 2e-12 / vb_min, gb / vb_min + 2e-12 / va_min);
    near(modeNamed(modes, "laminar orifice"), {lam, 0.0}, "laminar orifice");
  }
  const double v_max = c.valve_gain * c.u_max_V * std::sqrt(c.supply_pressure_Pa) / c.ram_area_m2;
  near(modeNamed(modes, "bristle (sliding)"), {-1e6 * v_max / 80.0, 0.0}, "bristle (sliding)");
  const double kk = c.torque_arm_m * c.displacement_per_rad_m;
  near(modeNamed(modes, "bristle (pre-sliding)"),
       rootOf((c.viscous_Nms_per_rad + kk * (300.0 + 50.0)) / I, kk * 1e6 / I), "pre-sliding");
  near(modeNamed(modes, "end stop"), rootOf((c.viscous_Nms_per_rad + 30.0) / I, 1e5 / I), "stop");
  near(modeNamed(modes, "spool"), rootOf(2.0 * 0.6 * 600.0, 600.0 * 600.0), "spool");
  {  // floor: slope 3/2 per width x beta / V_min x the largest draining flow
    const double ps = s.return_pressure_Pa + c.supply_pressure_Pa;
    const double q =
        akt * v_max / c.displacement_per_rad_m + 2e-12 * (ps - s.oil.vapour_pressure_Pa);
    near(modeNamed(modes, "pressure floor"),
         {-1.5 / s.oil.floor_width_Pa * c.bulk_modulus_Pa / std::min(va_min, vb_min) * q, 0.0},
         "pressure floor");
  }
  // A first-order lag instead of the 2nd-order spool: its own mode, and no spool mode.
  s.valve.natural_frequency_rad_s = 0.0;
  c.valve_time_constant_s = 2e-3;
  const std::vector<NamedMode> lag = servoPlantModes(c, s);
  near(modeNamed(lag, "spool lag"), {-500.0, 0.0}, "spool lag");
  for (const NamedMode& m : lag) EXPECT_NE(m.name, "spool");
}

TEST(ServoModes, TheLaminarModeIsTheFasterChambersWhicheverItIs) {
  // The laminar mode takes the larger of chamber A's and B's rates: each
  // chamber's branch is checked where it is the larger one (mirrored plants).
  SwingCylinderParams c;
  const double akt = c.ram_area_m2 * c.displacement_per_rad_m;
  const double k = std::sqrt(2.0) * c.valve_gain * 1.25 / std::sqrt(2e5);
  const double stroke = c.u_max_V;
  for (const bool small_b : {false, true}) {
    ServoPlantParams s;
    s.model = PlantModelType::kTwoChamber;
    s.chambers.dead_volume_a_m3 = small_b ? 9e-5 : 3e-5;
    s.chambers.dead_volume_b_m3 = small_b ? 3e-5 : 9e-5;
    s.stops.lower_rad = -0.5;
    s.stops.upper_rad = 0.5;
    // Each chamber's edges overlapped, the small chamber's least (its opening the widest).
    s.valve.overlap_pa_V = small_b ? 0.2 : 0.05;
    s.valve.overlap_bt_V = small_b ? 0.05 : 0.2;
    s.valve.overlap_at_V = 0.3;
    s.valve.overlap_pb_V = 0.3;
    s.valve.critical_drop_Pa = 2e5;
    const double va_min = s.chambers.dead_volume_a_m3 - 0.5 * akt;
    const double vb_min = s.chambers.dead_volume_b_m3 - 0.5 * akt;
    // Each chamber's opening at its widest: one edge at +stroke, the other at -stroke.
    const double ga = k * std::max(stroke - s.valve.overlap_pa_V, stroke - s.valve.overlap_at_V);
    const double gb = k * std::max(stroke - s.valve.overlap_bt_V, stroke - s.valve.overlap_pb_V);
    const double rate_a = ga / va_min, rate_b = gb / vb_min;
    ASSERT_EQ(small_b, rate_b > rate_a);
    const std::complex<double> got = modeNamed(servoPlantModes(c, s), "laminar orifice");
    EXPECT_NEAR(got.real(), -c.bulk_modulus_Pa * std::max(rate_a, rate_b),
                1e-12 * c.bulk_modulus_Pa * std::max(rate_a, rate_b))
        << (small_b ? "B" : "A");
  }
}
