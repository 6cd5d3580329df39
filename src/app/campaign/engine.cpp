#include "hydroarc/campaign/engine.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "hydroarc/campaign/aggregate.hpp"
#include "hydroarc/eval/parallel.hpp"
#include "hydroarc/eval/tuning.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/controller_factory.hpp"

namespace hydroarc {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void throwOs(const std::string& what, const fs::path& p, int err) {
  throw std::runtime_error(what + " '" + p.string() + "': " + std::strerror(err));
}

std::string journalHeader(const CampaignPlan& plan, const std::string& program) {
  return "# hydroarc campaign journal v1 hash=" + plan.hash +
         " items=" + std::to_string(plan.itemCount()) + " program=" + program;
}

std::string jsonString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      o += buf;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

}  // namespace

// --------------------------------------------------------------------------- journal

Journal::Journal(const fs::path& final_dir, const CampaignPlan& plan, bool resume,
                 const std::string& program)
    : mu_(std::make_unique<std::mutex>()) {
  path_ = final_dir.parent_path() / ("." + final_dir.filename().string() + ".journal.csv");
  rows_.assign(plan.itemCount(), std::string());
  const std::string header = journalHeader(plan, program);
  std::error_code ec;
  const bool exists = fs::exists(path_, ec);
  std::size_t keep = 0;  // bytes of the file that stay
  bool write_header = true;
  if (exists) {
    std::ifstream in(path_, std::ios::binary);
    if (!in) throwOs("cannot read the journal", path_, errno);
    std::ostringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    // Whole lines only: a torn last line (a kill while writing) is cut off.
    const std::size_t end = text.rfind('\n');
    const std::size_t whole = end == std::string::npos ? 0 : end + 1;
    std::vector<std::string_view> lines;
    for (std::size_t p = 0; p < whole;) {
      const std::size_t nl = text.find('\n', p);
      lines.emplace_back(text.data() + p, nl - p);
      p = nl + 1;
    }
    std::size_t rows_found = 0;
    if (lines.size() >= 2) rows_found = lines.size() - 2;
    if (!resume && !lines.empty()) {
      throw ConfigError("--out", "\"" + final_dir.string() + "\"",
                        "a directory without an unfinished campaign: its journal '" +
                            path_.string() + "' holds " + std::to_string(rows_found) +
                            " rows; add --resume to finish that campaign, or delete the journal "
                            "to start over");
    }
    if (lines.size() >= 2) {
      if (lines[0] != header) {
        const std::string old(lines[0]);
        const auto h = old.find("hash=");
        const std::string old_hash = h == std::string::npos ? "?" : old.substr(h + 5, 16);
        if (old_hash != plan.hash) {
          throw ConfigError("--resume", "\"" + final_dir.string() + "\"",
                            "the same spec as the journal '" + path_.string() +
                                "' was written for (its hash " + old_hash + ", this spec's " +
                                plan.hash +
                                "): resume with the same spec file and --set, or choose another "
                                "--out");
        }
        throw ConfigError("--resume", "\"" + final_dir.string() + "\"",
                          "the program that wrote the journal '" + path_.string() + "' (" + old +
                              "); this is " + program +
                              ": its rows would mix two builds; finish it with that build, or "
                              "start over in another --out");
      }
      // Rows of another results schema (a journal written before a field was
      // added) would all fail to parse and run again unsaid: refuse them.
      const std::string columns = runsCsvHeader(plan) + ",checksum";
      if (lines[1] != columns) {
        throw ConfigError("--resume", "\"" + final_dir.string() + "\"",
                          "a journal of this build's columns: '" + path_.string() +
                              "' has the columns '" + std::string(lines[1]) + "', this build '" +
                              columns +
                              "' (another results schema, docs/results.md); finish it with the "
                              "build that wrote it, or delete the journal to start over");
      }
      for (std::size_t i = 2; i < lines.size(); ++i) {
        const std::string_view l = lines[i];
        const std::size_t comma = l.rfind(',');
        bool good = comma != std::string_view::npos && l.size() - comma == 17 &&
                    fnv1a(l.substr(0, comma)) == l.substr(comma + 1);
        if (good) {
          try {
            const RunRow r = parseRow(plan, l.substr(0, comma));
            const std::size_t idx = plan.index(r.sample, r.scenario, r.controller);
            if (rows_[idx].empty()) {
              rows_[idx] = std::string(l.substr(0, comma));
              ++finished_;
            }
          } catch (const std::exception&) {
            good = false;
          }
        }
        if (!good) ++dropped_;
      }
      write_header = false;
      keep = whole;
    }
  }
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0) throwOs("cannot create the journal", path_, errno);
  if (::ftruncate(fd_, static_cast<off_t>(keep)) != 0)
    throwOs("cannot cut the journal", path_, errno);
  if (::lseek(fd_, 0, SEEK_END) < 0) throwOs("cannot seek in the journal", path_, errno);
  if (write_header) {
    const std::string h = header + "\n" + runsCsvHeader(plan) + ",checksum\n";
    if (::write(fd_, h.data(), h.size()) != static_cast<ssize_t>(h.size())) {
      throwOs("cannot write the journal", path_, errno);
    }
  }
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

