#pragma once
// The two-chamber servo plant (plant.model = "two_chamber"): the swing
// cylinder's mechanics (swing_cylinder.hpp: inertia, viscous b, the arm's
// underwater effects, the disturbance) driven by two compressible chambers at
// absolute pressure through a four-edge servo-valve, with LuGre seal friction
// and end stops. Components: chamber.hpp, oil.hpp, orifice.hpp,
// servo_valve.hpp, lugre_friction.hpp, end_stop.hpp; equations and sources in
// docs/plant.md. The paper's load-pressure plant (the default) does not use
// any of this.
//   I(theta) dw/dt = K_T A (p_A - p_B) - b w - K_T F_f + tau_stop + tau_arm + tau_d,
//   P_s = P_r + plant.supply_pressure_Pa (the pump's pressure rise).

#include <Eigen/Core>
#include <array>
#include <complex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hydroarc/model/chamber_sensors.hpp"
#include "hydroarc/model/servo/chamber.hpp"
#include "hydroarc/model/servo/end_stop.hpp"
#include "hydroarc/model/servo/lugre_friction.hpp"
#include "hydroarc/model/servo/oil.hpp"
#include "hydroarc/model/servo/servo_valve.hpp"
#include "hydroarc/model/swing_cylinder.hpp"
#include "hydroarc/params/param.hpp"

namespace hydroarc {

/// Which plant a scenario simulates (key plant.model).
enum class PlantModelType { kLoadPressure, kTwoChamber };

template <>
struct ChoiceNames<PlantModelType> {
  static constexpr std::array<std::pair<PlantModelType, std::string_view>, 2> values = {{
      {PlantModelType::kLoadPressure, "load_pressure"},
      {PlantModelType::kTwoChamber, "two_chamber"},
  }};
};

// Keys plant.* of the two-chamber model (X: type, name, default, range, unit, source, description).
#define HYDROARC_SERVO_PLANT(X)                                                                 \
  X(PlantModelType, model, PlantModelType::kLoadPressure, anyValue(), "", "ours",               \
    "load_pressure (the paper's eqs. 3-7, p_L as the state) or two_chamber (p_A, p_B absolute " \
    "through a four-edge servo-valve: plant.chambers, .valve, .friction, .stops, .oil)")        \
  X(double, return_pressure_Pa, 2e5, above(0.0, 1e8), "Pa abs", "ours",                         \
    "two_chamber: return (tank) pressure P_r, absolute: ambient sea pressure plus the "         \
    "compensator's bias; supply P_s = P_r + plant.supply_pressure_Pa")

struct ServoPlantParams {
  HYDROARC_PARAMS(ServoPlantParams, HYDROARC_SERVO_PLANT)
  servo::ChamberParams chambers{};
  servo::ServoValveParams valve{};
  servo::LugreParams friction{};
  servo::EndStopParams stops{};
  servo::OilParams oil{};

  template <class V>
  static void visitMore(V& v) {
    v.block(
        "chambers.", [](auto& s) -> auto& { return s.chambers; });
    v.block(
        "valve.", [](auto& s) -> auto& { return s.valve; });
    v.block(
        "friction.", [](auto& s) -> auto& { return s.friction; });
    v.block(
        "stops.", [](auto& s) -> auto& { return s.stops; });
    v.block(
        "oil.", [](auto& s) -> auto& { return s.oil; });
  }
  bool twoChamber() const { return model == PlantModelType::kTwoChamber; }
};

/// State of the two-chamber plant:
/// [theta rad, w rad/s, p_A Pa abs, p_B Pa abs, x_v V, dx_v/dt V/s, z m].
using ServoVector = Eigen::Matrix<double, 7, 1>;
namespace servo_index {
inline constexpr int kTheta = 0, kOmega = 1, kPa = 2, kPb = 3, kSpool = 4, kSpoolRate = 5,
                     kBristle = 6;
}

/// Everything derivative() forms on its way, for tests and logging.
struct ServoTerms {
  double volume_a_m3 = 0.0, volume_b_m3 = 0.0;
  double beta_a_Pa = 0.0, beta_b_Pa = 0.0;
  servo::ValveFlows valve{};
  double internal_leak_m3_s = 0.0;                                ///< A -> B
  double external_leak_a_m3_s = 0.0, external_leak_b_m3_s = 0.0;  ///< to the return
  double friction_N = 0.0;
  double stop_torque_Nm = 0.0;
};

/// Which of the optional terms a derivative of the two-chamber plant forms: constants of a
/// specialised RK4 step (servo_plant.cpp's table), or kAsk, the plant's own flag at run time.
/// A constant term costs no test, and an absent one no code; the operations are the same.
struct ServoTermSet {
  static constexpr signed char kAsk = -1;
  signed char spool_order = kAsk;                                        ///< 0, 1 or 2
  signed char air = kAsk, isothermal = kAsk, hose = kAsk, floor = kAsk;  ///< 0 off, 1 on
  signed char friction = kAsk, stops = kAsk, arm_effects = kAsk;         ///< 0 off, 1 on
};

class ServoPlant {
 public:
  ServoPlant(const SwingCylinderParams& cylinder, const ServoPlantParams& servo);

  const SwingCylinderParams& cylinder() const { return mech_.params(); }
  const ServoPlantParams& params() const { return s_; }
  double supplyPressure() const { return ps_; }
  double returnPressure() const { return s_.return_pressure_Pa; }
  /// 0: the spool follows the command; 1: first-order lag; 2: second order.
  int spoolOrder() const { return spool_order_; }

