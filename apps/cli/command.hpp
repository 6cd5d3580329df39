// The hydroarc command line, one file per command (issue 18's layout): each
// add*Command registers its subcommand and its options on the application and
// returns what running it does once the command line has been parsed. The
// options of a command live in its own struct, so no command shares a variable
// with another.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "hydroarc/control/controller_type.hpp"
#include "hydroarc/sim/scenario.hpp"

namespace hydroarc::cli {

// Exit codes (docs/cli.md): 0 success, 1 other failure, 2 bad input.
inline constexpr int kExitBadInput = 2;

struct Command {
  CLI::App* app = nullptr;   // the parsed() subcommand
  std::function<int()> run;  // called once, after a successful parse
};

Command addRunCommand(CLI::App& app);
Command addTuneCommand(CLI::App& app);
Command addCompareCommand(CLI::App& app);
Command addCampaignCommand(CLI::App& app);
Command addPlotCommand(CLI::App& app);
Command addKeysCommand(CLI::App& app);
Command addListCommand(CLI::App& app);
Command addDiffCommand(CLI::App& app);

// PYTHONPATH=<the package's directory>[:$PYTHONPATH] python3 -m MODULE ARGS...,
// no shell in between (python_commands.cpp); returns the child's exit code.
int runPythonModule(const std::string& module, const std::vector<std::string>& args);

// --- shared by several commands (common.cpp) ---

// The leading comment of a written config.toml: what produced it.
std::string provenanceComment();

// CONFIG (or the built-in paper scenario), then each --with fragment, then each
// --set, validated; --with gains of another profile refused unless force_gains.
Scenario resolveScenario(const std::string& config, const std::vector<std::string>& withs,
                         const std::vector<std::string>& sets, bool force_gains);

// The controller names, for CLI11's IsMember checks.
std::vector<std::string> controllerNames();

// --controller values (names or "all"; empty = all), without repeats.
std::vector<ControllerType> controllerList(const std::vector<std::string>& names);

// A warning on stderr for each --set of a scenario key that none of `types`
// reads (pid.kp with controller nnarc): the run is right, the --set does nothing.
// Other keys (campaign.*, draw.*) are the caller's to check.
void warnUnreadSets(const std::vector<std::string>& sets, const std::vector<ControllerType>& types);

// " (did you mean 'run'?)" for the nearest of `words` within two edits, or a
// word it begins; "" when none is near.
std::string didYouMean(const std::string& word, const std::vector<std::string>& words);

// "a, b, c".
std::string joinWords(const std::vector<std::string>& words);

}  // namespace hydroarc::cli
