#include "hydroarc/io/config.hpp"

#include <toml++/toml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>

namespace hydroarc {

ConfigError::ConfigError(std::string key, std::string value, std::string allowed)
    : std::runtime_error("config key '" + key + "' = " + value + ": " +
                         (allowed.rfind("no such key", 0) == 0 ? allowed : "allowed " + allowed)),
      key_(std::move(key)),
      value_(std::move(value)),
      allowed_(std::move(allowed)) {}

std::string formatDouble(double v) {
  if (v == 0.0) v = 0.0;  // print -0 as 0
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

enum class Type { kReal, kInt, kBool, kString, kChoice };

struct Spec {
  std::string key;
  Type type = Type::kReal;
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
  std::vector<std::string> choices;
  std::string unit, source, doc;
  std::function<double&(Scenario&)> real;
  std::function<int&(Scenario&)> integer;
  std::function<bool&(Scenario&)> boolean;
  std::function<std::string&(Scenario&)> text;
  std::function<void(Scenario&, const std::string&)> set_choice;
  std::function<std::string(const Scenario&)> get_choice;

  std::string allowed() const {
    switch (type) {
      case Type::kBool:
        return "true or false";
      case Type::kString:
        return "any string";
      case Type::kChoice: {
        std::string s = "one of";
        for (const auto& c : choices) s += " \"" + c + "\"";
        return s;
      }
      default:
        break;
    }
    std::string what = type == Type::kInt ? "an integer" : "a finite number";
    if (lo > -kInf && hi < kInf) {
      what += std::string(" in ") + (lo_open ? "(" : "[") + formatDouble(lo) + ", " +
              formatDouble(hi) + (hi_open ? ")" : "]");
    } else if (lo > -kInf) {
      what += (lo_open ? " > " : " >= ") + formatDouble(lo);
    } else if (hi < kInf) {
      what += (hi_open ? " < " : " <= ") + formatDouble(hi);
    }
    if (!unit.empty()) what += " [" + unit + "]";
    return what;
  }

  void checkRange(double v, const std::string& shown) const {
    const bool ok =
        std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (!ok) throw ConfigError(key, shown, allowed());
  }
};

using Ref = std::function<double&(Scenario&)>;

class Registry {
 public:
  Registry() { build(); }
  const std::vector<Spec>& specs() const { return specs_; }
  const Spec* find(std::string_view key) const {
    const auto it = index_.find(std::string(key));
    return it == index_.end() ? nullptr : &specs_[it->second];
  }

 private:
  std::vector<Spec> specs_;
  std::map<std::string, std::size_t> index_;

  Spec& add(Spec s) {
    index_[s.key] = specs_.size();
    specs_.push_back(std::move(s));
    return specs_.back();
  }
  // A real key with range [lo, hi]; open ends as flagged.
  void real(const std::string& key, Ref ref, double lo, double hi, bool lo_open,
            const std::string& unit, const std::string& source, const std::string& doc) {
    Spec s;
    s.key = key;
    s.type = Type::kReal;
    s.lo = lo;
    s.hi = hi;
    s.lo_open = lo_open;
    s.unit = unit;
    s.source = source;
    s.doc = doc;
    s.real = std::move(ref);
    add(std::move(s));
  }
  void positive(const std::string& key, Ref ref, const std::string& unit, const std::string& source,
                const std::string& doc, double hi = kInf) {
    real(key, std::move(ref), 0.0, hi, true, unit, source, doc);
  }
  void nonneg(const std::string& key, Ref ref, const std::string& unit, const std::string& source,
              const std::string& doc, double hi = kInf) {
    real(key, std::move(ref), 0.0, hi, false, unit, source, doc);
  }
  void finite(const std::string& key, Ref ref, const std::string& unit, const std::string& source,
              const std::string& doc) {
    real(key, std::move(ref), -kInf, kInf, false, unit, source, doc);
  }

  void integer(const std::string& key, std::function<int&(Scenario&)> ref, double lo, double hi,
               const std::string& source, const std::string& doc) {
    Spec s;
    s.key = key;
    s.type = Type::kInt;
    s.lo = lo;
    s.hi = hi;
    s.source = source;
    s.doc = doc;
    s.integer = std::move(ref);
    add(std::move(s));
  }

  template <int D, class Get>
  void network(const std::string& name, Get get, const std::array<const char*, D>& axis_names,
               const std::string& unit, const std::string& doc) {
    const std::string p = "controller." + name + ".";
    for (int d = 0; d < D; ++d) {
      const auto k = static_cast<std::size_t>(d);
      const std::string ax = axis_names[k];
      finite(
          p + ax + "_min", [get, k](Scenario& s) -> double& { return get(s).axes[k].min; }, "",
          "notes", "first RBF centre on input " + ax);
      finite(
          p + ax + "_max", [get, k](Scenario& s) -> double& { return get(s).axes[k].max; }, "",
          "notes", "last RBF centre on input " + ax);
      Spec c;
      c.key = p + ax + "_centres";
      c.type = Type::kInt;
      c.lo = 2;
      c.hi = kMaxCentresPerAxis;
      c.source = "ours";
      c.doc = "number of RBF centres on input " + ax;
      c.integer = [get, k](Scenario& s) -> int& { return get(s).axes[k].centres; };
      add(std::move(c));
    }
    positive(
        p + "width_factor", [get](Scenario& s) -> double& { return get(s).width_factor; }, "",
        "notes", "Gaussian width sigma = width_factor * grid spacing", 100.0);
    positive(
        p + "output_scale", [get](Scenario& s) -> double& { return get(s).output_scale; }, unit,
        "notes", doc + ": output = output_scale * W^T phi");
    finite(
        p + "w_min", [get](Scenario& s) -> double& { return get(s).w_min; }, "", "ours",
        "projection lower bound of every weight (eq. 40)");
    finite(
        p + "w_max", [get](Scenario& s) -> double& { return get(s).w_max; }, "", "ours",
        "projection upper bound of every weight (eq. 40)");
    nonneg(
        p + "gamma", [get](Scenario& s) -> double& { return get(s).gamma; }, "", "ours",
        "adaptation gain Gamma (eqs. 36-39)");
    finite(
        p + "initial_output", [get](Scenario& s) -> double& { return get(s).initial_output; }, unit,
        "ours", "constant the network starts from (weights fitted at the centres)");
  }

  void build();
  void baselines();
  // Scenario variants (configs/suite): timing, references, disturbances,
  // underwater-arm plant effects, sensors. Each is registered inside its table.
  void timingKeys();
  void referenceKeys();
  void disturbanceKeys();
  void plantEffectKeys();
  void sensorKeys();
};

// Gains of the baseline controllers (control/pid.hpp, control/arc.hpp).
void Registry::baselines() {
  nonneg(
      "pid.kp", [](Scenario& s) -> double& { return s.pid.kp; }, "V/rad", "ours",
      "PID proportional gain on e = theta_d - theta");
  nonneg(
      "pid.ki", [](Scenario& s) -> double& { return s.pid.ki; }, "V/(rad s)", "ours",
      "PID integral gain (conditional-integration anti-windup, |i| <= u_max)");
  nonneg(
      "pid.kd", [](Scenario& s) -> double& { return s.pid.kd; }, "V s/rad", "ours",
      "PID derivative gain on the filtered error, kd s/(tau s + 1)");
  nonneg(
      "pid.derivative_filter_s", [](Scenario& s) -> double& { return s.pid.derivative_filter_s; },
      "s", "ours", "time constant tau of the derivative filter", 1.0);
  {
    Spec s;
    s.key = "pid.feedforward";
    s.type = Type::kBool;
    s.source = "ours";
    s.doc = "nominal velocity feed-forward: Q = A K_theta dtheta_d through the orifice law";
    s.boolean = [](Scenario& sc) -> bool& { return sc.pid.feedforward; };
    add(std::move(s));
  }
  {
    Spec s;
    s.key = "arc.adapt";
    s.type = Type::kBool;
    s.source = "ours";
    s.doc = "false freezes arc's parameter estimates at their initial values";
    s.boolean = [](Scenario& sc) -> bool& { return sc.arc.adapt; };
    add(std::move(s));
  }
  positive(
      "arc.lambda", [](Scenario& s) -> double& { return s.arc.lambda; }, "1/s", "ours",
      "arc sliding-surface slope: s = dz1 + lambda z1");
  nonneg(
      "arc.k2", [](Scenario& s) -> double& { return s.arc.k2; }, "1/s", "ours",
      "arc step-1 feedback: alpha2s = -(k2/b2_min) s_hat");
  nonneg(
      "arc.k3", [](Scenario& s) -> double& { return s.arc.k3; }, "1/s", "ours",
      "arc step-2 feedback: q_s = -(k3/b3_min) z3");
  using Get = ArcParameter& (*)(Scenario&);
  struct Param {
    const char* name;
    Get get;
    const char* unit;
    const char* meaning;
    bool has_min;
  };
  const Param params[] = {
      {"b2", [](Scenario& s) -> ArcParameter& { return s.arc.b2; }, "rad/s^2",
       "theta1 = b2 = K_T A S_c / I (lower bound: controller.b2_min)", false},
      {"damping", [](Scenario& s) -> ArcParameter& { return s.arc.damping; }, "1/s",
       "theta2 = b / I, viscous damping", true},
      {"disturbance", [](Scenario& s) -> ArcParameter& { return s.arc.disturbance; }, "rad/s^2",
       "theta3 = d_n / I, lumped constant disturbance", true},
      {"b3", [](Scenario& s) -> ArcParameter& { return s.arc.b3; }, "1/m^3",
       "theta4 = b3 = 4 beta_e / (V_t S_c) (lower bound: controller.b3_min)", false},
      {"leakage", [](Scenario& s) -> ArcParameter& { return s.arc.leakage; }, "1/s",
       "theta5 = b3 C_m S_c, leakage", true},
  };
  for (const Param& q : params) {
    const std::string k = std::string("arc.") + q.name + ".";
    const Get get = q.get;
    finite(
        k + "initial", [get](Scenario& s) -> double& { return get(s).initial; }, q.unit, "ours",
        std::string("start estimate of ") + q.meaning);
    if (q.has_min) {
      finite(
          k + "min", [get](Scenario& s) -> double& { return get(s).min; }, q.unit, "ours",
          "lower projection bound of " + std::string(q.name));
    }
    finite(
        k + "max", [get](Scenario& s) -> double& { return get(s).max; }, q.unit, "ours",
        "upper projection bound of " + std::string(q.name));
    nonneg(
        k + "gamma", [get](Scenario& s) -> double& { return get(s).gamma; }, "", "ours",
        "adaptation gain, normalised as controller.<net>.gamma (arc.hpp)");
  }
}

void Registry::build() {
  {
    Spec s;
    s.key = "scenario.name";
    s.type = Type::kString;
    s.source = "ours";
    s.doc = "name of the scenario, copied to the outputs";
    s.text = [](Scenario& sc) -> std::string& { return sc.name; };
    add(std::move(s));
  }
  // simulation
  positive(
      "simulation.duration_s", [](Scenario& s) -> double& { return s.simulation.duration_s; }, "s",
      "notes", "simulated time", 86400.0);
  positive(
      "simulation.control_period_s",
      [](Scenario& s) -> double& { return s.simulation.control_period_s; }, "s", "notes",
      "controller sample time T (zero-order hold between samples)", 0.1);
  positive(
      "simulation.plant_step_s", [](Scenario& s) -> double& { return s.simulation.plant_step_s; },
      "s", "notes", "RK4 step of the plant; T must be a whole multiple of it", 1e-3);
  nonneg(
      "simulation.window_start_s",
      [](Scenario& s) -> double& { return s.simulation.window_start_s; }, "s", "notes",
      "start of the steady-state window [window_start_s, duration_s] for the metrics");
  timingKeys();
  // reference
  real(
      "reference.amplitude_rad", [](Scenario& s) -> double& { return s.reference.amplitude_rad; },
      0.0, kPi, false, "rad", "notes", "theta_d = offset + amplitude sin(frequency t)");
  nonneg(
      "reference.frequency_rad_s",
      [](Scenario& s) -> double& { return s.reference.frequency_rad_s; }, "rad/s", "notes",
      "reference frequency", 1000.0);
  real(
      "reference.offset_rad", [](Scenario& s) -> double& { return s.reference.offset_rad; }, -kPi,
      kPi, false, "rad", "ours", "reference offset");
  referenceKeys();
  // disturbance
  real(
      "disturbance.offset_Nm", [](Scenario& s) -> double& { return s.disturbance.offset_Nm; }, -1e6,
      1e6, false, "N m", "paper", "tau_d = offset + amplitude sin(frequency t)");
  real(
      "disturbance.amplitude_Nm", [](Scenario& s) -> double& { return s.disturbance.amplitude_Nm; },
      0.0, 1e6, false, "N m", "paper", "disturbance amplitude");
  nonneg(
      "disturbance.frequency_rad_s",
      [](Scenario& s) -> double& { return s.disturbance.frequency_rad_s; }, "rad/s", "paper",
      "disturbance frequency", 1e4);
  disturbanceKeys();
  // plant
  positive(
      "plant.supply_pressure_Pa", [](Scenario& s) -> double& { return s.plant.supply_pressure_Pa; },
      "Pa", "paper", "supply pressure P_s", 1e9);
  positive(
      "plant.inertia_kgm2", [](Scenario& s) -> double& { return s.plant.inertia_kgm2; }, "kg m^2",
      "paper", "load inertia I");
  positive(
      "plant.ram_area_m2", [](Scenario& s) -> double& { return s.plant.ram_area_m2; }, "m^2",
      "paper", "ram area A");
  positive(
      "plant.bulk_modulus_Pa", [](Scenario& s) -> double& { return s.plant.bulk_modulus_Pa; }, "Pa",
      "paper", "effective bulk modulus beta_e");
  positive(
      "plant.total_volume_m3", [](Scenario& s) -> double& { return s.plant.total_volume_m3; },
      "m^3", "paper", "total chamber volume V_t");
  positive(
      "plant.torque_arm_m", [](Scenario& s) -> double& { return s.plant.torque_arm_m; }, "m",
      "paper", "torque arm K_T (torque = K_T A p_L)");
  positive(
      "plant.displacement_per_rad_m",
      [](Scenario& s) -> double& { return s.plant.displacement_per_rad_m; }, "m/rad", "paper",
      "axial displacement per radian K_theta");
  nonneg(
      "plant.viscous_Nms_per_rad",
      [](Scenario& s) -> double& { return s.plant.viscous_Nms_per_rad; }, "N m s/rad", "paper",
      "viscous coefficient b");
  nonneg(
      "plant.leakage_m3_per_sPa", [](Scenario& s) -> double& { return s.plant.leakage_m3_per_sPa; },
      "m^3/(s Pa)", "paper", "leakage coefficient C_m (paper: negligible, 0)");
  positive(
      "plant.valve_gain", [](Scenario& s) -> double& { return s.plant.valve_gain; },
      "m^3/(s V sqrt(Pa))", "notes", "K_q K_v: ~15 L/min at 1.5 V and 10 MPa");
  positive(
      "plant.u_max_V", [](Scenario& s) -> double& { return s.plant.u_max_V; }, "V", "paper",
      "valve command saturation");
  nonneg(
      "plant.valve_time_constant_s",
      [](Scenario& s) -> double& { return s.plant.valve_time_constant_s; }, "s", "ours",
      "first-order spool lag; 0 = algebraic valve as in eq. 7", 1.0);
  finite(
      "plant.initial_angle_rad", [](Scenario& s) -> double& { return s.initial.theta_rad; }, "rad",
      "notes", "initial joint angle");
  finite(
      "plant.initial_rate_rad_s", [](Scenario& s) -> double& { return s.initial.omega_rad_s; },
      "rad/s", "notes", "initial joint rate");
  finite(
      "plant.initial_pressure_Pa", [](Scenario& s) -> double& { return s.initial.p_load_Pa; }, "Pa",
      "notes", "initial load pressure");
  plantEffectKeys();
  sensorKeys();
  // observer
  positive(
      "observer.epsilon_s", [](Scenario& s) -> double& { return s.controller.observer.epsilon_s; },
      "s", "notes", "high-gain observer time scale eps (poles at -1/eps with h1=2, h2=1)", 1.0);
  positive(
      "observer.h1", [](Scenario& s) -> double& { return s.controller.observer.h1; }, "", "notes",
      "observer polynomial s^2 + h1 s + h2", 1e3);
  positive(
      "observer.h2", [](Scenario& s) -> double& { return s.controller.observer.h2; }, "", "notes",
      "observer polynomial s^2 + h1 s + h2", 1e3);
  // controller
  {
    Spec s;
    s.key = "controller.adapt";
    s.type = Type::kBool;
    s.source = "ours";
    s.doc = "false switches every network's adaptation off and changes nothing else";
    s.boolean = [](Scenario& sc) -> bool& { return sc.controller.adapt; };
    add(std::move(s));
  }
  {
    Spec s;
    s.key = "controller.kinematic_feedforward";
    s.type = Type::kBool;
    s.source = "ours";
    s.doc =
        "NNARC extension (not the paper): add A K_theta x2_hat to the flow command, "
        "A K_theta from controller.displacement_m3_per_rad";
    s.boolean = [](Scenario& sc) -> bool& { return sc.controller.kinematic_feedforward; };
    add(std::move(s));
  }
  {
    Spec s;
    s.key = "controller.robust_gain";
    s.type = Type::kChoice;
    s.choices = {"constant", "nonlinear"};
    s.source = "paper";
    s.doc = "k2s2, k3s2: constants, or the nonlinear gain of eq. 29 from controller.bounds";
    s.set_choice = [](Scenario& sc, const std::string& v) {
      sc.controller.robust_gain =
          v == "nonlinear" ? RobustGainMode::kNonlinear : RobustGainMode::kConstant;
    };
    s.get_choice = [](const Scenario& sc) -> std::string {
      return sc.controller.robust_gain == RobustGainMode::kNonlinear ? "nonlinear" : "constant";
    };
    add(std::move(s));
  }
  positive(
      "controller.lambda", [](Scenario& s) -> double& { return s.controller.lambda; }, "1/s",
      "ours", "sliding-surface slope: s = dz1 + lambda z1 (eq. 14)");
  nonneg(
      "controller.k2s1", [](Scenario& s) -> double& { return s.controller.k2s1; }, "1/s", "ours",
      "step-1 feedback gain: alpha2s1 = -(k2s1/b2_min) s_hat");
  nonneg(
      "controller.k2s2", [](Scenario& s) -> double& { return s.controller.k2s2; }, "1/s", "ours",
      "step-1 robust gain (constant part)");
  nonneg(
      "controller.k3s1", [](Scenario& s) -> double& { return s.controller.k3s1; }, "1/s", "ours",
      "step-2 feedback gain: q_s = -(k3s1/b3_min) z3");
  nonneg(
      "controller.k3s2", [](Scenario& s) -> double& { return s.controller.k3s2; }, "1/s", "ours",
      "step-2 robust gain (constant part)");
  positive(
      "controller.pressure_scale_Pa",
      [](Scenario& s) -> double& { return s.controller.pressure_scale_Pa; }, "Pa", "paper",
      "S_c: x3 = p_L / S_c");
  positive(
      "controller.supply_pressure_Pa",
      [](Scenario& s) -> double& { return s.controller.supply_pressure_Pa; }, "Pa", "paper",
      "nominal P_s used to turn flow into volts (eq. 8)");
  positive(
      "controller.valve_gain", [](Scenario& s) -> double& { return s.controller.valve_gain; },
      "m^3/(s V sqrt(Pa))", "notes", "nominal K_q K_v used to turn flow into volts");
  positive(
      "controller.u_max_V", [](Scenario& s) -> double& { return s.controller.u_max_V; }, "V",
      "paper", "command limit the controller saturates to");
  positive(
      "controller.pressure_floor_Pa",
      [](Scenario& s) -> double& { return s.controller.pressure_floor_Pa; }, "Pa", "ours",
      "least valve pressure drop used when inverting eq. 8");
  positive(
      "controller.b2_min", [](Scenario& s) -> double& { return s.controller.b2_min; }, "rad/s^2",
      "notes", "declared lower bound of b2 (b2_hat >= b2_min)");
  positive(
      "controller.b3_min", [](Scenario& s) -> double& { return s.controller.b3_min; }, "1/m^3",
      "notes", "declared lower bound of b3 (b3_hat >= b3_min)");
  {
    Spec s;
    s.key = "controller.type";
    s.type = Type::kChoice;
    for (ControllerType t : kAllControllerTypes) s.choices.emplace_back(controllerName(t));
    s.source = "ours";
    s.doc =
        "controller to run: nnarc; drc (nnarc, adaptation off); nnarc_state (UPPER BOUND: "
        "nnarc fed the true rate, a sensor the paper lacks); pid; arc (parametric ARC)";
    s.set_choice = [](Scenario& sc, const std::string& v) {
      sc.controller_type = parseControllerName(v).value_or(ControllerType::kNnarc);
    };
    s.get_choice = [](const Scenario& sc) -> std::string {
      return std::string(controllerName(sc.controller_type));
    };
    add(std::move(s));
  }
  positive(
      "controller.displacement_m3_per_rad",
      [](Scenario& s) -> double& { return s.displacement_m3_per_rad; }, "m^3/rad", "paper",
      "nominal A K_theta (flow per unit joint rate) used by pid's feed-forward and arc");
  positive(
      "controller.bounds.f2_bound",
      [](Scenario& s) -> double& { return s.controller.bounds.f2_bound; }, "rad/s^2", "paper",
      "nonlinear gain: bound of |f2 + D2| (h1, h3, h5 of eq. 29)");
  positive(
      "controller.bounds.b2_error",
      [](Scenario& s) -> double& { return s.controller.bounds.b2_error; }, "rad/s^2", "paper",
      "nonlinear gain: bound of |b2 - b2_hat| (h2, h4)");
  positive(
      "controller.bounds.f3_bound",
      [](Scenario& s) -> double& { return s.controller.bounds.f3_bound; }, "1/s", "ours",
      "nonlinear gain, step 2: bound of |f3 - f3_hat|");
  positive(
      "controller.bounds.b3_error",
      [](Scenario& s) -> double& { return s.controller.bounds.b3_error; }, "1/m^3", "ours",
      "nonlinear gain, step 2: bound of |b3 - b3_hat|");
  positive(
      "controller.bounds.rate_error",
      [](Scenario& s) -> double& { return s.controller.bounds.rate_error; }, "rad/s", "paper",
      "nonlinear gain: observer bound |x2 - x2_hat| (D, h6)");
  positive(
      "controller.bounds.eps2", [](Scenario& s) -> double& { return s.controller.bounds.eps2; }, "",
      "paper", "attenuation level epsilon of eq. 29, step 1");
  positive(
      "controller.bounds.eps3", [](Scenario& s) -> double& { return s.controller.bounds.eps3; }, "",
      "ours", "attenuation level, step 2");
  // Run-time input checks (measurement guard).
  positive(
      "controller.guard.theta_limit_rad",
      [](Scenario& s) -> double& { return s.controller.guard.theta_limit_rad; }, "rad", "ours",
      "an angle reading beyond this is implausible: safe state");
  positive(
      "controller.guard.p_limit_Pa",
      [](Scenario& s) -> double& { return s.controller.guard.p_limit_Pa; }, "Pa", "ours",
      "a load-pressure reading beyond this is implausible: safe state");
  integer(
      "controller.guard.frozen_samples",
      [](Scenario& s) -> int& { return s.controller.guard.frozen_samples; }, 2, 1e7, "ours",
      "identical angle readings, while the reference moves, that mean a frozen encoder");
  positive(
      "controller.guard.frozen_ref_motion_rad",
      [](Scenario& s) -> double& { return s.controller.guard.frozen_ref_motion_rad; }, "rad",
      "ours", "reference motion during frozen_samples that makes a stuck angle a fault");
  integer(
      "controller.guard.pressure_frozen_samples",
      [](Scenario& s) -> int& { return s.controller.guard.pressure_frozen_samples; }, 2, 1e7,
      "ours", "identical load-pressure readings that mean a stuck transducer");
  real(
      "controller.guard.max_interval_factor",
      [](Scenario& s) -> double& { return s.controller.guard.max_interval_factor; }, 1.0, 1000.0,
      true, "", "ours", "a sample interval above this many periods is a clock fault");
  integer(
      "controller.guard.recover_samples",
      [](Scenario& s) -> int& { return s.controller.guard.recover_samples; }, 1, 1e7, "ours",
      "good samples, after a fault, before control resumes (hysteresis)");
  positive(
      "controller.guard.supply_min_Pa",
      [](Scenario& s) -> double& { return s.controller.guard.supply_min_Pa; }, "Pa", "ours",
      "a measured supply pressure below this raises the low-supply flag");
  network<2>(
      "f2", [](Scenario& s) -> RbfNetworkParams<2>& { return s.controller.f2; }, {"x1", "x2"},
      "rad/s^2", "f2_hat(x1, x2_hat)");
  network<1>(
      "b2", [](Scenario& s) -> RbfNetworkParams<1>& { return s.controller.b2; }, {"x1"}, "rad/s^2",
      "b2_hat(x1)");
  network<2>(
      "f3", [](Scenario& s) -> RbfNetworkParams<2>& { return s.controller.f3; }, {"x2", "x3"},
      "1/s", "f3_hat(x2_hat, x3)");
  network<1>(
      "b3", [](Scenario& s) -> RbfNetworkParams<1>& { return s.controller.b3; }, {"x1"}, "1/m^3",
      "b3_hat(x1)");
  baselines();
}

void Registry::timingKeys() {
  integer(
      "simulation.computation_delay_samples",
      [](Scenario& s) -> int& { return s.simulation.computation_delay_samples; }, 0, 100, "ours",
      "computation delay N [samples]: the command computed at sample k is applied from sample "
      "k + N, 0 V before (0 = at once, as in the paper)");
}

void Registry::referenceKeys() {
  {
    Spec s;
    s.key = "reference.type";
    s.type = Type::kChoice;
    s.choices = {"sine", "multisine", "point_to_point", "chirp"};
    s.source = "ours";
    s.doc =
        "shape of theta_d: sine (the keys above), multisine, point_to_point (septic moves "
        "with dwell), chirp (linear); all with analytic derivatives up to the third";
    s.set_choice = [](Scenario& sc, const std::string& v) {
      sc.reference.type = v == "multisine"        ? ReferenceType::kMultiSine
                          : v == "point_to_point" ? ReferenceType::kPointToPoint
                          : v == "chirp"          ? ReferenceType::kChirp
                                                  : ReferenceType::kSine;
    };
    s.get_choice = [](const Scenario& sc) -> std::string {
      switch (sc.reference.type) {
        case ReferenceType::kMultiSine:
          return "multisine";
        case ReferenceType::kPointToPoint:
          return "point_to_point";
        case ReferenceType::kChirp:
          return "chirp";
        case ReferenceType::kSine:
          break;
      }
      return "sine";
    };
    add(std::move(s));
  }
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string p = "reference.multisine.";
    const std::string n = std::to_string(k + 1);
    real(
        p + "amplitude" + n + "_rad",
        [k](Scenario& s) -> double& { return s.reference.multisine.components[k].amplitude; }, 0.0,
        kPi, false, "rad", "ours",
        k == 0 ? "multisine: theta_d = offset + sum_i amplitude_i sin(frequency_i t + phase_i)"
               : "amplitude of multisine component " + n + " (0 = off)");
    nonneg(
        p + "frequency" + n + "_rad_s",
        [k](Scenario& s) -> double& { return s.reference.multisine.components[k].frequency_rad_s; },
        "rad/s", "ours", "frequency of multisine component " + n, 1000.0);
    finite(
        p + "phase" + n + "_rad",
        [k](Scenario& s) -> double& { return s.reference.multisine.components[k].phase_rad; },
        "rad", "ours", "phase of multisine component " + n);
  }
  real(
      "reference.point_to_point.angle_a_rad",
      [](Scenario& s) -> double& { return s.reference.point_to_point.angle_a_rad; }, -kPi, kPi,
      false, "rad", "ours", "point_to_point: first end; theta_d dwells here from t = 0");
  real(
      "reference.point_to_point.angle_b_rad",
      [](Scenario& s) -> double& { return s.reference.point_to_point.angle_b_rad; }, -kPi, kPi,
      false, "rad", "ours", "point_to_point: second end");
  positive(
      "reference.point_to_point.move_time_s",
      [](Scenario& s) -> double& { return s.reference.point_to_point.move_time_s; }, "s", "ours",
      "duration of each move, s(tau) = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7 (jerk "
      "continuous)",
      1e4);
  nonneg(
      "reference.point_to_point.dwell_s",
      [](Scenario& s) -> double& { return s.reference.point_to_point.dwell_s; }, "s", "ours",
      "hold at each end; the sequence repeats every 2 (dwell + move)", 1e4);
  real(
      "reference.chirp.amplitude_rad",
      [](Scenario& s) -> double& { return s.reference.chirp.amplitude_rad; }, 0.0, kPi, false,
      "rad", "ours", "chirp: theta_d = offset + amplitude sin(w0 t + (w1 - w0) t^2 / (2 sweep))");
  nonneg(
      "reference.chirp.start_frequency_rad_s",
      [](Scenario& s) -> double& { return s.reference.chirp.start_frequency_rad_s; }, "rad/s",
      "ours", "chirp start frequency w0", 1000.0);
  nonneg(
      "reference.chirp.end_frequency_rad_s",
      [](Scenario& s) -> double& { return s.reference.chirp.end_frequency_rad_s; }, "rad/s", "ours",
      "chirp end frequency w1, reached at sweep_time_s and held afterwards", 1000.0);
  positive(
      "reference.chirp.sweep_time_s",
      [](Scenario& s) -> double& { return s.reference.chirp.sweep_time_s; }, "s", "ours",
      "duration of the linear sweep (theta_d'' jumps where it ends: put it at or past the run's "
      "end)",
      86400.0);
}

void Registry::disturbanceKeys() {
  for (int i = 2; i <= 3; ++i) {
    const std::string p = "disturbance.sine" + std::to_string(i) + "_";
    const auto get = [i](Scenario& s) -> SineComponent& {
      return i == 2 ? s.disturbance.sine2 : s.disturbance.sine3;
    };
    real(
        p + "amplitude_Nm", [get](Scenario& s) -> double& { return get(s).amplitude; }, 0.0, 1e6,
        false, "N m", "ours", "extra sine: + amplitude sin(frequency t + phase) (0 = off)");
    nonneg(
        p + "frequency_rad_s", [get](Scenario& s) -> double& { return get(s).frequency_rad_s; },
        "rad/s", "ours", "frequency of the extra sine", 1e4);
    finite(
        p + "phase_rad", [get](Scenario& s) -> double& { return get(s).phase_rad; }, "rad", "ours",
        "phase of the extra sine");
  }
  nonneg(
      "disturbance.step_time_s", [](Scenario& s) -> double& { return s.disturbance.step_time_s; },
      "s", "ours", "time from which the step load acts");
  real(
      "disturbance.step_Nm", [](Scenario& s) -> double& { return s.disturbance.step_Nm; }, -1e6,
      1e6, false, "N m", "ours", "step load added from step_time_s on (0 = off)");
  nonneg(
      "disturbance.noise_std_Nm", [](Scenario& s) -> double& { return s.disturbance.noise_std_Nm; },
      "N m", "ours",
      "band-limited noise: stationary std of white noise through a 2nd-order Butterworth "
      "low-pass (0 = off)",
      1e6);
  positive(
      "disturbance.noise_cutoff_rad_s",
      [](Scenario& s) -> double& { return s.disturbance.noise_cutoff_rad_s; }, "rad/s", "ours",
      "cutoff w_c of the noise's low-pass", 1e4);
  positive(
      "disturbance.noise_step_s", [](Scenario& s) -> double& { return s.disturbance.noise_step_s; },
      "s", "ours",
      "sample interval of the noise's exact discretisation, linear in between; noise_cutoff_rad_s "
      "* noise_step_s <= 0.5",
      1.0);
  integer(
      "disturbance.noise_seed", [](Scenario& s) -> int& { return s.disturbance.noise_seed; }, 0,
      2147483647.0, "ours", "seed of the disturbance-noise stream (SplitMix64, Box-Muller)");
}

void Registry::plantEffectKeys() {
  nonneg(
      "plant.added_inertia_kgm2", [](Scenario& s) -> double& { return s.plant.added_inertia_kgm2; },
      "kg m^2", "ours",
      "payload + hydrodynamic added inertia I_a: I(theta) = I + I_a + I_v cos^2(theta + phi_I) "
      "(0 = off)");
  nonneg(
      "plant.added_inertia_variation_kgm2",
      [](Scenario& s) -> double& { return s.plant.added_inertia_variation_kgm2; }, "kg m^2", "ours",
      "angle-dependent part I_v of I(theta) (0 = off)");
  finite(
      "plant.added_inertia_phase_rad",
      [](Scenario& s) -> double& { return s.plant.added_inertia_phase_rad; }, "rad", "ours",
      "phi_I: I(theta) is largest at theta = -phi_I");
  nonneg(
      "plant.link_mass_kg", [](Scenario& s) -> double& { return s.plant.link_mass_kg; }, "kg",
      "ours",
      "dry mass m beyond the joint: tau_g = -g (m l_m - rho V l_b) cos(theta + theta_0) "
      "(0 = off)");
  nonneg(
      "plant.mass_centre_m", [](Scenario& s) -> double& { return s.plant.mass_centre_m; }, "m",
      "ours", "l_m: distance of the centre of mass from the joint axis");
  nonneg(
      "plant.displaced_volume_m3",
      [](Scenario& s) -> double& { return s.plant.displaced_volume_m3; }, "m^3", "ours",
      "V: volume of water displaced by links and payload (buoyancy; 0 = off)");
  nonneg(
      "plant.buoyancy_centre_m", [](Scenario& s) -> double& { return s.plant.buoyancy_centre_m; },
      "m", "ours", "l_b: distance of the centre of buoyancy from the joint axis");
  nonneg(
      "plant.water_density_kg_m3",
      [](Scenario& s) -> double& { return s.plant.water_density_kg_m3; }, "kg/m^3", "ours",
      "rho: 1025 = sea water near the surface", 2000.0);
  finite(
      "plant.gravity_angle_offset_rad",
      [](Scenario& s) -> double& { return s.plant.gravity_angle_offset_rad; }, "rad", "ours",
      "theta_0: theta + theta_0 is the links' elevation above the horizontal");
  nonneg(
      "plant.quadratic_drag_Nms2",
      [](Scenario& s) -> double& { return s.plant.quadratic_drag_Nms2; }, "N m s^2/rad^2", "ours",
      "c_d of the hydrodynamic drag torque -c_d |w| w (0 = off)");
}

void Registry::sensorKeys() {
  integer(
      "sensors.encoder_bits", [](Scenario& s) -> int& { return s.sensors.encoder_bits; }, 0, 32,
      "ours", "absolute encoder: the angle reading is rounded to 2 pi / 2^bits (0 = exact)");
  nonneg(
      "sensors.pressure_noise_std_Pa",
      [](Scenario& s) -> double& { return s.sensors.pressure_noise_std_Pa; }, "Pa", "ours",
      "std of white Gaussian noise on the p_L reading, one draw per sample (0 = exact)", 1e7);
  integer(
      "sensors.pressure_noise_seed",
      [](Scenario& s) -> int& { return s.sensors.pressure_noise_seed; }, 0, 2147483647.0, "ours",
      "seed of the pressure-noise stream (SplitMix64, Box-Muller)");
}

const Registry& registry() {
  static const Registry r;
  return r;
}

std::string describe(const toml::node& n) {
  std::ostringstream os;
  if (n.is_string()) {
    os << '"' << n.as_string()->get() << '"';
  } else if (n.is_floating_point()) {
    os << formatDouble(n.as_floating_point()->get());
  } else if (n.is_array()) {
    os << "(an array)";
  } else if (n.is_table()) {
    os << "(a table)";
  } else if (const auto* i = n.as_integer()) {
    os << i->get();
  } else if (const auto* b = n.as_boolean()) {
    os << (b->get() ? "true" : "false");
  } else {
    os << "(a date or time)";
  }
  return os.str();
}

void applyNode(Scenario& sc, const std::string& key, const toml::node& n) {
  const Spec* spec = registry().find(key);
  if (spec == nullptr) {
    throw ConfigError(key, describe(n), "no such key (run 'hydroarc keys' for the list)");
  }
  const std::string shown = describe(n);
  switch (spec->type) {
    case Type::kReal: {
      double v = 0.0;
      if (const auto* f = n.as_floating_point()) {
        v = f->get();
      } else if (const auto* i = n.as_integer()) {
        v = static_cast<double>(i->get());
      } else {
        throw ConfigError(key, shown, spec->allowed());
      }
      spec->checkRange(v, shown);
      spec->real(sc) = v;
      break;
    }
    case Type::kInt: {
      const auto* i = n.as_integer();
      if (i == nullptr) throw ConfigError(key, shown, spec->allowed());
      spec->checkRange(static_cast<double>(i->get()), shown);
      spec->integer(sc) = static_cast<int>(i->get());
      break;
    }
    case Type::kBool: {
      const auto* b = n.as_boolean();
      if (b == nullptr) throw ConfigError(key, shown, spec->allowed());
      spec->boolean(sc) = b->get();
      break;
    }
    case Type::kString: {
      const auto* s = n.as_string();
      if (s == nullptr) throw ConfigError(key, shown, spec->allowed());
      spec->text(sc) = s->get();
      break;
    }
    case Type::kChoice: {
      const auto* s = n.as_string();
      bool ok = s != nullptr;
      if (ok) {
        ok = false;
        for (const auto& c : spec->choices) ok = ok || c == s->get();
      }
      if (!ok) throw ConfigError(key, shown, spec->allowed());
      spec->set_choice(sc, s->get());
      break;
    }
  }
}

void applyTable(Scenario& sc, const toml::table& t, const std::string& prefix) {
  for (auto&& [k, v] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = v.as_table()) {
      applyTable(sc, *sub, key);
    } else {
      applyNode(sc, key, v);
    }
  }
}

