#pragma once
// The campaign engine (docs/campaigns.md): work items (sample, scenario,
// controller) run on threads that take the next item from the coordinator's
// cursor (runs differ in length; the plan is computed from the item index,
// never materialised); each finished item is one small row, appended to a
// journal as it finishes (one pwrite per row, each row one complete line with
// its checksum); nothing is kept per step. `--resume` reads the journal and
// runs only the items missing. At the end runs.csv (sorted by item), the
// aggregates, the resolved spec and summary.json are published as one
// directory (RunDirectory: the lock, a temporary sibling, one rename).

#include <atomic>
#include <chrono>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hydroarc/campaign/draw.hpp"
#include "hydroarc/eval/study.hpp"
#include "hydroarc/io/progress.hpp"
#include "hydroarc/io/run_directory.hpp"
#include "hydroarc/io/timeseries_writer.hpp"
#include "hydroarc/sim/metrics.hpp"

namespace hydroarc {

// A row's status is RunStatus (sim/run_summary.hpp): failed when the drawn
// scenario was invalid or the run threw (the message says why).

/// One result row: the item, the drawn values (as text), every metric.
struct RunRow {
  long sample = 0;
  std::size_t scenario = 0;
  std::size_t controller = 0;
  std::vector<std::string> drawn;
  RunStatus status = RunStatus::kFailed;
  RunSummary summary{};
  std::string message;
};

/// The row of item `index` from its study result: the drawn values as text
/// (none when the sample could not be drawn) beside its status and metrics.
RunRow campaignRow(const CampaignPlan& plan, std::size_t index, StudyResult&& result);
/// Runs item `index` of the plan: campaignRow of runStudyItem. Never throws
/// for a bad sample (an invalid drawn scenario or a run that throws is a
/// failed row); a requested `stop` throws Interrupted (no row).
RunRow runItem(const CampaignPlan& plan, std::size_t index, const StopToken& stop = {});

/// runs.csv: the header line, and a row as one line (no newline); numbers in
/// shortest round-trip form, so parseRow gives back the same bits.
std::string runsCsvHeader(const CampaignPlan& plan);
std::string renderRow(const CampaignPlan& plan, const RunRow& row);
/// The rows as runs.h5's columns (the names and order of runs.csv): sample
/// int64; scenario, controller, status, message strings; a drawn column
/// float64 when the draw's values are numbers, else strings; every metric
/// float64 (NaN in a failed row; the counts exact). The same values as runs.csv.
std::vector<TableColumn> runsTable(const CampaignPlan& plan, const std::vector<RunRow>& rows);
/// Throws std::runtime_error for a line that is not a row of this plan.
RunRow parseRow(const CampaignPlan& plan, std::string_view line);

/// Names a campaign directory may hold (its files, and the figures and
/// report a later `hydroarc plot` may add: *.png, *.svg, report.html).
bool isCampaignDirectoryFile(const std::string& name);

/// The journal beside the campaign directory, `.NAME.journal.csv` (it must
/// outlive the temporary directory). Its first line states the plan's hash,
/// its item count and the program; each row line ends with ",<checksum>"
/// (FNV-1a of the row). A torn last line (no newline) and lines whose checksum
/// does not match are dropped (their items run again); the file is cut back to
/// its last whole line before anything is appended.
class Journal {
 public:
  /// Opens or creates the journal of `plan` for the directory `final_dir`.
  /// Without resume, an existing journal is refused (ConfigError: say
  /// --resume, or remove it); with resume, one for another plan hash or another
  /// program is refused.
  Journal(const std::filesystem::path& final_dir, const CampaignPlan& plan, bool resume,
          const std::string& program);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// The journal of the campaign directory `final_dir`: .NAME.journal.csv beside it.
  static std::filesystem::path pathFor(const std::filesystem::path& final_dir);
  /// Whether item `index` has its row in the journal. Read without the lock:
  /// the coordinator asks only of items it has not handed out yet (at or past
  /// its cursor), which no thread appends.
  bool has(std::size_t index) const { return lengths_[index] != 0; }
  /// The row line of item `index` (without its checksum), read back from the
  /// file: the journal keeps where each row is (12 bytes an item), not the row.
  /// "" for an item not finished.
  std::string row(std::size_t index) const;
  std::size_t finished() const { return finished_; }
  std::size_t dropped() const { return dropped_; }
  /// Appends the row of `index` (one write, thread-safe); a row already in the
  /// journal is not written again.
  void append(std::size_t index, const std::string& row);
  /// Removes the journal file (after the directory was published).
  void remove();

