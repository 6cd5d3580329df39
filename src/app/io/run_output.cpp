#include "hydroarc/io/run_output.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace hydroarc {
namespace fs = std::filesystem;

namespace {

// Lock-free (StopToken asserts it), so the handler may store to it.
std::atomic<int> g_stop_signal{0};

extern "C" void onStopSignal(int signo) {
  g_stop_signal.store(signo, std::memory_order_relaxed);
}

std::string osError(int err) {
  return std::strerror(err);
}

[[noreturn]] void throwOs(const std::string& what, const fs::path& p, int err) {
  throw std::runtime_error(what + " '" + p.string() + "': " + osError(err));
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

void writeAll(int fd, const char* data, std::size_t n, const fs::path& path) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      throwOs("cannot write", path, errno);
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
}

// --------------------------------------------------------------------------- CSV

/// timeseries.csv: the header of the selected columns, then one line per
/// written sample, each number in shortest round-trip form (std::to_chars, -0
/// as 0: the bytes of renderTimeseriesCsv), formatted into a 1 MiB buffer that
/// is written in whole blocks.
class CsvWriter final : public TimeseriesWriter {
 public:
  CsvWriter(fs::path path, std::vector<int> columns)
      : path_(std::move(path)), columns_(std::move(columns)), buf_(new char[kBufferBytes]) {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0) throwOs("cannot create", path_, errno);
    for (std::size_t i = 0; i < columns_.size(); ++i) {
      if (i > 0) buf_[pos_++] = ',';
      const std::string_view n = kColumnNames[static_cast<std::size_t>(columns_[i])];
      std::memcpy(buf_.get() + pos_, n.data(), n.size());
      pos_ += n.size();
    }
    buf_[pos_++] = '\n';
  }
  ~CsvWriter() override {
    if (fd_ >= 0) ::close(fd_);
  }
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  void write(const Row& row) override {
    if (pos_ + kMaxRowBytes > kBufferBytes) flush();
    char* p = buf_.get() + pos_;
    char* const end = buf_.get() + kBufferBytes;
    bool first = true;
    for (const int c : columns_) {
      if (!first) *p++ = ',';
      first = false;
      double v = row[static_cast<std::size_t>(c)];
      if (v == 0.0) v = 0.0;  // print -0 as 0 (formatDouble)
      p = std::to_chars(p, end, v).ptr;
    }
    *p++ = '\n';
    pos_ = static_cast<std::size_t>(p - buf_.get());
  }

  void finish(const std::string& /*config_toml*/, const std::string& /*summary_json*/) override {
    flush();
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) throwOs("cannot write", path_, errno);
  }

 private:
  static constexpr std::size_t kBufferBytes = std::size_t{1} << 20;
  // A shortest double is at most 24 characters ("-2.2250738585072014e-308"), plus a separator.
  static constexpr std::size_t kMaxRowBytes = kColumnCount * 25 + 1;

  void flush() {
    writeAll(fd_, buf_.get(), pos_, path_);
    pos_ = 0;
  }

  fs::path path_;
  std::vector<int> columns_;
  int fd_ = -1;
  std::unique_ptr<char[]> buf_;
  std::size_t pos_ = 0;
};

// --------------------------------------------------------------------------- HDF5

/// Closes an HDF5 identifier with its own close function.
class H5Id {
 public:
  H5Id() = default;
  H5Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~H5Id() { reset(); }
  H5Id(H5Id&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  H5Id& operator=(H5Id&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = -1;
    }
    return *this;
  }
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }
  /// Closes now; false if the close failed (a write error surfaces here).
  bool reset() {
    bool good = true;
    if (id_ >= 0 && close_ != nullptr) good = close_(id_) >= 0;
    id_ = -1;
    return good;
  }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

/// Before the first HDF5 call of the process: no clean-up of libhdf5 at exit.
/// Every file is closed explicitly; a file whose close failed (a full disk)
/// stays half-closed in the library, and its exit handler would crash on it
/// (SIGSEGV in H5F__close_cb) after the error was reported. Ignored if the
/// library was already in use (e.g. h5py in the same process).
void h5Start() {
  static std::once_flag once;
  std::call_once(once, [] { (void)H5dont_atexit(); });
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions
}

[[noreturn]] void h5Fail(const std::string& what, const fs::path& path) {
  const int err = errno;
  throw std::runtime_error(what + " '" + path.string() +
                           "': " + (err != 0 ? osError(err) : std::string("HDF5 library error")));
}