bool isWholeMultiple(double big, double small) {
  const double r = big / small;
  return std::fabs(r - std::round(r)) <= 1e-9 * std::max(1.0, r) && std::round(r) >= 1.0;
}

// Relations between the scenario-variant keys.
void validateVariants(const Scenario& sc) {
  const SeaDisturbance& d = sc.disturbance;
  if (d.noise_std_Nm > 0.0 && !(d.noise_cutoff_rad_s * d.noise_step_s <= 0.5)) {
    throw ConfigError(
        "disturbance.noise_step_s", formatDouble(d.noise_step_s),
        "<= 0.5 / disturbance.noise_cutoff_rad_s = " + formatDouble(0.5 / d.noise_cutoff_rad_s) +
            " s (the noise must be resolved)");
  }
}

std::string currentValue(const Spec& s, const Scenario& sc_in) {
  Scenario& sc = const_cast<Scenario&>(sc_in);  // accessors are shared by get and set
  switch (s.type) {
    case Type::kReal: {
      std::string v = formatDouble(s.real(sc));
      if (v.find_first_of(".en") == std::string::npos) v += ".0";  // keep it a TOML float
      return v;
    }
    case Type::kInt:
      return std::to_string(s.integer(sc));
    case Type::kBool:
      return s.boolean(sc) ? "true" : "false";
    case Type::kString: {
      std::ostringstream os;
      os << toml::value<std::string>(s.text(sc));
      return os.str();
    }
    case Type::kChoice:
      return "\"" + s.get_choice(sc) + "\"";
  }
  return "";
}

}  // namespace

