#include "hydroarc/campaign/engine.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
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
#include <type_traits>

#include "hydroarc/campaign/aggregate.hpp"
#include "hydroarc/eval/parallel.hpp"
#include "hydroarc/eval/tuning.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/controller_factory.hpp"

namespace hydroarc {
namespace fs = std::filesystem;

namespace {

/// The metric columns of runs.csv / runs.h5, after status: every field of
/// the results schema (run_summary.hpp), in its order.
constexpr std::size_t kMetricFields = kSummaryFields.size();

/// The metrics of a row, in the schema's order (the counts as doubles: exact).
std::array<double, kMetricFields> metricValues(const RunSummary& s) {
  std::array<double, kMetricFields> v{};
  std::size_t i = 0;
  forEachSummaryField(s, [&](const SummaryField&, auto x) { v[i++] = static_cast<double>(x); });
  return v;
}

/// A CSV field: quoted when it holds a separator, a quote or a line break
/// (line breaks become blanks first: one row is one line).
std::string csvField(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) {
    if (c == '"') o += '"';
    o += c;
  }
  return o + "\"";
}

std::vector<std::string> splitCsv(std::string_view line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cur += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        cur += c;
      }
    } else if (c == '"' && cur.empty()) {
      quoted = true;
    } else if (c == ',') {
      out.push_back(std::move(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (quoted) throw std::runtime_error("an unterminated quoted field");
  out.push_back(std::move(cur));
  return out;
}

double parseNumber(const std::string& s) {
  if (s.empty()) return 0.0;
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    throw std::runtime_error("not a number: '" + s + "'");
  }
  return v;
}

long parseLong(const std::string& s) {
  if (s.empty()) return 0;
  long v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    throw std::runtime_error("not an integer: '" + s + "'");
  }
  return v;
}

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

RunRow runItem(const CampaignPlan& plan, std::size_t index) {
  const CampaignPlan::Item it = plan.item(index);
  RunRow r;
  r.sample = it.sample;
  r.scenario = it.scenario;
  r.controller = it.controller;
  try {
    const std::vector<DrawnValue> values = drawSample(plan, it.sample);
    for (std::size_t d = 0; d < values.size(); ++d) {
      r.drawn.push_back(drawnText(plan.spec.draws[d], values[d]));
    }
    const Scenario sc = sampleScenario(plan, it.sample, it.scenario, it.controller);
    r.summary = simulateSummary(sc);
    r.status = classifyRun(r.summary, sc.simulation.saturation_limit);
    if (r.status == RunStatus::kDiverged || r.status == RunStatus::kUnstable) {
      r.message = divergence(r.summary);
    }
  } catch (const std::exception& e) {
    r.status = RunStatus::kFailed;
    r.summary = RunSummary{};
    r.message = e.what();
    r.drawn.resize(plan.spec.draws.size());
  }
  return r;
}

std::string runsCsvHeader(const CampaignPlan& plan) {
  std::string h = "sample,scenario,controller";
  for (const Draw& d : plan.spec.draws) h += "," + d.name;
  h += ",status";
  for (const SummaryField& f : kSummaryFields) {
    h += ',';  // piecewise: GCC 12 warns falsely (-Wrestrict) on "," + std::string
    h += f.name;
  }
  h += ",message";
  return h;
}

namespace {

/// Whether a draw's values are numbers (a float64 column of runs.h5).
bool numericDraw(const Draw& d) {
  if (d.dist != DrawDist::kChoice) return true;
  for (const ChoiceValue& v : d.values) {
    if (v.kind != ChoiceValue::Kind::kNumber) return false;
  }
  return true;
}

double numberOrNan(const std::string& text) {
  double v = std::nan("");
  if (!text.empty()) std::from_chars(text.data(), text.data() + text.size(), v);
  return v;
}

}  // namespace

