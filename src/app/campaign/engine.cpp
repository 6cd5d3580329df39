#include "hydroarc/campaign/engine.hpp"

#include <fcntl.h>
#include <unistd.h>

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

#include "hydroarc/campaign/aggregate.hpp"
#include "hydroarc/eval/parallel.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/io/os_io.hpp"
#include "hydroarc/io/output.hpp"
#include "hydroarc/sim/controller_factory.hpp"

namespace hydroarc {
namespace fs = std::filesystem;
using io_detail::throwOs;

// --------------------------------------------------------------------------- in memory

namespace {

/// The rows in memory, each in its slot (one writer per slot).
class RowsSink final : public StudySink {
 public:
  explicit RowsSink(const CampaignPlan& plan)
      : plan_(plan), cursor_(plan.itemCount()), rows_(plan.itemCount()) {}
  std::optional<std::size_t> next() override { return cursor_.next(); }
  void done(std::size_t index, StudyResult&& result) override {
    rows_[index] = renderRow(plan_, campaignRow(plan_, index, std::move(result)));
  }
  std::vector<std::string>& rows() { return rows_; }

 private:
  const CampaignPlan& plan_;
  ItemCursor cursor_;
  std::vector<std::string> rows_;
};

}  // namespace

std::vector<std::string> campaignRows(const CampaignPlan& plan, unsigned threads,
                                      const StopToken& stop) {
  RowsSink sink(plan);
  runStudy(plan, sink, stop, threads, plan.itemCount());
  stop.throwIfRequested();  // stopped: no part of a campaign
  return std::move(sink.rows());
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
    std::error_code ec;
    if (!fs::exists(Journal::pathFor(final_dir), ec) && !held.empty()) {
      already_published_ = true;
      return;
    }
  }
  journal_ = std::make_unique<Journal>(dir_->finalDir(), plan, opt.resume, opt.program);
  pending_count_ = plan.itemCount() - journal_->finished();
  if (!opt.quiet && pending_count_ > 0) {
    progress_ = std::make_unique<Progress>("hydroarc campaign", static_cast<long>(pending_count_));
  }
}

CampaignRun::~CampaignRun() = default;

std::string CampaignRun::startNotice() const {
  if (!journal_ || journal_->dropped() == 0) return "";
  return "hydroarc campaign: " + std::to_string(journal_->dropped()) +
         " damaged journal lines dropped (their items run again)\n";
}

void CampaignRun::record(std::size_t index, const std::string& row) {
  journal_->append(index, row);
  if (progress_) progress_->advance();
}

void CampaignRun::done(std::size_t index, StudyResult&& result) {
  record(index, renderRow(plan_, campaignRow(plan_, index, std::move(result))));
}

std::optional<std::size_t> CampaignRun::next() {
  std::lock_guard<std::mutex> lock(mu_);
  if (stopSignal() != 0) return std::nullopt;
  // Items in order, those already in the journal (a resumed campaign) skipped.
  while (cursor_ < plan_.itemCount() && journal_->has(cursor_)) ++cursor_;
  if (cursor_ >= plan_.itemCount()) return std::nullopt;
  return cursor_++;
}

std::vector<std::size_t> CampaignRun::nextChunk(std::size_t n) {
  std::vector<std::size_t> out;
  while (out.size() < n) {
    const std::optional<std::size_t> i = next();
    if (!i) break;
    out.push_back(*i);
  }
  return out;
}

void CampaignRun::noteStop(int signo) {
  int none = 0;
  remote_stop_.compare_exchange_strong(none, signo);
}

int CampaignRun::stopSignal() const {
  return stopToken().signal();
}

bool CampaignRun::complete() const {
  return journal_->finished() == plan_.itemCount();
}

void CampaignRun::cancelProgress() {
  if (progress_) progress_->cancel();
}