 private:
  void writeAt(const std::string& text);  ///< at the end of the file (under mu_)
  std::filesystem::path path_;
  int fd_ = -1;
  std::uint64_t end_ = 0;               ///< the file's length
  std::vector<std::uint64_t> offsets_;  ///< where item i's row starts
  std::vector<std::uint32_t> lengths_;  ///< its length (0: not finished)
  std::size_t finished_ = 0;
  std::size_t dropped_ = 0;
  std::unique_ptr<std::mutex> mu_;
};

/// Every row of the plan in memory, as runs.csv's lines in item order (the
/// Python bindings without a directory): runStudy with a memory sink on
/// `threads` threads. Stopped: throws Interrupted (no part of a campaign).
std::vector<std::string> campaignRows(const CampaignPlan& plan, unsigned threads,
                                      const StopToken& stop);

/// What a campaign of `plan` needs: memory while it runs and publishes (per
/// item: where its row lies in the journal and the outcome the aggregates
/// need; for runs.h5 also every row's columns, assembled in memory), and disk
/// for the journal and runs.csv, from the length of a row of this plan with
/// every metric at full precision. The plan itself is never materialised.
struct CampaignFootprint {
  double row_bytes = 0.0;     ///< one runs.csv line
  double memory_bytes = 0.0;  ///< all items
  double disk_bytes = 0.0;    ///< all items
};
CampaignFootprint campaignFootprint(const CampaignPlan& plan);

/// Refuses (ConfigError, key campaign.samples, exit 2) a campaign that would
/// not fit in the machine's memory (MemTotal) or on the disk of `out_dir`,
/// with the estimates and the largest sample count that fits, before anything
/// runs; beyond the memory available now it only warns on stderr.
/// An empty out_dir: memory only.
void checkCampaignFits(const CampaignPlan& plan, const std::filesystem::path& out_dir);

struct CampaignOptions {
  std::string out_dir;
  unsigned threads = 0;  ///< 0 = all cores
  bool resume = false;
  bool quiet = false;
  std::string program;  ///< "hydroarc 0.1.0 (commit ...)", checked on resume
  /// What stops the campaign: the CLI's signal handlers, or the flag the
  /// Python bindings' signal check sets. No item is taken once it is
  /// requested, and the runs in flight stop within kStopCheckSamples samples.
  StopToken stop = signalStopToken();
  /// How the end of a stopped campaign says to finish it (the CLI's words;
  /// the Python bindings name their own call).
  std::string resume_hint = "run the same command with --resume to finish";
};

struct AggregateEntry;  // aggregate.hpp

/// The coordinator: locks and opens the directory and its journal, hands out
/// the items left (in item order, computed on the fly: the plan is never
/// materialised), records finished rows, and at the end publishes the results.
class CampaignRun final : public StudySink {
 public:
  CampaignRun(const CampaignPlan& plan, const CampaignOptions& opt);
  ~CampaignRun();
  CampaignRun(const CampaignRun&) = delete;
  CampaignRun& operator=(const CampaignRun&) = delete;

