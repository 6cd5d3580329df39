#include "hydroarc/io/run_directory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "hydroarc/io/os_io.hpp"
#include "hydroarc/params/param.hpp"

namespace hydroarc {
namespace fs = std::filesystem;
using namespace io_detail;

namespace {

// Lock-free (StopToken asserts it), so the handler may store to it.
std::atomic<int> g_stop_signal{0};

extern "C" void onStopSignal(int signo) {
  g_stop_signal.store(signo, std::memory_order_relaxed);
}

std::string humanBytes(std::uintmax_t b) {
  char buf[64];
  const double v = static_cast<double>(b);
  if (v >= 1e12) {
    std::snprintf(buf, sizeof buf, "%.1f TB", v / 1e12);
  } else if (v >= 1e9) {
    std::snprintf(buf, sizeof buf, "%.1f GB", v / 1e9);
  } else if (v >= 1e6) {
    std::snprintf(buf, sizeof buf, "%.1f MB", v / 1e6);
  } else {
    std::snprintf(buf, sizeof buf, "%.1f kB", v / 1e3);
  }
  return std::string(buf) + " (" + std::to_string(b) + " bytes)";
}

/// The absolute, normalised output directory (no trailing separator).
fs::path resolveOut(const std::string& out) {
  if (out.empty()) throw std::runtime_error("the output directory (--out) is empty");
  fs::path p = fs::absolute(fs::path(out)).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  // Through a symlink, the same directory must get the same lock and the same
  // temporary (and the link must stay a link): resolve it.
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(p, ec))) p = fs::weakly_canonical(p, ec);
  const std::string name = p.filename().string();
  if (name.empty() || name == "." || name == ".." || p == p.root_path()) {
    throw std::invalid_argument("cannot use '" + out +
                                "' as a run directory (give a named folder)");
  }
  // Publishing renames a new directory onto --out: the current directory (or
  // one that holds it) would be swapped out from under the shell.
  const fs::path cwd = fs::weakly_canonical(fs::current_path(ec), ec);
  const fs::path real = fs::weakly_canonical(p, ec);
  if (!ec && !cwd.empty()) {
    if (std::mismatch(real.begin(), real.end(), cwd.begin(), cwd.end()).first == real.end()) {
      throw std::invalid_argument(
          "cannot use '" + out + "' as a run directory: it is " +
          (real == cwd ? "the current directory" : "above the current directory") +
          ", which publishing replaces; give a folder inside it, e.g. --out " +
          (out == "." ? "results" : out + "/results"));
    }
  }
  return p;
}

/// mkdir -p with the operating system's reason on failure.
void makeDirectories(const fs::path& p) {
  if (p.empty() || p == p.root_path()) return;
  struct stat st {};
  if (::stat(p.c_str(), &st) == 0) {
    if (!S_ISDIR(st.st_mode)) throwOs("cannot create a directory in", p, ENOTDIR);
    return;
  }
  makeDirectories(p.parent_path());
  if (::mkdir(p.c_str(), 0777) != 0 && errno != EEXIST)
    throwOs("cannot create directory", p, errno);
}

}  // namespace

// --------------------------------------------------------------------------- signals

void installStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGXFSZ, SIG_IGN);
}

int stopSignal() {
  return g_stop_signal.load(std::memory_order_relaxed);
}

StopToken signalStopToken() {
  return StopToken(&g_stop_signal);
}

void throwIfStopped() {
  signalStopToken().throwIfRequested();
}

// --------------------------------------------------------------------------- free space
void checkFreeSpace(const std::string& out_dir, std::uintmax_t bytes) {
  fs::path p = resolveOut(out_dir);
  std::error_code ec;
  while (!fs::exists(p, ec) && p != p.root_path()) p = p.parent_path();
  const fs::space_info si = fs::space(p, ec);
  if (ec) return;  // unknown: let the writes report a full disk
  if (bytes > si.available) {
    throw InsufficientSpace("the time series would take up to " + humanBytes(bytes) +
                            ", more than the " + humanBytes(si.available) + " free on '" +
                            p.string() +
                            "'; raise output.decimation (write every N-th sample), select fewer "
                            "output.columns, or choose another --out");
  }
}

