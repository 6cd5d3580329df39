// The campaign's journal (engine.hpp, docs/campaigns.md "Journal and resume"):
// one checksummed row a line, appended as each run finishes; read back line by
// line on --resume, and row by row, in place, when the campaign is published.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include "hydroarc/campaign/engine.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/io/os_io.hpp"

namespace hydroarc {
namespace fs = std::filesystem;
using io_detail::throwOs;

namespace {

std::string journalHeader(const CampaignPlan& plan, const std::string& program) {
  return "# hydroarc campaign journal v1 hash=" + plan.hash +
         " items=" + std::to_string(plan.itemCount()) + " program=" + program;
}

}  // namespace

Journal::Journal(const fs::path& final_dir, const CampaignPlan& plan, bool resume,
                 const std::string& program)
    : mu_(std::make_unique<std::mutex>()) {
  path_ = pathFor(final_dir);
  // Where each item's row lies in the file, not the row: 12 bytes an item.
  offsets_.assign(plan.itemCount(), 0);
  lengths_.assign(plan.itemCount(), 0);
  const std::string header = journalHeader(plan, program);
  const std::string columns = runsCsvHeader(plan) + ",checksum";
  std::error_code ec;
  const bool exists = fs::exists(path_, ec);
  std::uint64_t keep = 0;  // bytes of the file that stay
  bool write_header = true;
  if (exists) {
    std::ifstream in(path_, std::ios::binary);
    if (!in) throwOs("cannot read the journal", path_, errno);
    // Line by line (a journal of many rows is never held whole); whole lines
    // only: a torn last line (a kill while writing) is cut off.
    std::string line;
    std::uint64_t pos = 0;
    std::size_t whole_lines = 0;
    std::string first;
    const auto refuseUnlessSame = [&](const std::string& what, const std::string& expected,
                                      bool is_header) {
      if (what == expected) return;
      if (is_header) {
        const auto h = what.find("hash=");
        const std::string old_hash = h == std::string::npos ? "?" : what.substr(h + 5, 16);
        if (old_hash != plan.hash) {
          throw ConfigError("--resume", "\"" + final_dir.string() + "\"",
                            "the same spec as the journal '" + path_.string() +
                                "' was written for (its hash " + old_hash + ", this spec's " +
                                plan.hash +
                                "): resume with the same spec file and --set, or choose another "
                                "--out");
        }
        throw ConfigError("--resume", "\"" + final_dir.string() + "\"",
                          "the program that wrote the journal '" + path_.string() + "' (" + what +
                              "); this is " + program +
                              ": its rows would mix two builds; finish it with that build, or "
                              "start over in another --out");
      }
      // Rows of another results schema (a journal written before a field was
      // added) would all fail to parse and run again unsaid: refuse them.
      throw ConfigError("--resume", "\"" + final_dir.string() + "\"",
                        "a journal of this build's columns: '" + path_.string() +
                            "' has the columns '" + what + "', this build '" + expected +
                            "' (another results schema, docs/results.md); finish it with the "
                            "build that wrote it, or delete the journal to start over");
    };
    std::size_t rows_found = 0;
    while (std::getline(in, line)) {
      if (in.eof()) break;  // no newline: torn
      const std::uint64_t start = pos;
      pos += line.size() + 1;
      ++whole_lines;
      if (whole_lines == 1) {
        first = line;
        continue;
      }
      if (whole_lines == 2) {
        if (!resume) continue;  // refused below, with the row count
        refuseUnlessSame(first, header, true);
        refuseUnlessSame(line, columns, false);
        continue;
      }
      ++rows_found;
      if (!resume) continue;
      const std::string_view l = line;
      const std::size_t comma = l.rfind(',');
      bool good = comma != std::string_view::npos && l.size() - comma == 17 &&
                  fnv1a(l.substr(0, comma)) == l.substr(comma + 1);
      if (good) {
        try {
          const RunRow r = parseRow(plan, l.substr(0, comma));
          const std::size_t idx = plan.index(r.sample, r.scenario, r.controller);
          if (lengths_[idx] == 0) {
            offsets_[idx] = start;
            lengths_[idx] = static_cast<std::uint32_t>(comma);
            ++finished_;
          }
        } catch (const std::exception&) {
          good = false;
        }
      }
      if (!good) ++dropped_;
    }
    // A read error is not the end of the file: cutting there would lose rows.
    if (in.bad()) throwOs("cannot read the journal", path_, errno != 0 ? errno : EIO);
    if (!resume && whole_lines > 0) {
      throw ConfigError("--out", "\"" + final_dir.string() + "\"",
                        "a directory without an unfinished campaign: its journal '" +
                            path_.string() + "' holds " + std::to_string(rows_found) +
                            " rows; add --resume to finish that campaign, or delete the journal "
                            "to start over");
    }
    if (whole_lines >= 2) {
      write_header = false;
      keep = pos;
    }
  }
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0) throwOs("cannot create the journal", path_, errno);
  if (::ftruncate(fd_, static_cast<off_t>(keep)) != 0)
    throwOs("cannot cut the journal", path_, errno);
  end_ = keep;
  if (write_header) {
    const std::string h = header + "\n" + columns + "\n";
    writeAt(h);
  }
}

fs::path Journal::pathFor(const fs::path& final_dir) {
  // Built in place: GCC 12's -Wrestrict misfires on "." + std::string (PR 105329).
  std::string name(1, '.');
  name += final_dir.filename().string();
  name += ".journal.csv";
  return final_dir.parent_path() / name;
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

void Journal::writeAt(const std::string& text) {
  // One pwrite per line at the end: a kill leaves at most a torn last line.
  const char* p = text.data();
  std::size_t n = text.size();
  while (n > 0) {
    const ssize_t w = ::pwrite(fd_, p, n, static_cast<off_t>(end_));
    if (w <= 0) {
      if (w < 0 && errno == EINTR) continue;
      throwOs("cannot write the journal", path_, w < 0 ? errno : EIO);
    }
    p += w;
    n -= static_cast<std::size_t>(w);
    end_ += static_cast<std::uint64_t>(w);
  }
}

void Journal::append(std::size_t index, const std::string& row) {
  if (row.empty() || row.size() > std::numeric_limits<std::uint32_t>::max()) {
    throw std::length_error("campaign journal: a row of " + std::to_string(row.size()) +
                            " bytes (1 to 4 GB allowed)");
  }
  std::lock_guard<std::mutex> lock(*mu_);
  if (lengths_[index] != 0) return;
  const std::uint64_t start = end_;
  writeAt(row + "," + fnv1a(row) + "\n");
  offsets_[index] = start;
  lengths_[index] = static_cast<std::uint32_t>(row.size());
  ++finished_;
}

std::string Journal::row(std::size_t index) const {
  std::lock_guard<std::mutex> lock(*mu_);
  std::string out(lengths_[index], '\0');
  std::size_t got = 0;
  while (got < out.size()) {
    const ssize_t r =
        ::pread(fd_, out.data() + got, out.size() - got, static_cast<off_t>(offsets_[index] + got));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) throwOs("cannot read the journal", path_, r < 0 ? errno : EIO);
    got += static_cast<std::size_t>(r);
  }
  return out;
}

void Journal::remove() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  std::error_code ec;
  fs::remove(path_, ec);
}
}  // namespace hydroarc
