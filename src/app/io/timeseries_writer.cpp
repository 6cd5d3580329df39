#include "hydroarc/io/timeseries_writer.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "hdf5_util.hpp"
#include "hydroarc/io/os_io.hpp"

namespace hydroarc {
namespace fs = std::filesystem;
using namespace io_detail;

namespace {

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

}  // namespace hydroarc