std::vector<KeyInfo> schema() {
  static const char* kTypes[] = {"real", "integer", "bool", "string", "choice"};
  const Scenario defaults;
  std::vector<KeyInfo> out;
  for (const Spec& s : registry().specs()) {
    out.push_back(KeyInfo{s.key, kTypes[static_cast<int>(s.type)], s.allowed(), s.unit, s.source,
                          s.doc, currentValue(s, defaults)});
  }
  return out;
}

Scenario loadScenarioString(std::string_view toml_text, std::string_view source_name) {
  Scenario sc;
  applyScenarioString(sc, toml_text, source_name);
  validate(sc);
  return sc;
}

Scenario loadScenarioFile(const std::string& path) {
  Scenario sc;
  applyScenarioFile(sc, path);
  validate(sc);
  return sc;
}

void applyScenarioString(Scenario& sc, std::string_view toml_text, std::string_view source_name) {
  toml::table t;
  try {
    t = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream where;
    where << e.source().begin;
    throw ConfigError(std::string(source_name), "(unparsable TOML at " + where.str() + ")",
                      "valid TOML: " + std::string(e.description()));
  }
  applyTable(sc, t, "");
}

void applyScenarioFile(Scenario& sc, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("CONFIG", "\"" + path + "\"", "a readable TOML file");
  std::ostringstream ss;
  ss << in.rdbuf();
  applyScenarioString(sc, ss.str(), path);
}