  /// --resume of a campaign already published (no journal, DIR/summary.json
  /// with this plan's hash): nothing to run, nothing to write.
  bool alreadyPublished() const { return already_published_; }
  /// Items that were not in the journal at the start.
  std::size_t pendingCount() const { return pending_count_; }
  std::size_t reused() const { return plan_.itemCount() - pending_count_; }
  /// What a resumed journal says before the runs ("" if nothing): damaged
  /// lines dropped, their items run again (for stderr).
  std::string startNotice() const;
  /// Records one finished row (thread-safe): journal and progress.
  void record(std::size_t index, const std::string& row);
  /// The journal sink of runStudy: the next pending item (thread-safe);
  /// nullopt when none is left or a stop was requested (here or on another
  /// rank: noteStop).
  std::optional<std::size_t> next() override;
  /// A finished item: its row (campaignRow) recorded.
  void done(std::size_t index, StudyResult&& result) override;
  /// Up to n next pending items (for a remote rank).
  std::vector<std::size_t> nextChunk(std::size_t n);
  /// Another rank was stopped by signal `signo`: no more items are handed out.
  void noteStop(int signo);
  /// The signal that stopped this campaign, here or on another rank (0: none).
  int stopSignal() const;
  /// The token the runs of this process take: options.stop, or a stop noted
  /// from another rank (so that runs in flight here stop too).
  StopToken stopToken() const { return opt_.stop.orWhen(&remote_stop_); }
  /// Whether every item has its row.
  bool complete() const;
  /// Ends the progress display without its final line (the run was stopped).
  void cancelProgress();
  /// Writes runs.csv (or runs.h5), aggregate.csv, aggregate.md, spec.toml and
  /// summary.json into the temporary directory, publishes it and removes the
  /// journal. The rows are read back from the journal one at a time, in item
  /// order (runs.csv is streamed; runs.h5's columns are assembled in memory).
  void publish();
  /// The journal (none when alreadyPublished(): std::logic_error).
  const Journal& journal() const {
    if (!journal_) throw std::logic_error("campaign: no journal (already published)");
    return *journal_;
  }
  /// The aggregates of the published campaign (after publish).
  const std::vector<AggregateEntry>& aggregate() const { return aggregate_; }
  /// How many rows of the published campaign failed; the first failed row's
  /// message ("" if none failed).
  std::size_t failedCount() const { return failed_count_; }
  const std::string& firstFailure() const { return first_failure_; }

 private:
  const CampaignPlan& plan_;
  CampaignOptions opt_;
  std::unique_ptr<RunDirectory> dir_;
  std::unique_ptr<Journal> journal_;
  std::size_t pending_count_ = 0;
  std::size_t cursor_ = 0;  ///< the next item index to consider
  std::mutex mu_;
  std::atomic<int> remote_stop_{0};
  std::unique_ptr<Progress> progress_;
  std::vector<AggregateEntry> aggregate_;
  std::size_t failed_count_ = 0;
  std::string first_failure_;
  bool already_published_ = false;
};

/// The whole campaign on this process's threads (runStudy into the journal).
/// Returns the exit code: 0 done (and published), 128 + signal when stopped
/// (the finished rows are in the journal; --resume completes it).
int runCampaignLocal(const CampaignPlan& plan, const CampaignOptions& opt);

/// The end of a campaign, for the CLI (finishCampaign prints it) and the
/// Python bindings (which print it to sys.stdout and sys.stderr).
struct CampaignEnd {
  /// 0 published (or already published), 1 when every run failed or items
  /// are left without a stop, 128 + signal when stopped.
  int code = 0;
  bool published = false;
  std::string out;  ///< the end-of-run lines (stdout)
  std::string err;  ///< what went wrong (stderr)
};

/// The end of a campaign begun at t0 on `workers` ("2 threads", "2 ranks x 1
/// threads"): already published, nothing to do; stopped (a signal here or on
/// another rank) or incomplete, says how to resume (opt.resume_hint); else
/// publishes the results and gives the end-of-run lines (code 1 and why when
/// every run failed).
CampaignEnd endCampaign(CampaignRun& run, const CampaignPlan& plan, const CampaignOptions& opt,
                        std::chrono::steady_clock::time_point t0, const std::string& workers);
/// endCampaign with its lines printed on stdout and stderr; returns its code.
int finishCampaign(CampaignRun& run, const CampaignPlan& plan, const CampaignOptions& opt,
                   std::chrono::steady_clock::time_point t0, const std::string& workers);

/// The end-of-run lines printed on stdout (the aggregate table in short).
std::string campaignReport(const CampaignPlan& plan, const std::vector<AggregateEntry>& agg);

}  // namespace hydroarc