/// A variable-length UTF-8 string type.
H5Id h5Utf8Type(const fs::path& path) {
  H5Id type(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!type.ok() || H5Tset_size(type.get(), H5T_VARIABLE) < 0 ||
      H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0) {
    h5Fail("cannot create a string type for", path);
  }
  return type;
}

/// Writes the UTF-8 string attribute `name` on `obj` of the file at `path`.
void h5StringAttribute(hid_t obj, const char* name, const std::string& text, const fs::path& path) {
  const H5Id type = h5Utf8Type(path);
  H5Id space(H5Screate(H5S_SCALAR), H5Sclose);
  if (!space.ok()) h5Fail("cannot write attribute '" + std::string(name) + "' to", path);
  H5Id attr(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  const char* p = text.c_str();
  if (!attr.ok() || H5Awrite(attr.get(), type.get(), &p) < 0)
    h5Fail("cannot write attribute '" + std::string(name) + "' to", path);
}

/// timeseries.h5: one chunked, extensible 1-D float64 dataset per selected
/// column (named as in the CSV header, attribute "unit"), appended a block of
/// kBlock samples at a time; file attributes "columns" (the CSV header),
/// "config_toml" and "summary_json" (UTF-8 strings). -0 is stored as 0, as
/// the CSV prints it, so both files hold the same bits.
class Hdf5Writer final : public TimeseriesWriter {
 public:
  Hdf5Writer(fs::path path, std::vector<int> columns)
      : path_(std::move(path)), columns_(std::move(columns)) {
    h5Start();  // errors become exceptions below
    errno = 0;
    file_ = H5Id(H5Fcreate(path_.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (!file_.ok()) fail("cannot create");
    H5Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    const hsize_t chunk = kBlock;
    // No object times: the same run gives the same bytes (no clock in results).
    if (!dcpl.ok() || H5Pset_chunk(dcpl.get(), 1, &chunk) < 0 ||
        H5Pset_obj_track_times(dcpl.get(), 0) < 0) {
      fail("cannot create");
    }
    std::string header;
    for (const int c : columns_) {
      const hsize_t zero = 0;
      const hsize_t unlimited = H5S_UNLIMITED;
      H5Id space(H5Screate_simple(1, &zero, &unlimited), H5Sclose);
      const std::string name(kColumnNames[static_cast<std::size_t>(c)]);
      H5Id ds(H5Dcreate2(file_.get(), name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                         dcpl.get(), H5P_DEFAULT),
              H5Dclose);
      if (!ds.ok()) fail("cannot create dataset '" + name + "' in");
      stringAttribute(ds.get(), "unit", std::string(kColumnUnits[static_cast<std::size_t>(c)]));
      datasets_.push_back(std::move(ds));
      if (!header.empty()) header += ',';
      header += name;
    }
    stringAttribute(file_.get(), "columns", header);
    block_.resize(columns_.size() * kBlock);
  }

  void write(const Row& row) override {
    for (std::size_t i = 0; i < columns_.size(); ++i) {
      double v = row[static_cast<std::size_t>(columns_[i])];
      if (v == 0.0) v = 0.0;
      block_[i * kBlock + buffered_] = v;
    }
    if (++buffered_ == kBlock) flush();
  }

  void finish(const std::string& config_toml, const std::string& summary_json) override {
    flush();
    stringAttribute(file_.get(), "config_toml", config_toml);
    stringAttribute(file_.get(), "summary_json", summary_json);
    bool good = true;
    for (auto& ds : datasets_) good = ds.reset() && good;
    errno = 0;
    good = file_.reset() && good;
    if (!good) fail("cannot write");
  }

 private:
  static constexpr hsize_t kBlock = 16384;  // samples per chunk and per append

  [[noreturn]] void fail(const std::string& what) const { h5Fail(what, path_); }

  void stringAttribute(hid_t obj, const char* name, const std::string& text) const {
    h5StringAttribute(obj, name, text, path_);
  }

  void flush() {
    if (buffered_ == 0) return;
    // flush() runs on the writer's thread: a thread-safe libhdf5 keeps the
    // error-printing setting per thread.
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hsize_t size = written_ + buffered_;
    H5Id mem(H5Screate_simple(1, &buffered_, nullptr), H5Sclose);
    for (std::size_t i = 0; i < datasets_.size(); ++i) {
      const hid_t ds = datasets_[i].get();
      errno = 0;
      if (H5Dset_extent(ds, &size) < 0) fail("cannot write");
      H5Id file_space(H5Dget_space(ds), H5Sclose);
      if (!file_space.ok() ||
          H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &written_, nullptr, &buffered_,
                              nullptr) < 0 ||
          H5Dwrite(ds, H5T_NATIVE_DOUBLE, mem.get(), file_space.get(), H5P_DEFAULT,
                   block_.data() + i * kBlock) < 0) {
        fail("cannot write");
      }
    }
    written_ = size;
    buffered_ = 0;
  }

  fs::path path_;
  std::vector<int> columns_;
  H5Id file_;
  std::vector<H5Id> datasets_;
  std::vector<double> block_;  // column-major: block_[i * kBlock + k]
  hsize_t buffered_ = 0;
  hsize_t written_ = 0;
};

// --------------------------------------------------------------------------- async

/// Hands the rows to a writer on a thread of its own, so that formatting and
/// writing run beside the simulation: the loop copies each written row into a
/// block of kRows; full blocks go to the worker, which formats them (kBlocks
/// blocks in all: bounded memory; the loop waits when the worker is behind).
/// Decimation is applied here, before the copy. A write error of the worker is
/// rethrown in the loop at the next hand-over, and by finish().
class AsyncWriter final : public TimeseriesWriter {
 public:
  AsyncWriter(std::unique_ptr<TimeseriesWriter> inner, int decimation)
      : inner_(std::move(inner)), decimation_(decimation) {
    for (auto& b : blocks_) b.reserve(kRows);
    for (std::size_t i = 1; i < kBlocks; ++i) free_.push_back(&blocks_[i]);
    current_ = &blocks_[0];
    worker_ = std::thread([this] { work(); });
  }
  ~AsyncWriter() override { stop(); }
  AsyncWriter(const AsyncWriter&) = delete;
  AsyncWriter& operator=(const AsyncWriter&) = delete;

  void write(const Row& row) override {
    if (skip_ > 0) {
      --skip_;
      return;
    }
    skip_ = decimation_ - 1;
    current_->push_back(row);
    if (current_->size() == kRows) handOver();
  }

  void finish(const std::string& config_toml, const std::string& summary_json) override {
    if (!current_->empty()) handOver();
    stop();
    if (error_) std::rethrow_exception(error_);
    inner_->finish(config_toml, summary_json);
  }

 private:
  static constexpr std::size_t kRows = 4096;
  static constexpr std::size_t kBlocks = 4;
  using Block = std::vector<Row>;

  void handOver() {
    std::unique_lock<std::mutex> lock(mu_);
    if (error_) std::rethrow_exception(error_);
    full_.push_back(current_);
    cv_.notify_all();
    cv_.wait(lock, [this] { return !free_.empty() || error_; });
    if (error_) std::rethrow_exception(error_);
    current_ = free_.front();
    free_.pop_front();
  }

  void work() {
    while (true) {
      Block* b = nullptr;
      {
        std::unique_lock<std::mutex> lock(mu_);
        cv_.wait(lock, [this] { return !full_.empty() || stopping_; });
        if (full_.empty()) return;  // stopping, nothing left
        b = full_.front();
        full_.pop_front();
      }
      try {
        for (const Row& r : *b) inner_->write(r);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu_);
        error_ = std::current_exception();
        full_.clear();
        cv_.notify_all();
        return;
      }
      b->clear();
      std::lock_guard<std::mutex> lock(mu_);
      free_.push_back(b);
      cv_.notify_all();
    }
  }

  /// Lets the worker write what was handed over, then joins it.
  void stop() {
    if (!worker_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mu_);
      stopping_ = true;
      cv_.notify_all();
    }
    worker_.join();
  }

  std::unique_ptr<TimeseriesWriter> inner_;
  int decimation_;
  int skip_ = 0;
  std::array<Block, kBlocks> blocks_;
  Block* current_ = nullptr;
  std::deque<Block*> full_;
  std::deque<Block*> free_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::exception_ptr error_;
  std::thread worker_;
};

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