void Journal::append(std::size_t index, const std::string& row) {
  std::lock_guard<std::mutex> lock(*mu_);
  if (!rows_[index].empty()) return;
  const std::string line = row + "," + fnv1a(row) + "\n";
  // One write per row: a kill leaves at most a torn last line.
  const char* p = line.data();
  std::size_t n = line.size();
  while (n > 0) {
    const ssize_t w = ::write(fd_, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      throwOs("cannot write the journal", path_, errno);
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  rows_[index] = row;
  ++finished_;
}

void Journal::remove() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  std::error_code ec;
  fs::remove(path_, ec);
}

// --------------------------------------------------------------------------- threads

void runItems(const CampaignPlan& plan, unsigned threads, std::size_t work,
              const std::function<std::optional<std::size_t>()>& next,
              const std::function<void(std::size_t, const std::string&)>& done) {
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mu;
  // The signal handlers' token: a long run in flight stops within
  // kStopCheckSamples samples; its item stays unfinished, out of the journal.
  const StopToken stop = signalStopToken();
  const auto worker = [&]() {
    try {
      while (!failed.load() && !stop.requested()) {
        const std::optional<std::size_t> i = next();
        if (!i) break;
        done(*i, renderRow(plan, runItem(plan, *i, stop)));
      }
    } catch (const Interrupted&) {
      // Stopped inside a run: the caller sees stopSignal() and keeps the journal.
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mu);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  runOnThreads(resolveThreads(threads, work), worker);
  if (error) std::rethrow_exception(error);
}

// --------------------------------------------------------------------------- coordinator

CampaignRun::CampaignRun(const CampaignPlan& plan, const CampaignOptions& opt)
    : plan_(plan), opt_(opt) {
  checkCampaignFits(plan, opt.out_dir);  // before the lock: nothing created if refused
  dir_ = std::make_unique<RunDirectory>(opt.out_dir, isCampaignDirectoryFile);
  const fs::path final_dir = dir_->finalDir();
  std::ifstream in(final_dir / "summary.json");
  std::stringstream ss;
  if (in) ss << in.rdbuf();
  const std::string held = ss.str();
  // A finished campaign of another spec is never replaced by accident (with
  // or without --resume); the same spec's is (the same command, rerun).
  if (!held.empty() && held.find("\"spec_hash\": \"" + plan.hash + "\"") == std::string::npos) {
    const auto field = [&held](const std::string& name) {
      const std::size_t k = held.find("\"" + name + "\": \"");
      if (k == std::string::npos) return std::string("?");
      const std::size_t b = k + name.size() + 5;
      return held.substr(b, held.find('"', b) - b);
    };
    const std::string what =
        held.find("\"spec_hash\"") == std::string::npos
            ? "a summary.json that no campaign wrote (another command's result)"
            : "the finished campaign '" + field("campaign") + "' (spec hash " + field("spec_hash") +
                  "; this spec's is " + plan.hash + ")";
    throw ConfigError("--out", "\"" + final_dir.string() + "\"",
                      "a directory without another result: it holds " + what +
                          ", which this campaign would replace; choose another --out, or remove "
                          "that directory first");
  }
  if (opt.resume) {
    const fs::path j =
        final_dir.parent_path() / ("." + final_dir.filename().string() + ".journal.csv");
    std::error_code ec;
    if (!fs::exists(j, ec) && !held.empty()) {
      already_published_ = true;
      return;
    }
  }
  journal_ = std::make_unique<Journal>(dir_->finalDir(), plan, opt.resume, opt.program);
  for (std::size_t i = 0; i < plan.itemCount(); ++i) {
    if (journal_->rows()[i].empty()) pending_.push_back(i);
  }
  if (!opt.quiet && !pending_.empty()) {
    progress_ = std::make_unique<Progress>("hydroarc campaign", static_cast<long>(pending_.size()));
  }
}

CampaignRun::~CampaignRun() = default;

void CampaignRun::record(std::size_t index, const std::string& row) {
  journal_->append(index, row);
  if (progress_) progress_->advance();
}

std::optional<std::size_t> CampaignRun::next() {
  std::lock_guard<std::mutex> lock(mu_);
  if (stopSignal() != 0 || cursor_ >= pending_.size()) return std::nullopt;
  return pending_[cursor_++];
}

std::vector<std::size_t> CampaignRun::nextChunk(std::size_t n) {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<std::size_t> out;
  while (out.size() < n && stopSignal() == 0 && cursor_ < pending_.size()) {
    out.push_back(pending_[cursor_++]);
  }
  return out;
}

bool CampaignRun::complete() const {
  return journal_->finished() == plan_.itemCount();
}

void CampaignRun::cancelProgress() {
  if (progress_) progress_->cancel();
}

void CampaignRun::publish() {
  if (progress_) progress_->finish();
  const std::vector<std::string>& lines = journal_->rows();
  results_.clear();
  results_.reserve(lines.size());
  std::string runs = runsCsvHeader(plan_) + "\n";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].empty()) throw std::logic_error("campaign: publishing with items missing");
    results_.push_back(parseRow(plan_, lines[i]));
    runs += lines[i];
    runs += '\n';
  }
  const std::vector<AggregateEntry> agg = aggregateCampaign(plan_, results_);
  long counts[kRunStatusNames.size()] = {};
  for (const RunRow& r : results_) ++counts[static_cast<int>(r.status)];
  std::string json = "{\n  \"campaign\": " + jsonString(plan_.spec.name) +
                     ",\n  \"spec_hash\": " + jsonString(plan_.hash) +
                     ",\n  \"program\": " + jsonString(opt_.program) +
                     ",\n  \"samples\": " + std::to_string(plan_.spec.samples) +
                     ",\n  \"seed\": " + std::to_string(plan_.spec.seed) + ",\n  \"scenarios\": [";
  for (std::size_t s = 0; s < plan_.scenarios.size(); ++s) {
    json += (s ? ", " : "") + jsonString(plan_.scenarios[s]);
  }
  json += "],\n  \"controllers\": [";
  for (std::size_t c = 0; c < plan_.controllers.size(); ++c) {
    json += (c ? ", " : "") + jsonString(std::string(controllerName(plan_.controllers[c])));
  }
  json += "],\n  \"items\": " + std::to_string(plan_.itemCount()) + ",\n  \"status\": {";
  for (std::size_t k = 0; k < kRunStatusNames.size(); ++k) {
    json += std::string(k ? ", " : "") + "\"" + std::string(kRunStatusNames[k]) +
            "\": " + std::to_string(counts[k]);
  }
  json += "}\n}\n";
  if (plan_.spec.format == OutputFormat::kHdf5) {
    dir_->writeFile("runs.h5",
                    renderHdf5Table(runsTable(plan_, results_), {{"columns", runsCsvHeader(plan_)},
                                                                 {"spec_toml", plan_.spec_toml},
                                                                 {"summary_json", json}}));
  } else {
    dir_->writeFile("runs.csv", runs);
  }
  dir_->writeFile("aggregate.csv", renderAggregateCsv(plan_, agg));
  dir_->writeFile("aggregate.md", renderAggregateMarkdown(plan_, agg));
  dir_->writeFile("spec.toml", plan_.spec_toml);
  dir_->writeFile("summary.json", json);
  dir_->publish();
  journal_->remove();
}