  /// The state at rest with load pressure p_L split symmetrically about the
  /// mid pressure (P_s + P_r)/2, and the spool at spool_V.
  ServoVector initialState(double theta_rad, double omega_rad_s, double p_load_Pa,
                           double spool_V) const;

  /// Right-hand side for the held command u_V [V] (saturated here) and
  /// disturbance torque tau_d [N m]; terms, when given, receives the parts.
  ServoVector derivative(const ServoVector& x, double u_V, double tau_d_Nm,
                         ServoTerms* terms = nullptr) const;

  /// The true terms of the paper's eq. 10 for the two-chamber plant (logging only), in the
  /// controller's scaled units x3 = p_L/S_c, p_L = p_A - p_B: the load-pressure equivalent
  /// of the two chambers (docs/plant.md, "True terms"), with a = beta_A/V_A, b = beta_B/V_B,
  ///   dx3/dt = f3 + b3 q,   b3 = (a + b)/S_c,   q = (a Q_A - b Q_B)/(a + b),
  ///   f3 = -b3 (A K_theta w + C_i p_L) - C_e (a (p_A - P_r) - b (p_B - P_r))/S_c,
  ///   dw/dt = f2 + b2 x3 + d2,  b2 = K_T A S_c/I(theta),  d2 = tau_d/I(theta),
  ///   f2 = (-b w + tau_arm - K_T F_f + tau_stop)/I(theta).
  /// f3 and b3 depend on the state alone; the command enters dx3/dt through q alone.
  SemiStrictTerms semiStrictTerms(const ServoVector& x, double tau_d_Nm,
                                  double pressure_scale_Pa) const;
  /// q [m^3/s] of semiStrictTerms at the state x with the command u_V [V] held.
  double loadFlow(const ServoVector& x, double u_V) const;

  /// The disturbance torque [N m] at the start, the middle and the end of an RK4 step.
  struct StageTorques {
    double start = 0.0, mid = 0.0, end = 0.0;
  };
  /// One RK4 step of h_s [s] with the command u_V held: sim/rk4.hpp's rk4Step of
  /// derivative(), bit for bit, with the derivative inlined into the stages.
  /// The step is the one specialised for the plant's terms (chosen at construction).
  ServoVector rk4Step(const ServoVector& x, double u_V, double h_s,
                      const StageTorques& tau_d_Nm) const {
    return step_(*this, x, u_V, h_s, tau_d_Nm);
  }
  /// The plant's terms (each 0 or 1, the spool's order), and whether rk4Step has a step
  /// specialised for them (otherwise it asks the plant for every flag).
  ServoTermSet termSet() const;
  bool hasSpecialisedStep() const;

 private:
  // The right-hand side with the command already saturated and the terms of F fixed; without
  // kValve, no spool and no valve flows (the true terms read neither).
  template <ServoTermSet F, bool kValve = true>
  ServoVector rate(const ServoVector& x, double u_sat_V, double tau_d_Nm, ServoTerms* terms) const;
  template <ServoTermSet F>
  static ServoVector stepWith(const ServoPlant& p, const ServoVector& x, double u_V, double h_s,
                              const StageTorques& tau_d_Nm);
  using StepFn = ServoVector (*)(const ServoPlant&, const ServoVector&, double, double,
                                 const StageTorques&);

  SwingCylinder mech_;  // inertia, arm effects
  ServoPlantParams s_;
  servo::MeteringEdges edges_;
  double ps_ = 0.0;   // P_s [Pa abs]
  double akt_ = 0.0;  // A K_theta [m^3/rad]
  double kta_ = 0.0;  // K_T A [N m/Pa]
  servo::OilModel oil_;
  double va0_ = 0.0, vb0_ = 0.0;  // V_A0 + V_hose, V_B0 + V_hose [m^3]
  int spool_order_ = 0;
  double spool_wv2_ = 0.0, spool_2zwv_ = 0.0;  // w_v^2 [1/s^2], 2 zeta w_v [1/s]
  StepFn step_ = nullptr;
};

/// One linearised mode of the plant with the keys that set it, for the
/// stable-step check.
struct NamedMode {
  std::string name;
  std::complex<double> lambda;  ///< [1/s]
  std::string keys;
};

/// The two-chamber plant's fast modes, each an upper bound over its operating
/// range (docs/plant.md): hydraulic (at the stops' worst volumes, full valve
/// opening), laminar orifice (each chamber's pressure with the edges' slope at
/// zero drop), bristle (sigma_0 v_max / F_c0 at the no-load speed, and the
/// pre-sliding oscillation), end stops, spool, pressure floor.
std::vector<NamedMode> servoPlantModes(const SwingCylinderParams& cyl, const ServoPlantParams& s);

/// Relations of the two-chamber keys: both chambers above their minimum volume
/// between the stops, stops around the initial angle, overlaps inside the
/// stroke, vapour < return, one spool model. Throws ConfigError naming the keys.
void checkServoRelations(const SwingCylinderParams& cyl, const ServoPlantParams& s,
                         double initial_angle_rad);

/// Chamber pressure sensors exist only on the two-chamber plant.
void checkChamberSensors(const ServoPlantParams& s, const ChamberSensorParams& a,
                         const ChamberSensorParams& b);

}  // namespace hydroarc