void applyOverride(Scenario& sc, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw ConfigError("--set", "\"" + std::string(assignment) + "\"", "the form key=value");
  }
  auto trim = [](std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
  };
  const std::string key(trim(assignment.substr(0, eq)));
  const std::string text(trim(assignment.substr(eq + 1)));
  const Spec* spec = registry().find(key);
  if (spec == nullptr) {
    throw ConfigError(key, "\"" + text + "\"", "no such key (run 'hydroarc keys' for the list)");
  }
  // The value is read as it would be in the file, so the same rules apply.
  // Strings and choices may be written without quotes on the command line.
  std::string doc = "v = " + text;
  if ((spec->type == Type::kString || spec->type == Type::kChoice) &&
      (text.empty() || text.front() != '"')) {
    std::ostringstream os;
    os << "v = " << toml::value<std::string>(text);
    doc = os.str();
  }
  toml::table t;
  try {
    t = toml::parse(std::string_view(doc), std::string_view("--set"));
  } catch (const toml::parse_error&) {
    throw ConfigError(key, "\"" + text + "\"", spec->allowed());
  }
  const toml::node* n = t.get("v");
  if (n == nullptr || n->is_table() || n->is_array()) {
    throw ConfigError(key, "\"" + text + "\"", spec->allowed());
  }
  applyNode(sc, key, *n);
}