std::uintmax_t estimateTimeseriesBytes(OutputFormat format, long samples, int decimation,
                                       std::size_t columns) {
  const auto rows = static_cast<std::uintmax_t>((samples + decimation - 1) / decimation);
  if (format == OutputFormat::kHdf5) {
    // 8 bytes a value, chunk index and attributes well inside 1 MB plus 1 kB a chunk.
    return rows * columns * 8 + (rows / 16384 + 1) * columns * 1024 + (std::uintmax_t{1} << 20);
  }
  // At most 24 characters a number plus its separator, and the header.
  return rows * columns * 25 + 1024;
}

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

// --------------------------------------------------------------------------- writers

const char* TimeseriesWriter::fileName(OutputFormat format) {
  return format == OutputFormat::kHdf5 ? "timeseries.h5" : "timeseries.csv";
}

std::unique_ptr<TimeseriesWriter> makeTimeseriesWriter(OutputFormat format, const fs::path& path,
                                                       std::vector<int> columns, int decimation) {
  std::unique_ptr<TimeseriesWriter> inner;
  if (format == OutputFormat::kHdf5) {
    inner = std::make_unique<Hdf5Writer>(path, std::move(columns));
  } else {
    inner = std::make_unique<CsvWriter>(path, std::move(columns));
  }
  return std::make_unique<AsyncWriter>(std::move(inner), decimation);
}

