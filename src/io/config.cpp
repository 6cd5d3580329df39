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
};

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

Scenario fromTable(const toml::table& t) {
  Scenario sc;
  applyTable(sc, t, "");
  validate(sc);
  return sc;
}

bool isWholeMultiple(double big, double small) {
  const double r = big / small;
  return std::fabs(r - std::round(r)) <= 1e-9 * std::max(1.0, r) && std::round(r) >= 1.0;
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
  toml::table t;
  try {
    t = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream where;
    where << e.source().begin;
    throw ConfigError(std::string(source_name), "(unparsable TOML at " + where.str() + ")",
                      "valid TOML: " + std::string(e.description()));
  }
  return fromTable(t);
}

Scenario loadScenarioFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("CONFIG", "\"" + path + "\"", "a readable TOML file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return loadScenarioString(ss.str(), path);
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