void validate(const Scenario& sc) {
  const SimulationParams& s = sc.simulation;
  if (!isWholeMultiple(s.control_period_s, s.plant_step_s)) {
    throw ConfigError("simulation.plant_step_s", formatDouble(s.plant_step_s),
                      "a step that divides simulation.control_period_s = " +
                          formatDouble(s.control_period_s) + " a whole number of times");
  }
  if (!(s.duration_s >= s.control_period_s)) {
    throw ConfigError("simulation.duration_s", formatDouble(s.duration_s),
                      ">= simulation.control_period_s = " + formatDouble(s.control_period_s));
  }
  if (!(s.window_start_s < s.duration_s)) {
    throw ConfigError("simulation.window_start_s", formatDouble(s.window_start_s),
                      "< simulation.duration_s = " + formatDouble(s.duration_s));
  }
  if (std::fabs(sc.initial.p_load_Pa) >= sc.plant.supply_pressure_Pa) {
    throw ConfigError(
        "plant.initial_pressure_Pa", formatDouble(sc.initial.p_load_Pa),
        "|p| < plant.supply_pressure_Pa = " + formatDouble(sc.plant.supply_pressure_Pa));
  }
  validateVariants(sc);
  const auto axes = [](const std::string& net, const auto& p, const auto& names) {
    for (std::size_t d = 0; d < p.axes.size(); ++d) {
      if (!(p.axes[d].max > p.axes[d].min)) {
        throw ConfigError(
            "controller." + net + "." + names[d] + "_max", formatDouble(p.axes[d].max),
            "> controller." + net + "." + names[d] + "_min = " + formatDouble(p.axes[d].min));
      }
    }
    if (!(p.w_max > p.w_min)) {
      throw ConfigError("controller." + net + ".w_max", formatDouble(p.w_max),
                        "> controller." + net + ".w_min = " + formatDouble(p.w_min));
    }
  };
  axes("f2", sc.controller.f2, std::array<std::string, 2>{"x1", "x2"});
  axes("b2", sc.controller.b2, std::array<std::string, 1>{"x1"});
  axes("f3", sc.controller.f3, std::array<std::string, 2>{"x2", "x3"});
  axes("b3", sc.controller.b3, std::array<std::string, 1>{"x1"});
  const auto arcParam = [](const std::string& name, const ArcParameter& a, double lower,
                           const std::string& lower_key) {
    const std::string k = "arc." + name + ".";
    if (!(a.max > lower)) {
      throw ConfigError(k + "max", formatDouble(a.max),
                        "> " + lower_key + " = " + formatDouble(lower));
    }
    if (!(a.initial >= lower && a.initial <= a.max)) {
      throw ConfigError(k + "initial", formatDouble(a.initial),
                        "in [" + lower_key + ", arc." + name + ".max] = [" + formatDouble(lower) +
                            ", " + formatDouble(a.max) + "]");
    }
  };
  arcParam("b2", sc.arc.b2, sc.controller.b2_min, "controller.b2_min");
  arcParam("damping", sc.arc.damping, sc.arc.damping.min, "arc.damping.min");
  arcParam("disturbance", sc.arc.disturbance, sc.arc.disturbance.min, "arc.disturbance.min");
  arcParam("b3", sc.arc.b3, sc.controller.b3_min, "controller.b3_min");
  arcParam("leakage", sc.arc.leakage, sc.arc.leakage.min, "arc.leakage.min");
}

std::string keyValue(const Scenario& sc, std::string_view key) {
  const Spec* spec = registry().find(key);
  if (spec == nullptr) {
    throw ConfigError(std::string(key), "(read)", "no such key (run 'hydroarc keys' for the list)");
  }
  return currentValue(*spec, sc);
}

std::string toToml(const Scenario& sc) {
  std::ostringstream os;
  os << "# hydroarc resolved scenario: every key, as used for this run.\n";
  std::string table;
  for (const Spec& s : registry().specs()) {
    const auto dot = s.key.rfind('.');
    const std::string t = s.key.substr(0, dot);
    if (t != table) {
      os << "\n[" << t << "]\n";
      table = t;
    }
    os << s.key.substr(dot + 1) << " = " << currentValue(s, sc) << "\n";
  }
  return os.str();
}

}  // namespace hydroarc
