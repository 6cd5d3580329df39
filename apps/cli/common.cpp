// What several commands share: the scenario a run resolves, controller names,
// the provenance comment, and the "did you mean" of a mistyped word.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "command.hpp"
#include "hydroarc/eval/profiles.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/version.hpp"

namespace hydroarc::cli {

std::string provenanceComment() {
  std::string c = std::string("# hydroarc ") + kVersion;
  if (*kCommit != '\0') c += std::string(", commit ") + kCommit;
  return c + "\n";
}

Scenario resolveScenario(const std::string& config, const std::vector<std::string>& withs,
                         const std::vector<std::string>& sets, bool force_gains) {
  Scenario sc = config.empty() ? Scenario{} : loadScenarioFile(config);
  for (const auto& w : withs) applyScenarioFile(sc, w);
  for (const auto& s : sets) applyOverride(sc, s);
  validate(sc);
  if (!force_gains) {
    for (const auto& w : withs) checkGainsFitScenario(sc, w);
  }
  return sc;
}

std::vector<std::string> controllerNames() {
  std::vector<std::string> names;
  for (ControllerType t : kAllControllerTypes) names.emplace_back(controllerName(t));
  return names;
}

std::vector<ControllerType> controllerList(const std::vector<std::string>& names) {
  std::vector<ControllerType> out;
  for (const auto& n : names) {
    if (n == "all") {
      out.assign(kAllControllerTypes.begin(), kAllControllerTypes.end());
      return out;
    }
    const auto t = parseControllerName(n);
    if (!t) {
      std::string allowed = "one of";
      for (auto c : kAllControllerTypes) allowed += " \"" + std::string(controllerName(c)) + "\"";
      throw ConfigError("--controller", "\"" + n + "\"", allowed + " or \"all\"");
    }
    if (std::find(out.begin(), out.end(), *t) == out.end()) out.push_back(*t);
  }
  if (out.empty()) out.assign(kAllControllerTypes.begin(), kAllControllerTypes.end());
  return out;
}

void warnUnreadSets(const std::vector<std::string>& sets,
                    const std::vector<ControllerType>& types) {
  for (const auto& set : sets) {
    std::vector<ControllerType> readers;
    try {
      readers = controllersReadingKey(splitAssignment(set).key);
    } catch (const ConfigError&) {
      continue;  // not a scenario key
    }
    const bool read = std::any_of(types.begin(), types.end(), [&](ControllerType t) {
      return std::find(readers.begin(), readers.end(), t) != readers.end();
    });
    if (read) continue;
    std::vector<std::string> chosen, by;
    for (ControllerType t : types) chosen.emplace_back(controllerName(t));
    for (ControllerType t : readers) by.emplace_back(controllerName(t));
    std::fprintf(
        stderr, "hydroarc: warning: --set %s has no effect: %s %s never %s it (read by %s only)\n",
        set.c_str(), chosen.size() == 1 ? "controller" : "controllers", joinWords(chosen).c_str(),
        chosen.size() == 1 ? "reads" : "read", joinWords(by).c_str());
  }
}

namespace {

// Edit distance (insertions, deletions, substitutions) between two words.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string didYouMean(const std::string& word, const std::vector<std::string>& words) {
  std::string best;
  std::size_t best_d = 3;
  for (const auto& w : words) {
    const std::size_t d = w.rfind(word, 0) == 0 ? 1 : editDistance(word, w);
    if (d < best_d) {
      best_d = d;
      best = w;
    }
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

std::string joinWords(const std::vector<std::string>& words) {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : ", ") + w;
  return s;
}

}  // namespace hydroarc::cli
