#include "hydroarc/eval/profiles.hpp"

#include <algorithm>
#include <filesystem>
#include <type_traits>

#include "hydroarc/io/config.hpp"

namespace hydroarc {
namespace fs = std::filesystem;

namespace {

// Visits NominalModel's schema: its own scalar keys (controller.*) and the
// control period; not its blocks (observer.*, controller.guard.*).
struct NominalKeyCollector {
  const NominalModel& n;
  std::vector<std::pair<std::string, double>>& out;

  template <class Get>
  void field(const ParamInfo& info, Get get) {
    using T = std::remove_cvref_t<decltype(get(n))>;
    if constexpr (std::is_arithmetic_v<T>) {
      out.emplace_back(kNominalKeys.key(info.name), static_cast<double>(get(n)));
    }
  }
  template <class Get>
  void rootField(const ParamInfo& info, Get get) {
    out.emplace_back(info.name, static_cast<double>(get(n)));
  }
  template <class Get>
  void block(std::string_view /*prefix*/, Get /*get*/) {}
  template <class Get>
  void rootBlock(std::string_view /*prefix*/, Get /*get*/) {}
};

// "" when a and b agree on every key; otherwise the first key that differs,
// with both values.
std::string firstDifference(const NominalModel& profile, const NominalModel& scenario) {
  const auto p = profileKeys(profile);
  const auto s = profileKeys(scenario);
  for (std::size_t i = 0; i < p.size() && i < s.size(); ++i) {
    if (!(p[i].second == s[i].second)) {
      return p[i].first + " = " + formatDouble(p[i].second) + ", the scenario's " +
             formatDouble(s[i].second);
    }
  }
  return "";
}

}  // namespace

std::vector<std::pair<std::string, double>> profileKeys(const NominalModel& n) {
  std::vector<std::pair<std::string, double>> out;
  NominalKeyCollector c{n, out};
  NominalModel::visitParams(c);
  // The period first (the schema visits it after the controller.* keys).
  const auto it = std::find_if(out.begin(), out.end(), [](const auto& kv) {
    return kv.first == "simulation.control_period_s";
  });
  if (it != out.end()) std::rotate(out.begin(), it, it + 1);
  return out;
}

std::vector<TunedProfile> tunedProfiles(const std::string& tuned_root) {
  std::vector<TunedProfile> out;
  std::error_code ec;
  if (fs::is_directory(tuned_root, ec)) {
    for (const auto& e : fs::directory_iterator(tuned_root, ec)) {
      const fs::path file = e.path() / kProfileFile;
      if (!e.is_directory() || !fs::is_regular_file(file, ec)) continue;
      Scenario sc;
      applyScenarioFile(sc, file.string());
      validate(sc);
      out.push_back(
          TunedProfile{e.path().filename().string(), e.path().string(), sc.controller.nominal});
    }
  }
  std::sort(out.begin(), out.end(),
            [](const TunedProfile& a, const TunedProfile& b) { return a.name < b.name; });
  if (out.empty()) {
    throw ConfigError("--tuned", "\"" + tuned_root + "\"",
                      "a directory of tuned profiles <profile>/" + std::string(kProfileFile) +
                          " and <profile>/<controller>.toml (hydroarc tune writes them), or "
                          "--tuned \"\" for the defaults");
  }
  return out;
}

void checkGainsFitScenario(const Scenario& sc, const std::string& fragment) {
  const fs::path profile = fs::path(fragment).parent_path() / kProfileFile;
  std::error_code ec;
  if (!fs::is_regular_file(profile, ec)) return;
  Scenario tuned;
  applyScenarioFile(tuned, profile.string());
  const std::string diff = firstDifference(tuned.controller.nominal, sc.controller.nominal);
  if (diff.empty()) return;
  throw ConfigError("--with", "\"" + fragment + "\"",
                    "gains tuned for this run's control period and declared model; these were "
                    "tuned (" +
                        profile.string() + ") for " + diff +
                        ": pick the profile of this scenario, or add --force-gains to apply them "
                        "anyway");
}

const TunedProfile& pickProfile(const Scenario& sc, const std::vector<TunedProfile>& profiles,
                                const std::string& source) {
  const std::string where = source.empty() ? sc.name : source;
  const NominalModel& n = sc.controller.nominal;
  std::vector<const TunedProfile*> matches;
  std::string available;
  for (const TunedProfile& p : profiles) {
    const std::string diff = firstDifference(p.nominal, n);
    if (diff.empty()) matches.push_back(&p);
    available +=
        (available.empty() ? "" : "; ") + p.name + " (control period " +
        formatDouble(p.nominal.period_s) + " s" +
        (diff.empty() ? ", matches" : (p.nominal.period_s == n.period_s ? ", " + diff : "")) + ")";
  }
  if (!sc.profile.empty()) {
    // Named: that profile, whatever else matches, but still only for the loop
    // it was tuned for (gains of another period or arm are no gains at all).
    std::string names;
    for (const TunedProfile& p : profiles) {
      if (p.name == sc.profile) {
        const std::string diff = firstDifference(p.nominal, n);
        if (diff.empty()) return p;
        throw ConfigError(where + ": scenario.profile", "\"" + sc.profile + "\"",
                          "a profile tuned for this scenario's control period and declared "
                          "model; " +
                              p.dir + " was tuned for " + diff);
      }
      names += (names.empty() ? "" : ", ") + p.name;
    }
    throw ConfigError(where + ": scenario.profile", "\"" + sc.profile + "\"",
                      "a tuned profile of the tuned root: " + names +
                          " (a root of `tune --campaign` names its profile after the campaign: "
                          "--set scenario.profile=NAME, or in a campaign campaign.set = "
                          "[\"scenario.profile=NAME\"]; an empty scenario.profile matches by "
                          "control period and declared model)");
  }
  const std::string key = where + ": simulation.control_period_s";
  if (matches.empty()) {
    throw ConfigError(key, formatDouble(n.period_s),
                      "the control period and declared nominal model (controller.*) of a tuned "
                      "profile, matched exactly; none matches. Profiles: " +
                          available);
  }
  if (matches.size() > 1) {
    throw ConfigError(key, formatDouble(n.period_s),
                      "the control period and declared nominal model of exactly one tuned "
                      "profile; " +
                          std::to_string(matches.size()) + " match (" + matches[0]->name + ", " +
                          matches[1]->name + (matches.size() > 2 ? ", ..." : "") +
                          "): name one with scenario.profile");
  }
  return *matches.front();
}

std::string tunedProfileFor(const Scenario& sc, const std::string& tuned_root,
                            const std::string& source) {
  return pickProfile(sc, tunedProfiles(tuned_root), source).name;
}

std::string renderProfileToml(const Scenario& tuning, const std::string& tuning_source,
                              const std::string& profile) {
  std::string o;
  o += "# Profile '" + profile + "', written by `hydroarc tune` from the tuning scenario\n";
  o += "# " + tuning_source + ": its control period and declared nominal model.\n";
  o += "# `hydroarc compare` runs a scenario with this folder's gains when its\n";
  o += "# simulation.control_period_s and every controller.* value below are these exactly.\n";
  std::string table;
  for (const auto& [key, value] : profileKeys(tuning.controller.nominal)) {
    const auto dot = key.rfind('.');
    const std::string t = key.substr(0, dot);
    if (t != table) {
      o += "\n[" + t + "]\n";
      table = t;
    }
    o += key.substr(dot + 1) + " = " + formatTomlFloat(value) + "\n";
  }
  return o;
}

}  // namespace hydroarc