std::string campaignReport(const CampaignPlan& plan, const std::vector<RunRow>& rows) {
  const std::vector<AggregateEntry> agg = aggregateCampaign(plan, rows);
  char buf[256];
  std::string o;
  std::snprintf(buf, sizeof buf, "  %-20s %-26s %6s %6s %8s %11s %11s %11s %6s\n", "scenario",
                "controller", "n", "failed", "failure", "median RMS", "p95 RMS", "worst RMS",
                "best");
  o += buf;
  for (const AggregateEntry& e : agg) {
    const ControllerType t = plan.controllers[e.controller];
    const std::string name =
        std::string(controllerName(t)) + (isUpperBound(t) ? " (upper bound)" : "");
    char best[32];
    if (std::isnan(e.best)) {
      std::snprintf(best, sizeof best, "-");
    } else {
      std::snprintf(best, sizeof best, "%.0f%%", 100.0 * e.best);
    }
    // A statistic of no successful run is n/a, not "nan".
    const auto stat = [](double v) {
      char s[32];
      if (std::isnan(v)) return std::string("n/a");
      std::snprintf(s, sizeof s, "%.3e", v);
      return std::string(s);
    };
    char failure[32];
    if (std::isnan(e.failure_rate)) {
      std::snprintf(failure, sizeof failure, "n/a");
    } else {
      std::snprintf(failure, sizeof failure, "%.1f%%", 100.0 * e.failure_rate);
    }
    std::snprintf(buf, sizeof buf, "  %-20s %-26s %6ld %6ld %8s %11s %11s %11s %6s\n",
                  plan.scenarios[e.scenario].c_str(), name.c_str(), e.n, e.failed, failure,
                  stat(e.rms_median).c_str(), stat(e.rms_p95).c_str(), stat(e.rms_worst).c_str(),
                  best);
    o += buf;
  }
  return o;
}