// --------------------------------------------------------------------------- run directory

bool isRunDirectoryFile(const std::string& name) {
  static const char* const kKnown[] = {
      "timeseries.csv",     "timeseries.h5",      "summary.json",
      "config.toml",        "fig2_tracking.png",  "fig2_tracking.svg",
      "fig3_estimates.png", "fig3_estimates.svg", "report.html"};
  return isOneOf(name, kKnown);
}

namespace {

bool allOf(std::string_view s, std::string_view chars) {
  return !s.empty() && s.find_first_not_of(chars) == std::string_view::npos;
}

}  // namespace

std::string temporaryBase(const std::string& name) {
  if (name.size() < 2 || name[0] != '.') return "";
  const std::string_view n(name);
  // C++ writers: ".NAME.tmp.<pid>".
  const std::size_t t = n.rfind(".tmp.");
  if (t != std::string_view::npos && t > 1 && allOf(n.substr(t + 5), "0123456789")) {
    return std::string(n.substr(1, t - 1));
  }
  // hydroarc.plot (rundir.atomic_output): ".NAME.<pid>.<8 hex>.tmp".
  if (n.size() > 5 && n.substr(n.size() - 4) == ".tmp") {
    const std::string_view body = n.substr(1, n.size() - 5);  // NAME.<pid>.<hex>
    const std::size_t h = body.rfind('.');
    if (h == std::string_view::npos || !allOf(body.substr(h + 1), "0123456789abcdef")) return "";
    const std::size_t p = body.rfind('.', h - 1);
    if (p == std::string_view::npos || p == 0 ||
        !allOf(body.substr(p + 1, h - p - 1), "0123456789"))
      return "";
    return std::string(body.substr(0, p));
  }
  return "";
}

bool isOneOf(const std::string& name, std::span<const char* const> known) {
  for (const char* k : known) {
    if (name == k) return true;
  }
  return false;
}

std::string summaryFieldText(double v) {
  return formatDouble(v);
}

std::string summaryFieldText(long v) {
  return std::to_string(v);
}

