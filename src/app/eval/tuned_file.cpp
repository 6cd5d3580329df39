// The tuned file a tuning writes (renderTunedToml): its header says where the
// gains come from (profile, tuning scenario, start, procedure, budget, cost),
// then the priors and the tuned gains as TOML. Split from tuning.cpp (the search).
#include <cstdio>
#include <string>

#include "hydroarc/eval/tuning.hpp"
#include "hydroarc/io/config.hpp"

namespace hydroarc {

namespace {
std::string sci(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}
}  // namespace

std::string renderTunedToml(const TuningResult& r, const TuningOptions& opt,
                            const std::string& tuning_source, const std::string& profile) {
  const std::string name(controllerName(r.type));
  std::string o;
  o += "# Tuned gains of controller '" + name + "' for the profile '" + profile +
       "', written by `hydroarc tune`.\n";
  if (isUpperBound(r.type)) {
    o += "# UPPER BOUND: nnarc_state is fed the plant's true rate, a sensor the paper lacks.\n";
  }
  o += "# Profile: " + profile + " (hydroarc compare uses it for the scenarios whose control\n";
  o += "# period and declared nominal model are this tuning scenario's: profile.toml).\n";
  if (opt.objective.empty()) {
    o += "# Tuning scenario: " + tuning_source + " (not one of the evaluation scenarios).\n";
  } else {
    o += "# Tuning campaign: " + tuning_source + "\n";
  }
  o += "# Start: " + describePlantStart(r.scales) + ",\n";
  o += "# from the declared nominal model and control period (docs/tuning.md).\n";
  o += "# Procedure (the same for every controller), in log-gain space, box [start/" +
       formatDouble(opt.range_factor) + ", start*" + formatDouble(opt.range_factor) + "]:\n";
  o += "# stage 1, the start and all gains scaled together by s (time constants by 1/s),\n# s =";
  for (double s : opt.scales) {
    o += ' ';  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "x" + std::string
    o += formatDouble(s);
  }
  o += "; stage 2, Nelder-Mead from the best of stage 1,\n";
  o += "# initial steps x" + formatDouble(opt.initial_step) + ", restart when collapsed,\n";
  o += "# candidates rounded to " + std::to_string(opt.significant_digits) + " digits; budget " +
       std::to_string(opt.budget) +
       (opt.objective.empty() ? " closed-loop simulations" : " candidates (each a campaign cost)") +
       " (spent: " + std::to_string(r.simulations) + ", restarts: " + std::to_string(r.restarts) +
       ").\n";
  if (!opt.objective.empty()) o += "# Objective (robust tuning): " + opt.objective + "\n";
  o += "# Cost: J = rms_error_rad * (1 + 10 saturated_fraction) * (1 + max(0, TV / 20 V/s - 1)),\n";
  o += "# TV = u_total_variation_V_per_s; J = 1000 rad if unstable (non-finite, or max error >= "
       "0.1 rad).\n";
  o += "# At the start: J = " + sci(r.start_cost) + " (rms " + sci(r.start_summary.rms_error_rad) +
       " rad, max " + sci(r.start_summary.max_error_rad) + " rad, TV " +
       sci(r.start_summary.u_total_variation_V_per_s) + " V/s)\n";
  o += "# Tuned:        J = " + sci(r.best_cost) + " (rms " + sci(r.best_summary.rms_error_rad) +
       " rad, max " + sci(r.best_summary.max_error_rad) + " rad, TV " +
       sci(r.best_summary.u_total_variation_V_per_s) + " V/s)\n";
  o += "# Start values of the tuned keys:";
  for (std::size_t i = 0; i < r.keys.size(); ++i) {
    o += (i % 3 == 0 ? "\n#   " : ", ") + r.keys[i] + " = " +
         formatDouble(roundSignificant(r.start[i], opt.significant_digits));
  }
  o += "\n";
  if (!r.priors.empty()) {
    o += "# Fixed from the declared nominal model (not searched):";
    for (std::size_t i = 0; i < r.priors.size(); ++i) {
      o += (i % 2 == 0 ? "\n#   " : ", ") + r.priors[i].first + " = " +
           formatDouble(r.priors[i].second);
    }
    o += "\n";
  }

  // Group the keys by table, each table written once.
  std::vector<std::pair<std::string, std::vector<std::pair<std::string, std::string>>>> tables;
  const auto put = [&tables](const std::string& key, const std::string& value) {
    const auto dot = key.rfind('.');
    const std::string table = key.substr(0, dot);
    auto it = std::find_if(tables.begin(), tables.end(),
                           [&](const auto& tb) { return tb.first == table; });
    if (it == tables.end()) {
      tables.push_back({table, {}});
      it = tables.end() - 1;
    }
    it->second.emplace_back(key.substr(dot + 1), value);
  };
  put("controller.type", "\"" + name + "\"");
  for (std::size_t i = 0; i < r.keys.size(); ++i) {
    put(r.keys[i], formatTomlFloat(r.best[i]));
  }
  for (const auto& [key, value] : r.priors) put(key, formatTomlFloat(value));
  for (const auto& [table, entries] : tables) {
    o += "\n[" + table + "]\n";
    for (const auto& [k, v] : entries) o += k + " = " + v + "\n";
  }
  return o;
}

}  // namespace hydroarc
