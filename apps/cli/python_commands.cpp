// The commands that run a module of the Python package: hydroarc plot DIR
// (figures and report.html of a run, comparison or campaign directory) and
// hydroarc diff A B (two run or comparison directories side by side).
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"

// The interpreter and the source tree's python/ directory, set by CMake.
#ifndef HYDROARC_PYTHON_EXECUTABLE
#define HYDROARC_PYTHON_EXECUTABLE "/usr/bin/python3"
#endif
#ifndef HYDROARC_PYTHON_DIR
#error "HYDROARC_PYTHON_DIR (the source python/ directory) must be defined by the build"
#endif
#ifndef HYDROARC_PYTHON_INSTALL_DIR
#error "HYDROARC_PYTHON_INSTALL_DIR (the package's directory under the prefix) must be defined"
#endif

extern char** environ;

namespace hydroarc::cli {
namespace {

// The directory that holds the hydroarc package this binary runs: the installed
// one (PREFIX/lib/python3/dist-packages beside PREFIX/bin/hydroarc) when the
// binary is installed, else the source tree's python/ (a build tree).
std::string pythonPackageDir(const std::string& module) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / HYDROARC_PYTHON_INSTALL_DIR;
    // The module this command runs (hydroarc.diff -> hydroarc/diff.py), so that an
    // older installed package without it is not taken.
    std::string file = module;
    std::replace(file.begin(), file.end(), '.', '/');
    if (fs::is_regular_file(installed / (file + ".py"), ec)) return installed.string();
  }
  return HYDROARC_PYTHON_DIR;
}

}  // namespace

int runPythonModule(const std::string& module, const std::vector<std::string>& args) {
  const std::string python = HYDROARC_PYTHON_EXECUTABLE;
  std::string pythonpath = "PYTHONPATH=" + pythonPackageDir(module);
  std::vector<std::string> env_store;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    if (std::strncmp(*e, "PYTHONPATH=", 11) == 0) {
      if ((*e)[11] != '\0') pythonpath += std::string(":") + (*e + 11);
    } else {
      env_store.emplace_back(*e);
    }
  }
  env_store.push_back(pythonpath);
  std::vector<char*> envp;
  for (auto& e : env_store) envp.push_back(e.data());
  envp.push_back(nullptr);

  std::vector<std::string> args_store = {python, "-m", module};
  args_store.insert(args_store.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : args_store) argv.push_back(a.data());
  argv.push_back(nullptr);

  std::fflush(stdout);
  std::fflush(stderr);
  pid_t pid = 0;
  const int err = ::posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), envp.data());
  if (err != 0) {
    std::fprintf(stderr, "hydroarc: failure: cannot run %s: %s\n", python.c_str(),
                 std::strerror(err));
    return 1;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      std::fprintf(stderr, "hydroarc: failure: waiting for %s: %s\n", python.c_str(),
                   std::strerror(errno));
      return 1;
    }
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) {
    std::fprintf(stderr, "hydroarc: failure: %s killed by signal %d\n", python.c_str(),
                 WTERMSIG(status));
    return 128 + WTERMSIG(status);
  }
  return 1;
}

Command addPlotCommand(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  CLI::App* plot = app.add_subcommand(
      "plot",
      "figures and report.html of a run, comparison or campaign directory (python3 -m "
      "hydroarc.plot)");
  plot->add_option("dir", *dir, "run, comparison or campaign directory")->required();
  plot->footer("Example: hydroarc plot results/paper");
  return {plot, [dir] { return runPythonModule("hydroarc.plot", {*dir}); }};
}

Command addDiffCommand(CLI::App& app) {
  auto dirs = std::make_shared<std::vector<std::string>>(2);
  CLI::App* diff = app.add_subcommand(
      "diff",
      "two run or comparison directories side by side: every metric with B/A, the config keys "
      "that differ, the first differing sample (exit 0 same, 1 different, 2 bad input)");
  diff->add_option("a", (*dirs)[0], "run or comparison directory A")->required();
  diff->add_option("b", (*dirs)[1], "run or comparison directory B, of the same kind")->required();
  diff->footer("Example: hydroarc diff results/paper results/paper_pid");
  // "--": a directory named like an option is still a directory.
  return {diff, [dirs] {
            return runPythonModule("hydroarc.diff", {"--", (*dirs)[0], (*dirs)[1]});
          }};
}

}  // namespace hydroarc::cli