std::vector<TableColumn> runsTable(const CampaignPlan& plan, const std::vector<RunRow>& rows) {
  const std::size_t n = rows.size();
  std::vector<std::int64_t> sample(n);
  std::vector<std::string> scenario(n), controller(n), status(n), message(n);
  for (std::size_t i = 0; i < n; ++i) {
    sample[i] = rows[i].sample;
    scenario[i] = plan.scenarios[rows[i].scenario];
    controller[i] = controllerName(plan.controllers[rows[i].controller]);
    status[i] = runStatusName(rows[i].status);
    message[i] = rows[i].message;
  }
  std::vector<TableColumn> t;
  t.push_back({"sample", std::move(sample)});
  t.push_back({"scenario", std::move(scenario)});
  t.push_back({"controller", std::move(controller)});
  for (std::size_t d = 0; d < plan.spec.draws.size(); ++d) {
    const bool numeric = numericDraw(plan.spec.draws[d]);
    std::vector<double> reals(numeric ? n : 0);
    std::vector<std::string> texts(numeric ? 0 : n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::string& v = d < rows[i].drawn.size() ? rows[i].drawn[d] : std::string();
      if (numeric) {
        reals[i] = numberOrNan(v);
      } else {
        texts[i] = v;
      }
    }
    if (numeric) {
      t.push_back({plan.spec.draws[d].name, std::move(reals)});
    } else {
      t.push_back({plan.spec.draws[d].name, std::move(texts)});
    }
  }
  t.push_back({"status", std::move(status)});
  for (std::size_t m = 0; m < kMetricFields; ++m) {
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) {
      v[i] = rows[i].status == RunStatus::kFailed ? std::nan("") : metricValues(rows[i].summary)[m];
    }
    t.push_back({std::string(kSummaryFields[m].name), std::move(v)});
  }
  t.push_back({"message", std::move(message)});
  return t;
}

std::string renderRow(const CampaignPlan& plan, const RunRow& r) {
  std::string o = std::to_string(r.sample) + "," + plan.scenarios[r.scenario] + "," +
                  std::string(controllerName(plan.controllers[r.controller]));
  for (const auto& v : r.drawn) {
    o += ',';
    o += csvField(v);
  }
  o += ",";
  o += runStatusName(r.status);
  const RunSummary& s = r.summary;
  if (r.status == RunStatus::kFailed) {
    o += std::string(kMetricFields, ',');
  } else {
    forEachSummaryField(s, [&o](const SummaryField&, auto v) {
      o += ',';
      o += summaryFieldText(v);
    });
  }
  o += ',';
  o += csvField(r.message);
  return o;
}

RunRow parseRow(const CampaignPlan& plan, std::string_view line) {
  const std::vector<std::string> f = splitCsv(line);
  const std::size_t nd = plan.spec.draws.size();
  const std::size_t fields = 3 + nd + 1 + kMetricFields + 1;  // ..., status, metrics, message
  if (f.size() != fields) {
    throw std::runtime_error("a row of " + std::to_string(f.size()) + " fields, not " +
                             std::to_string(fields));
  }
  RunRow r;
  r.sample = parseLong(f[0]);
  if (r.sample < 0 || r.sample >= plan.spec.samples)
    throw std::runtime_error("sample out of range");
  bool found = false;
  for (std::size_t s = 0; s < plan.scenarios.size() && !found; ++s) {
    if (plan.scenarios[s] == f[1]) {
      r.scenario = s;
      found = true;
    }
  }
  if (!found) throw std::runtime_error("unknown scenario '" + f[1] + "'");
  found = false;
  for (std::size_t c = 0; c < plan.controllers.size() && !found; ++c) {
    if (controllerName(plan.controllers[c]) == f[2]) {
      r.controller = c;
      found = true;
    }
  }
  if (!found) throw std::runtime_error("unknown controller '" + f[2] + "'");
  r.drawn.assign(f.begin() + 3, f.begin() + static_cast<long>(3 + nd));
  std::size_t k = 3 + nd;
  const auto st = parseRunStatus(f[k++]);
  if (!st) throw std::runtime_error("unknown status '" + f[k - 1] + "'");
  r.status = *st;
  RunSummary& s = r.summary;
  if (r.status != RunStatus::kFailed) {
    forEachSummaryField(s, [&](const SummaryField&, auto& v) {
      if constexpr (std::is_same_v<std::remove_reference_t<decltype(v)>, long>) {
        v = parseLong(f[k++]);
      } else {
        v = parseNumber(f[k++]);
      }
    });
  } else {
    k += kMetricFields;
  }
  r.message = f[k];
  return r;
}

bool isCampaignDirectoryFile(const std::string& name) {
  static const char* const kKnown[] = {"runs.csv",  "runs.h5",      "aggregate.csv", "aggregate.md",
                                       "spec.toml", "summary.json", "report.html"};
  const auto ends = [&name](const char* suffix) {
    const std::size_t n = std::strlen(suffix);
    return name.size() > n && name.compare(name.size() - n, n, suffix) == 0;
  };
  if (name[0] != '.' && (ends(".png") || ends(".svg"))) return true;  // figures
  return isOneOf(name, kKnown);
}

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
  const auto worker = [&]() {
    try {
      while (!failed.load() && stopSignal() == 0) {
        const std::optional<std::size_t> i = next();
        if (!i) break;
        done(*i, renderRow(plan, runItem(plan, *i)));
      }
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
