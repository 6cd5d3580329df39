#pragma once
// The two chambers of the cylinder with absolute pressures (Merritt 1967,
// the continuity equation of each chamber before the symmetric reduction to p_L;
// Yao, Bu, Reedy & Chiu 2000), piston travel x = K_theta theta [m]:
//   V_A = V_A0 + V_hose + A x,   V_B = V_B0 + V_hose - A x,
//   (V_A/beta_A) dp_A/dt = Q_A - A dx/dt - C_i (p_A - p_B) - C_e (p_A - P_r),
//   (V_B/beta_B) dp_B/dt = Q_B + A dx/dt + C_i (p_A - p_B) - C_e (p_B - P_r),
// Q_A, Q_B the valve's flows into the chambers, C_i the cross-piston leakage,
// C_e each chamber's leakage past the rod seal to the return (the case drain).

#include "hydroarc/params/param.hpp"

namespace hydroarc::servo {

// Keys plant.chambers.* (X: type, name, default, range, unit, source, description).
#define HYDROARC_SERVO_CHAMBERS(X)                                                      \
  X(double, dead_volume_a_m3, 8e-5, above(0.0, 1e-2), "m^3", "ours",                    \
    "V_A0: volume of chamber A (with its port) at theta = 0")                           \
  X(double, dead_volume_b_m3, 8e-5, above(0.0, 1e-2), "m^3", "ours",                    \
    "V_B0: volume of chamber B (with its port) at theta = 0")                           \
  X(double, min_volume_m3, 5e-6, above(0.0, 1e-2), "m^3", "ours",                       \
    "least volume either chamber may reach between the end stops (refused otherwise)")  \
  X(double, internal_leakage_m3_per_sPa, 0.0, atLeast(0.0, 1e-8), "m^3/(s Pa)", "ours", \
    "C_i: leakage across the piston, C_i (p_A - p_B) from A to B (0 = none)")           \
  X(double, external_leakage_m3_per_sPa, 0.0, atLeast(0.0, 1e-8), "m^3/(s Pa)", "ours", \
    "C_e: leakage of each chamber to the return, C_e (p - P_r) (0 = none)")

struct ChamberParams {
  HYDROARC_PARAMS(ChamberParams, HYDROARC_SERVO_CHAMBERS)
};

/// dp/dt of one chamber [Pa/s]: beta/V times its net inflow [m^3/s].
inline double chamberPressureRate(double beta_Pa, double volume_m3, double net_inflow_m3_s) {
  return beta_Pa / volume_m3 * net_inflow_m3_s;
}

}  // namespace hydroarc::servo