RunDirectory::RunDirectory(const std::string& out_dir, OwnFile own_file)
    : final_(resolveOut(out_dir)) {
  const fs::path parent = final_.parent_path();
  const std::string name = final_.filename().string();
  makeDirectories(parent);
  lock_path_ = parent / ("." + name + ".lock");
  // The lock file goes away with its run (the destructor unlinks it while it
  // still holds the lock), so a lock taken on a file another run has just
  // unlinked is no lock: take it again on the file the path names now.
  for (int attempt = 0;; ++attempt) {
    if (attempt == 100) {
      throw std::runtime_error("cannot take the lock '" + lock_path_.string() +
                               "': it was replaced under this run 100 times (a file system "
                               "whose inodes are not stable?); nothing written");
    }
    lock_fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (lock_fd_ < 0) throwOs("cannot create the lock file", lock_path_, errno);
    if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(lock_fd_);
      lock_fd_ = -1;
      if (err == EWOULDBLOCK) {
        throw std::runtime_error("another hydroarc run is writing '" + final_.string() +
                                 "' (it holds the lock '" + lock_path_.string() +
                                 "'); nothing written: wait for it or choose another --out");
      }
      throwOs("cannot lock", lock_path_, err);
    }
    struct stat held {};
    struct stat named {};
    if (::fstat(lock_fd_, &held) == 0 && ::stat(lock_path_.c_str(), &named) == 0 &&
        held.st_ino == named.st_ino && held.st_dev == named.st_dev) {
      break;
    }
    ::close(lock_fd_);
    lock_fd_ = -1;
  }
  try {
    std::error_code ec;
    if (fs::exists(fs::symlink_status(final_, ec))) {
      if (!fs::is_directory(final_, ec)) throwOs("cannot use as a run directory", final_, ENOTDIR);
      for (const auto& e : fs::directory_iterator(final_, ec)) {
        const std::string f = e.path().filename().string();
        // A writer's temporary of one of this directory's files (a killed
        // `hydroarc plot` leaves its figure's) belongs to it too.
        const std::string base = temporaryBase(f);
        const bool own = own_file(f) || (!base.empty() && own_file(base));
        if (!own || e.is_directory(ec)) {
          // Bad input (exit 2): another command's result, or not hydroarc's.
          throw std::invalid_argument(
              "'" + final_.string() + "' holds '" + f +
              "', which this command does not write (another command's result, or not "
              "hydroarc's); it replaces the whole directory, so it refuses: choose another "
              "--out or move it");
        }
      }
      if (ec) throwOs("cannot read", final_, ec.value());
    }
    // Temporaries of earlier runs into this directory that were killed outright
    // (the lock says none of them is running).
    // Exactly ".NAME.tmp.<pid>" (and its ".old"), not a sibling "NAME.tmp.x"'s.
    const std::string stale = "." + name + ".tmp.";
    for (const auto& e : fs::directory_iterator(parent, ec)) {
      std::string f = e.path().filename().string();
      if (f.size() > 4 && f.compare(f.size() - 4, 4, ".old") == 0) f.resize(f.size() - 4);
      if (f.size() > stale.size() && f.rfind(stale, 0) == 0 &&
          f.find_first_not_of("0123456789", stale.size()) == std::string::npos) {
        fs::remove_all(e.path(), ec);
      }
    }
    temp_ = parent / (stale + std::to_string(static_cast<long>(::getpid())));
    if (::mkdir(temp_.c_str(), 0777) != 0) {
      const int err = errno;
      temp_.clear();
      throwOs("cannot create directory", parent / (stale + std::to_string(::getpid())), err);
    }

  } catch (...) {
    releaseLock();
    throw;
  }
}

void RunDirectory::releaseLock() {
  if (lock_fd_ < 0) return;
  ::unlink(lock_path_.c_str());  // still locked: no other run holds this file
  ::close(lock_fd_);
  lock_fd_ = -1;
}

RunDirectory::~RunDirectory() {
  if (!published_ && !temp_.empty()) {
    std::error_code ec;
    fs::remove_all(temp_, ec);
  }
  releaseLock();
}

void RunDirectory::writeFile(const std::string& name, const std::string& content) const {
  const fs::path p = temp_ / name;
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) throwOs("cannot create", p, errno);
  try {
    writeAll(fd, content.data(), content.size(), p);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) throwOs("cannot write", p, errno);
}

void RunDirectory::publish() {
  sigset_t stop, old;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop, &old);
  struct Restore {
    sigset_t* old;
    ~Restore() { pthread_sigmask(SIG_SETMASK, old, nullptr); }
  } restore{&old};
  throwIfStopped();
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(final_, ec))) {
    if (::rename(temp_.c_str(), final_.c_str()) != 0) throwOs("cannot publish", final_, errno);
    published_ = true;
    return;
  }
  // Swap the new directory and the old one in one step, then remove the old.
  if (::renameat2(AT_FDCWD, temp_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) != 0) {
    if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
      throwOs("cannot publish", final_, errno);
    // A file system without RENAME_EXCHANGE: move the old aside, then the new in.
    const fs::path aside = temp_.string() + ".old";
    if (::rename(final_.c_str(), aside.c_str()) != 0) throwOs("cannot move aside", final_, errno);
    if (::rename(temp_.c_str(), final_.c_str()) != 0) {
      const int err = errno;
      ::rename(aside.c_str(), final_.c_str());
      throwOs("cannot publish", final_, err);
    }
    published_ = true;
    fs::remove_all(aside, ec);
    return;
  }
  published_ = true;
  fs::remove_all(temp_, ec);  // now the previous contents
}

}  // namespace hydroarc
