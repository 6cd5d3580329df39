// hydroarc keys [PREFIX] (every scenario key, its range, unit and source) and
// hydroarc list scenarios|controllers|profiles (what compare and campaign take).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "hydroarc/eval/comparison.hpp"
#include "hydroarc/eval/profiles.hpp"
#include "hydroarc/io/config.hpp"

namespace hydroarc::cli {
namespace {

// hydroarc keys [PREFIX]: the keys that begin with PREFIX (all without one).
int keysCommand(bool markdown, const std::string& prefix) {
  std::vector<KeyInfo> keys;
  for (const auto& k : schema()) {
    if (k.key.rfind(prefix, 0) == 0) keys.push_back(k);
  }
  if (keys.empty()) {
    std::vector<std::string> tables;
    for (const auto& k : schema()) {
      const std::string t = k.key.substr(0, k.key.find('.'));
      if (std::find(tables.begin(), tables.end(), t) == tables.end()) tables.push_back(t);
    }
    // An old name (controller.lambda, controller.f2.) says where it went.
    const std::string renamed = renamedKey(prefix, true);
    std::fprintf(stderr, "hydroarc keys: no key begins with '%s'%s; the tables: %s\n",
                 prefix.c_str(),
                 renamed.empty() ? didYouMean(prefix, tables).c_str() : (": " + renamed).c_str(),
                 joinWords(tables).c_str());
    return kExitBadInput;
  }
  if (markdown) {
    std::printf(
        "| key | type | default | allowed | source | meaning |\n|---|---|---|---|---|---|\n");
    for (const auto& k : keys) {
      std::printf("| `%s` | %s | `%s` | %s | %s | %s |\n", k.key.c_str(), k.type.c_str(),
                  k.default_value.c_str(), k.allowed.c_str(), k.source.c_str(), k.doc.c_str());
    }
    return 0;
  }
  for (const auto& k : keys) {
    std::printf("%-36s %-8s default %-14s allowed %s (%s) - %s\n", k.key.c_str(), k.type.c_str(),
                k.default_value.c_str(), k.allowed.c_str(), k.source.c_str(), k.doc.c_str());
  }
  return 0;
}

// What each controller is, for `hydroarc list controllers`.
const char* controllerSummary(ControllerType t) {
  switch (t) {
    case ControllerType::kNnarc:
      return "observer-based NNARC, the paper's controller";
    case ControllerType::kDrc:
      return "the same structure with adaptation off (deterministic robust control)";
    case ControllerType::kNnarcState:
      return "UPPER BOUND: NNARC with the true joint rate (a sensor the arm lacks)";
    case ControllerType::kPid:
      return "PID + nominal velocity feed-forward (the industrial default)";
    case ControllerType::kArc:
      return "model-based adaptive robust control (Yao et al.)";
    case ControllerType::kNnarcDc:
      return "desired-compensation NNARC with integral action (ours)";
  }
  return "";
}

// hydroarc list scenarios|controllers|profiles: what compare and campaign take.
int listCommand(const std::string& what, const std::string& suite, const std::string& tuned) {
  namespace fs = std::filesystem;
  if (what == "controllers") {
    for (ControllerType t : kAllControllerTypes) {
      std::printf("%-12s %s\n", std::string(controllerName(t)).c_str(), controllerSummary(t));
    }
    return 0;
  }
  if (what == "scenarios") {
    std::vector<fs::path> files;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(suite, ec)) {
      if (e.path().extension() == ".toml") files.push_back(e.path());
    }
    if (ec || files.empty()) {
      throw ConfigError("--suite", "\"" + suite + "\"", "a directory of scenario files (*.toml)");
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      const Scenario sc = loadScenarioFile(f.string());
      std::printf("%-28s %-22s control period %s s, %s s\n", f.filename().string().c_str(),
                  sc.name.c_str(), formatDouble(sc.controlPeriod()).c_str(),
                  formatDouble(sc.simulation.duration_s).c_str());
    }
    return 0;
  }
  // profiles
  const std::string root =
      tuned == kTunedBesideSuite ? (fs::path(suite).parent_path() / "tuned").string() : tuned;
  for (const auto& p : tunedProfiles(root)) {
    std::printf("%-16s control period %s s (%s)\n", p.name.c_str(),
                formatDouble(p.nominal.period_s).c_str(), p.dir.c_str());
  }
  return 0;
}

struct ListArgs {
  std::string what;
  std::string suite = "configs/suite";
  std::string tuned_dir = kTunedBesideSuite;
};

}  // namespace

Command addKeysCommand(CLI::App& app) {
  struct KeysArgs {
    bool markdown = false;
    std::string prefix;
  };
  auto a = std::make_shared<KeysArgs>();
  CLI::App* keys =
      app.add_subcommand("keys", "list every scenario key with its range, unit and source");
  keys->add_flag("--markdown", a->markdown, "print a Markdown table");
  keys->add_option("prefix", a->prefix, "only the keys that begin with it, e.g. plant.valve.");
  keys->footer("Example: hydroarc keys plant.valve.");
  return {keys, [a] { return keysCommand(a->markdown, a->prefix); }};
}

Command addListCommand(CLI::App& app) {
  auto a = std::make_shared<ListArgs>();
  CLI::App* list = app.add_subcommand(
      "list", "list what the commands take: scenarios of a suite, controllers, tuned profiles");
  list->add_option("what", a->what, "scenarios, controllers or profiles")
      ->required()
      ->check(CLI::IsMember({"scenarios", "controllers", "profiles"}));
  list->add_option("--suite", a->suite,
                   "with scenarios or profiles: the suite (default configs/suite)");
  list->add_option("--tuned", a->tuned_dir,
                   "with profiles: the root of the profiles (default: 'tuned' beside the suite)");
  list->footer("Example: hydroarc list profiles --suite configs/suite");
  return {list, [a] { return listCommand(a->what, a->suite, a->tuned_dir); }};
}

}  // namespace hydroarc::cli