void CampaignRun::publish() {
  if (progress_) progress_->finish();
  const std::size_t n = plan_.itemCount();
  if (journal_->finished() != n) throw std::logic_error("campaign: publishing with items missing");
  // One row at a time from the journal: runs.csv streamed to its file, the
  // outcome each row gives the aggregates kept (32 bytes an item).
  const bool hdf5 = plan_.spec.format == OutputFormat::kHdf5;
  std::vector<RunOutcome> outcomes;
  outcomes.reserve(n);
  std::vector<RunRow> table_rows;  // runs.h5 only: its columns are built in memory
  if (hdf5) table_rows.reserve(n);
  // runs.csv through one descriptor, in blocks of 1 MiB (the time series' way):
  // a write error names the file and the system's reason.
  const fs::path runs_path = dir_->tempDir() / "runs.csv";
  int runs_fd = -1;
  std::string block;
  const auto flush = [&] {
    io_detail::writeAll(runs_fd, block.data(), block.size(), runs_path);
    block.clear();
  };
  if (!hdf5) {
    runs_fd = ::open(runs_path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (runs_fd < 0) throwOs("cannot create", runs_path, errno);
    block = runsCsvHeader(plan_) + "\n";
  }
  struct Closer {
    int& fd;
    ~Closer() {
      if (fd >= 0) ::close(fd);
    }
  } closer{runs_fd};
  long counts[kRunStatusNames.size()] = {};
  failed_count_ = 0;
  first_failure_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const std::string line = journal_->row(i);
    RunRow r = parseRow(plan_, line);
    outcomes.push_back(outcomeOf(r));
    ++counts[static_cast<int>(r.status)];
    if (r.status == RunStatus::kFailed && failed_count_++ == 0) first_failure_ = r.message;
    if (!hdf5) {
      block += line;
      block += '\n';
      if (block.size() >= (std::size_t{1} << 20)) flush();
    }
    if (hdf5) table_rows.push_back(std::move(r));
  }
  if (!hdf5) {
    flush();
    const int fd = runs_fd;
    runs_fd = -1;
    if (::close(fd) != 0) throwOs("cannot write", runs_path, errno);
  }
  aggregate_ = aggregateCampaign(plan_, outcomes);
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
  if (hdf5) {
    dir_->writeFile(
        "runs.h5", renderHdf5Table(runsTable(plan_, table_rows), {{"columns", runsCsvHeader(plan_)},
                                                                  {"spec_toml", plan_.spec_toml},
                                                                  {"summary_json", json}}));
  }
  dir_->writeFile("aggregate.csv", renderAggregateCsv(plan_, aggregate_));
  dir_->writeFile("aggregate.md", renderAggregateMarkdown(plan_, aggregate_));
  dir_->writeFile("spec.toml", plan_.spec_toml);
  dir_->writeFile("summary.json", json);
  dir_->publish();
  journal_->remove();
}

std::string campaignReport(const CampaignPlan& plan, const std::vector<AggregateEntry>& agg) {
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
  unsigned ran = 0;
  if (!run.alreadyPublished()) {
    std::fputs(run.startNotice().c_str(), stderr);
    ran = runStudy(plan, run, opt.stop, opt.threads, run.pendingCount());
  }
  return finishCampaign(run, plan, opt, t0, describeThreads(opt.threads, run.pendingCount(), ran));
}

CampaignEnd endCampaign(CampaignRun& run, const CampaignPlan& plan, const CampaignOptions& opt,
                        std::chrono::steady_clock::time_point t0, const std::string& workers) {
  CampaignEnd end;
  if (run.alreadyPublished()) {
    end.out = "hydroarc campaign '" + plan.spec.name + "': already complete in " + opt.out_dir +
              " (nothing to resume)\n";
    end.published = true;
    return end;
  }
  if (!run.complete()) {
    // Stopped by a signal here or on another rank: the finished rows stay in
    // the journal, nothing is published.
    const int signo = run.stopSignal();
    run.cancelProgress();
    const std::string why = signo == 0 ? "ended with items left"
                            : opt.stop.signal() != 0
                                ? "stopped by signal " + std::to_string(signo)
                                : "stopped by signal " + std::to_string(signo) + " on another rank";
    end.err = "hydroarc campaign: " + why + ": " + std::to_string(run.journal().finished()) +
              " of " + std::to_string(plan.itemCount()) + " rows are in the journal " +
              run.journal().path().string() + "; " + opt.resume_hint + "\n";
    end.code = signo != 0 ? 128 + signo : 1;
    return end;
  }
  run.publish();
  end.published = true;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f s", secs);
  end.out = "hydroarc campaign '" + plan.spec.name + "': " + std::to_string(plan.spec.samples) +
            " samples x " + std::to_string(plan.scenarios.size()) + " scenarios x " +
            std::to_string(plan.controllers.size()) +
            " controllers = " + std::to_string(plan.itemCount()) + " runs (" +
            std::to_string(run.pendingCount()) + " now, " + std::to_string(run.reused()) +
            " from the journal), " + workers + ", " + buf + "; results in " + opt.out_dir + "\n" +
            campaignReport(plan, run.aggregate());
  if (plan.itemCount() > 0 && run.failedCount() == plan.itemCount()) {
    end.err = "hydroarc campaign: every one of the " + std::to_string(plan.itemCount()) +
              " runs failed (no run simulated); the first's message: " + run.firstFailure() + "\n";
    end.code = 1;
  }
  return end;
}

int finishCampaign(CampaignRun& run, const CampaignPlan& plan, const CampaignOptions& opt,
                   std::chrono::steady_clock::time_point t0, const std::string& workers) {
  const CampaignEnd end = endCampaign(run, plan, opt, t0, workers);
  std::fputs(end.out.c_str(), stdout);
  std::fputs(end.err.c_str(), stderr);
  return end.code;
}

}  // namespace hydroarc
