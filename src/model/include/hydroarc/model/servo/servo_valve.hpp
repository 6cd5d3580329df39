#pragma once
// The servo-valve of the two-chamber plant: spool dynamics and four metering
// edges (Merritt 1967, on valves; Jelali & Kroll 2003; the second-order
// spool is the usual fit to a servo-valve's frequency response, e.g. Moog's
// data sheets).
// Spool position x_v in volts of command (x_v = u at rest): none (x_v = u,
// the paper's eq. 7), first order (plant.valve_time_constant_s: tau dx_v/dt =
// u - x_v) or second order (natural frequency w_v, damping zeta):
//   d^2x_v/dt^2 = w_v^2 (u - x_v) - 2 zeta w_v dx_v/dt.
// Metering position x_m = clamp(x_v + b_0, -s, s): null bias b_0, stroke s
// (the sleeve's ports are fully open past it). Edges, openings in volts:
//   P->A: max(0,  x_m - o_PA),   A->T: max(0, -x_m - o_AT),
//   P->B: max(0, -x_m - o_PB),   B->T: max(0,  x_m - o_BT),
// each through the orifice law (orifice.hpp), plus a laminar null leakage
// g dp on every edge, g = Q_n / (P_s - P_r) so that the total leakage from
// supply to return at null between blocked ports is Q_n.

#include <algorithm>

#include "hydroarc/model/servo/orifice.hpp"
#include "hydroarc/params/param.hpp"

namespace hydroarc::servo {

// Keys plant.valve.* (X: type, name, default, range, unit, source, description).
#define HYDROARC_SERVO_VALVE(X)                                                              \
  X(double, critical_drop_Pa, 1e5, above(0.0, 1e7), "Pa", "ours",                            \
    "p_cr: below this drop an edge's flow follows the C1 cubic through 0 instead of sqrt")   \
  X(double, overlap_pa_V, 0.0, within(-10.0, 10.0), "V", "ours",                             \
    "overlap of edge P->A in volts of spool travel (> 0 deadband, < 0 underlap)")            \
  X(double, overlap_at_V, 0.0, within(-10.0, 10.0), "V", "ours", "overlap of edge A->T [V]") \
  X(double, overlap_pb_V, 0.0, within(-10.0, 10.0), "V", "ours", "overlap of edge P->B [V]") \
  X(double, overlap_bt_V, 0.0, within(-10.0, 10.0), "V", "ours", "overlap of edge B->T [V]") \
  X(double, null_bias_V, 0.0, within(-10.0, 10.0), "V", "ours",                              \
    "spool offset b_0 at zero command, in volts of travel")                                  \
  X(double, null_leakage_m3_s, 0.0, atLeast(0.0, 1e-3), "m^3/s", "ours",                     \
    "Q_n: supply-to-return leakage at null, ports blocked, at plant.supply_pressure_Pa")     \
  X(double, natural_frequency_rad_s, 0.0, atLeast(0.0, 1e5), "rad/s", "ours",                \
    "w_v of the 2nd-order spool (0 = none; not with plant.valve_time_constant_s)")           \
  X(double, damping, 0.7, above(0.0, 10.0), "", "ours",                                      \
    "damping ratio zeta of the 2nd-order spool")                                             \
  X(double, stroke_V, 0.0, atLeast(0.0, 100.0), "V", "ours",                                 \
    "stroke limit s of the metering position, in volts of travel (0 = plant.u_max_V)")

struct ServoValveParams {
  HYDROARC_PARAMS(ServoValveParams, HYDROARC_SERVO_VALVE)
};

/// The valve's flows into chamber A and chamber B [m^3/s].
struct ValveFlows {
  double into_a = 0.0;
  double into_b = 0.0;
};

/// Everything the metering needs, formed once.
struct MeteringEdges {
  double k = 0.0;       ///< sqrt(2) K_q K_v [m^3/(s V sqrt(Pa))]
  double p_cr = 1.0;    ///< [Pa]
  double leak_g = 0.0;  ///< null-leakage conductance per edge [m^3/(s Pa)]
  double stroke = 1.0;  ///< [V]
  double bias = 0.0;    ///< [V]
  double o_pa = 0.0, o_at = 0.0, o_pb = 0.0, o_bt = 0.0;  ///< [V]

  double meteringPosition(double spool_V) const {
    return std::clamp(spool_V + bias, -stroke, stroke);
  }

  /// Flows into A and B for the spool at spool_V [V], supply P_s and return
  /// P_r [Pa abs], chamber pressures p_A, p_B [Pa abs].
  ValveFlows flows(double spool_V, double ps, double pr, double pa, double pb) const {
    const double x = meteringPosition(spool_V);
    const double q_pa = edgeFlow(k, edgeOpening(x, o_pa), ps - pa, p_cr, leak_g);
    const double q_at = edgeFlow(k, edgeOpening(-x, o_at), pa - pr, p_cr, leak_g);
    const double q_pb = edgeFlow(k, edgeOpening(-x, o_pb), ps - pb, p_cr, leak_g);
    const double q_bt = edgeFlow(k, edgeOpening(x, o_bt), pb - pr, p_cr, leak_g);
    return ValveFlows{q_pa - q_at, q_pb - q_bt};
  }
};

}  // namespace hydroarc::servo