int runCampaignLocal(const CampaignPlan& plan, const CampaignOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  CampaignRun run(plan, opt);
  if (run.alreadyPublished()) {
    std::printf("hydroarc campaign '%s': already complete in %s (nothing to resume)\n",
                plan.spec.name.c_str(), opt.out_dir.c_str());
    return 0;
  }
  if (run.journal().dropped() > 0) {
    std::fprintf(stderr,
                 "hydroarc campaign: %zu damaged journal lines dropped (their items run again)\n",
                 run.journal().dropped());
  }
  const std::size_t work = run.pending().size();
  runItems(
      plan, opt.threads, work, [&run] { return run.next(); },
      [&run](std::size_t i, const std::string& row) { run.record(i, row); });
  return finishCampaign(run, plan, opt, t0, describeThreads(opt.threads, work));
}

// Prints why and returns true when no run of the campaign simulated at all.
static bool reportIfEveryRunFailed(const std::vector<RunRow>& rows) {
  if (rows.empty()) return false;
  for (const RunRow& r : rows) {
    if (r.status != RunStatus::kFailed) return false;
  }
  std::fprintf(stderr,
               "hydroarc campaign: every one of the %zu runs failed (no run simulated); the "
               "first's message: %s\n",
               rows.size(), rows.front().message.c_str());
  return true;
}

int finishCampaign(CampaignRun& run, const CampaignPlan& plan, const CampaignOptions& opt,
                   std::chrono::steady_clock::time_point t0, const std::string& workers) {
  if (stopSignal() != 0 && !run.complete()) {
    run.cancelProgress();
    std::fprintf(stderr,
                 "hydroarc campaign: stopped by signal %d: %zu of %zu rows are in the journal %s; "
                 "run the same command with --resume to finish\n",
                 stopSignal(), run.journal().finished(), plan.itemCount(),
                 run.journal().path().c_str());
    return 128 + stopSignal();
  }
  run.publish();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "hydroarc campaign '%s': %ld samples x %zu scenarios x %zu controllers = %zu runs (%zu "
      "now, %zu from the journal), %s, %.1f s; results in %s\n",
      plan.spec.name.c_str(), plan.spec.samples, plan.scenarios.size(), plan.controllers.size(),
      plan.itemCount(), run.pending().size(), run.reused(), workers.c_str(), secs,
      opt.out_dir.c_str());
  std::fputs(campaignReport(plan, run.results()).c_str(), stdout);
  return reportIfEveryRunFailed(run.results()) ? 1 : 0;
}

}  // namespace hydroarc