std::string renderHdf5Table(const std::vector<TableColumn>& columns,
                            const std::vector<std::pair<std::string, std::string>>& attributes) {
  h5Start();  // errors become exceptions
  const auto rows = [](const TableColumn& c) {
    return std::visit([](const auto& v) { return v.size(); }, c.values);
  };
  const std::size_t n = columns.empty() ? 0 : rows(columns.front());
  for (const TableColumn& c : columns) {
    if (rows(c) != n) throw std::logic_error("renderHdf5Table: columns of different lengths");
  }
  // The file is built in memory (the core driver, no backing store): libhdf5
  // does no file I/O, so a full disk is an ordinary write error of the caller,
  // never a half-closed HDF5 file.
  const fs::path name("table.h5 (in memory)");
  H5Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!fapl.ok() || H5Pset_fapl_core(fapl.get(), std::size_t{1} << 20, 0) < 0)
    h5Fail("cannot create", name);
  errno = 0;
  H5Id file(H5Fcreate(name.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, fapl.get()), H5Fclose);
  if (!file.ok()) h5Fail("cannot create", name);
  const hsize_t len = n;
  H5Id space(H5Screate_simple(1, &len, nullptr), H5Sclose);
  H5Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  // No object times: the same table gives the same bytes (no clock in results).
  if (!space.ok() || !dcpl.ok() || H5Pset_obj_track_times(dcpl.get(), 0) < 0)
    h5Fail("cannot create", name);
  for (const TableColumn& c : columns) {
    const auto dataset = [&](hid_t file_type, hid_t mem_type, const void* data) {
      H5Id ds(H5Dcreate2(file.get(), c.name.c_str(), file_type, space.get(), H5P_DEFAULT,
                         dcpl.get(), H5P_DEFAULT),
              H5Dclose);
      if (!ds.ok() ||
          (n > 0 && H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)) {
        h5Fail("cannot write dataset '" + c.name + "' to", name);
      }
    };
    if (const auto* reals = std::get_if<std::vector<double>>(&c.values)) {
      std::vector<double> v(*reals);
      for (double& x : v) {
        if (x == 0.0) x = 0.0;  // -0 as the CSV prints it
      }
      dataset(H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data());
    } else if (const auto* ints = std::get_if<std::vector<std::int64_t>>(&c.values)) {
      dataset(H5T_STD_I64LE, H5T_NATIVE_INT64, ints->data());
    } else {
      const auto& texts = std::get<std::vector<std::string>>(c.values);
      std::vector<const char*> p;
      p.reserve(texts.size());
      for (const std::string& t : texts) p.push_back(t.c_str());
      const H5Id type = h5Utf8Type(name);
      dataset(type.get(), type.get(), p.data());
    }
  }
  for (const auto& [attr, text] : attributes) {
    h5StringAttribute(file.get(), attr.c_str(), text, name);
  }
  if (H5Fflush(file.get(), H5F_SCOPE_GLOBAL) < 0) h5Fail("cannot write", name);
  const ssize_t size = H5Fget_file_image(file.get(), nullptr, 0);
  if (size <= 0) h5Fail("cannot write", name);
  std::string image(static_cast<std::size_t>(size), '\0');
  if (H5Fget_file_image(file.get(), image.data(), image.size()) != size)
    h5Fail("cannot write", name);
  if (!file.reset()) h5Fail("cannot write", name);
  return image;
}

}  // namespace hydroarc
