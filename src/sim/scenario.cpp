#include "hydroarc/sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "hydroarc/control/arc.hpp"
#include "hydroarc/sim/rk4.hpp"
#include "hydroarc/sim/scenario_schema.hpp"

namespace hydroarc {
namespace {

bool isWholeMultiple(double big, double small) {
  const double r = big / small;
  return std::fabs(r - std::round(r)) <= 1e-9 * std::max(1.0, r) && std::round(r) >= 1.0;
}

// The largest RK4 step that is stable for every mode (bisection; the stable
// steps along a ray from the origin form one interval).
double largestStableStep(const PlantModes& m) {
  const auto stable = [&m](double h) {
    return rk4Stable(h * m.hydraulic) && rk4Stable(std::complex<double>(h * m.spool, 0.0));
  };
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (stable(mid) ? lo : hi) = mid;
  }
  return lo;
}

// |lambda| of the paper plant's fastest linearised mode [1/s].
double fastestRate(const SwingCylinderParams& p) {
  const PlantModes m = plantModes(p);
  return std::max(std::abs(m.hydraulic), std::fabs(m.spool));
}

// Every real plant key with its value, from the plant's own schema
// (swing_cylinder.hpp): the candidates of keysSettingFastestMode.
struct PlantRealKeys {
  std::vector<std::pair<std::string, std::function<double&(SwingCylinderParams&)>>> all;
  template <class Get>
  void field(const ParamInfo& info, Get get) {
    using T = std::remove_cvref_t<decltype(get(std::declval<SwingCylinderParams&>()))>;
    if constexpr (std::is_same_v<T, double>) {
      all.emplace_back("plant." + info.name,
                       [get](SwingCylinderParams& q) -> double& { return get(q); });
    }
  }
};

// The plant keys that set the fastest mode: those to which it is most
// sensitive, by the elasticity d ln|lambda| / d ln value (a relative step of
// 1e-6), the largest first, each with its elasticity: every key within half
// of the largest (at most five; several often tie, e.g. beta_e and V_t).
std::string keysSettingFastestMode(const SwingCylinderParams& p) {
  static const PlantRealKeys kKeys = [] {
    PlantRealKeys k;
    SwingCylinderParams::visitParams(k);
    return k;
  }();
  constexpr double kStep = 1e-6;
  const double base = std::log(fastestRate(p));
  std::vector<std::pair<double, std::string>> found;
  for (const auto& [name, value] : kKeys.all) {
    SwingCylinderParams q = p;
    if (value(q) == 0.0) continue;
    value(q) *= 1.0 + kStep;
    const double e = (std::log(fastestRate(q)) - base) / std::log1p(kStep);
    if (!(std::fabs(e) >= 0.05)) continue;  // and not NaN
    char shown[16];
    std::snprintf(shown, sizeof shown, " (%+.2f)", e);
    found.emplace_back(std::fabs(e), name + shown);
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::string s;
  for (std::size_t i = 0; i < found.size() && i < 5 && found[i].first >= 0.5 * found[0].first;
       ++i) {
    s += (i ? ", " : "") + found[i].second;
  }
  return s.empty() ? "no single plant key" : s;
}

// The two-chamber plant: every mode inside RK4's region at the step, or a
// refusal naming the keys of the fastest mode that is not.
void checkServoStep(const std::vector<NamedMode>& modes, double h) {
  const NamedMode* worst = nullptr;
  for (const NamedMode& m : modes) {
    if (rk4Stable(h * m.lambda)) continue;
    if (worst == nullptr || std::abs(m.lambda) > std::abs(worst->lambda)) worst = &m;
  }
  if (worst == nullptr) return;
  double h_max = 1.0;
  for (const NamedMode& m : modes) {
    h_max = std::min(h_max, largestStableStep(PlantModes{m.lambda, 0.0}));
  }
  throw ConfigError(
      "simulation.plant_step_s", formatDouble(h),
      "<= " + formatDouble(h_max) +
          " s, RK4's stability limit for this two-chamber plant: its fastest "
          "unstable mode, " +
          worst->name + " (|lambda| = " + formatDouble(std::round(std::abs(worst->lambda))) +
          " 1/s), is set by " + worst->keys + "; a smaller step, or softer values of those keys");
}

}  // namespace

void validate(const Scenario& sc) {
  checkParams(sc, KeyPath{});  // every key against its range
  const SimulationParams& s = sc.simulation;
  const double period = sc.controlPeriod();
  // A step so small that the run could not finish (or the counts overflow).
  const double substeps = period / s.plant_step_s;
  if (!(substeps <= kMaxSubstepsPerSample)) {
    throw ConfigError("simulation.plant_step_s", formatDouble(s.plant_step_s),
                      ">= simulation.control_period_s / " + formatDouble(kMaxSubstepsPerSample) +
                          " = " + formatDouble(period / kMaxSubstepsPerSample) + " s (at most " +
                          formatDouble(kMaxSubstepsPerSample) + " plant steps per control period)");
  }
  const double steps = s.duration_s / s.plant_step_s;
  if (!(steps <= kMaxPlantSteps)) {
    throw ConfigError("simulation.plant_step_s", formatDouble(s.plant_step_s),
                      ">= simulation.duration_s / " + formatDouble(kMaxPlantSteps) + " = " +
                          formatDouble(s.duration_s / kMaxPlantSteps) + " s (the run would take " +
                          formatDouble(steps) + " RK4 steps, more than " +
                          formatDouble(kMaxPlantSteps) + ")");
  }
  // A step beyond RK4's stability for this plant's fastest mode gives a
  // wrong run, not an error: refuse it, with the bound.
  checkChamberSensors(sc.servo, sc.sensors.chamber_a, sc.sensors.chamber_b);
  if (sc.servo.twoChamber()) {
    checkServoRelations(sc.plant, sc.servo, sc.initial.theta_rad);
    checkServoStep(servoPlantModes(sc.plant, sc.servo), s.plant_step_s);
  }
  const PlantModes modes = sc.servo.twoChamber() ? PlantModes{} : plantModes(sc.plant);
  const bool stable = rk4Stable(s.plant_step_s * modes.hydraulic) &&
                      rk4Stable(std::complex<double>(s.plant_step_s * modes.spool, 0.0));
  if (!stable) {
    throw ConfigError(
        "simulation.plant_step_s", formatDouble(s.plant_step_s),
        "<= " + formatDouble(largestStableStep(modes)) +
            " s, RK4's stability limit for this plant (fastest linearised mode |lambda| = " +
            formatDouble(std::round(std::abs(modes.hydraulic))) + " 1/s" +
            (modes.spool < 0.0 ? ", spool lag " + formatDouble(-1.0 / modes.spool) + " s"
                               : std::string()) +
            "; set most by " + keysSettingFastestMode(sc.plant) +
            ", the elasticity d ln|lambda| / d ln value); a step well inside it, e.g. a tenth, "
            "is also accurate");
  }
  if (!isWholeMultiple(period, s.plant_step_s)) {
    throw ConfigError("simulation.plant_step_s", formatDouble(s.plant_step_s),
                      "a step that divides simulation.control_period_s = " + formatDouble(period) +
                          " a whole number of times");
  }
  if (!(s.duration_s >= period)) {
    throw ConfigError("simulation.duration_s", formatDouble(s.duration_s),
                      ">= simulation.control_period_s = " + formatDouble(period));
  }
  // The metrics' window [window_start_s, duration_s] must hold a sample:
  // samples are at k T, k = 0 .. n - 1.
  const double last_sample_s = static_cast<double>(std::lround(s.duration_s / period) - 1) * period;
  if (!(s.window_start_s <= last_sample_s)) {
    throw ConfigError("simulation.window_start_s", formatDouble(s.window_start_s),
                      "<= " + formatDouble(last_sample_s) +
                          " s, the last control sample's time (the window must hold a sample)");
  }
  if (std::fabs(sc.initial.p_load_Pa) >= sc.plant.supply_pressure_Pa) {
    throw ConfigError(
        "plant.initial_pressure_Pa", formatDouble(sc.initial.p_load_Pa),
        "|p| < plant.supply_pressure_Pa = " + formatDouble(sc.plant.supply_pressure_Pa));
  }
  const SeaDisturbance& d = sc.disturbance;
  if (d.noise_std_Nm > 0.0 && !(d.noise_cutoff_rad_s * d.noise_step_s <= 0.5)) {
    throw ConfigError(
        "disturbance.noise_step_s", formatDouble(d.noise_step_s),
        "<= 0.5 / disturbance.noise_cutoff_rad_s = " + formatDouble(0.5 / d.noise_cutoff_rad_s) +
            " s (the noise must be resolved)");
  }
  validateController(sc);
}

void validateController(const Scenario& sc) {
  checkArcDivisors(sc.controller.arc, sc.controller.nominal);
}

}  // namespace hydroarc
