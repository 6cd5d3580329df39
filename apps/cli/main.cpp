// hydroarc command line: config -> scenario -> closed loop -> recorder -> files.
//   hydroarc run [CONFIG] --out DIR [--with FRAGMENT ...] [--set key=value ...]
//   hydroarc tune [--controller NAME|all] [--config F ...] --out DIR
//                                  (DIR/<profile>/<name>.toml, profile = the stem of F)
//   hydroarc tune --campaign SPEC --out DIR  (robust: p95 over drawn plants; DIR/<campaign>/)
//   hydroarc compare [--suite DIR] --out DIR [--threads N]  (comparison.csv, .md)
//   hydroarc campaign SPEC --out DIR [--threads N] [--resume] (runs.csv, aggregate.csv, .md)
//   hydroarc campaign SPEC --sample I --print-scenario [--controller NAME] [--scenario STEM]
//   hydroarc plot DIR                  (figures and report.html: python3 -m hydroarc.plot)
//   hydroarc keys [PREFIX]             (every scenario key, its range, unit and source)
//   hydroarc list scenarios|controllers|profiles
//   hydroarc diff A B                  (two run or comparison directories side by side)
// run (after ~2 s), tune and compare report progress on stderr (--quiet: none).
// Exit codes: 0 success, 2 bad input (nothing written; also a time series that
// would not fit in the free space), 1 other failure (a write error, another run
// writing the same --out), 130 / 143 SIGINT / SIGTERM (nothing written, the
// previous contents intact); plot returns the exit code of the Python process
// (2 for a bad directory). docs/outputs.md: the run directory and its files.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "command.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/io/run_directory.hpp"
#include "hydroarc/version.hpp"

int main(int argc, char** argv) {
  using namespace hydroarc::cli;
  // A file-size limit (ulimit -f) makes a write fail with EFBIG, reported and
  // cleaned up like any write error, instead of killing the process with its
  // temporaries left behind.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"hydroarc: observer-based NN adaptive robust control of a hydraulic swing cylinder"};
  app.require_subcommand(1);
  app.set_version_flag("--version", hydroarc::programLine());
  // In the order of `hydroarc --help`.
  const std::vector<Command> commands = {
      addRunCommand(app),  addTuneCommand(app), addCompareCommand(app), addCampaignCommand(app),
      addPlotCommand(app), addKeysCommand(app), addListCommand(app),    addDiffCommand(app)};

  // A first word that is no command and no option: name the nearest command.
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), word) == names.end()) {
      std::fprintf(stderr, "hydroarc: error: unknown command '%s'%s; the commands: %s\n",
                   word.c_str(), didYouMean(word, names).c_str(), joinWords(names).c_str());
      return kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadInput;
  }
  try {
    for (const Command& c : commands) {
      if (c.app->parsed()) return c.run();
    }
    return kExitBadInput;  // unreachable: require_subcommand(1)
  } catch (const hydroarc::Interrupted& e) {
    // The temporary directory is gone (RunDirectory); --out is as it was.
    std::fprintf(stderr, "hydroarc: %s; nothing written, the output directory is as it was\n",
                 e.what());
    return 128 + e.signo();
  } catch (const hydroarc::ConfigError& e) {
    std::fprintf(stderr, "hydroarc: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "hydroarc: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hydroarc: failure: %s\n", e.what());
    return 1;
  }
}
