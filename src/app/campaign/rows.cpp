// runs.csv's rows: one campaign item run (runItem) and its row rendered and
// parsed for the journal and the tables (the results schema's columns, in its
// order), split from engine.cpp (the journal, threads and coordinator).
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hydroarc/campaign/engine.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/controller_factory.hpp"

namespace hydroarc {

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

}  // namespace

RunRow campaignRow(const CampaignPlan& plan, std::size_t index, StudyResult&& result) {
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
  } catch (const std::exception&) {
    // Not drawn (the run failed for it, and says why): empty drawn columns.
  }
  r.drawn.resize(plan.spec.draws.size());
  r.status = result.status;
  r.summary = result.summary;
  r.message = std::move(result.message);
  return r;
}

RunRow runItem(const CampaignPlan& plan, std::size_t index, const StopToken& stop) {
  return campaignRow(plan, index, runStudyItem(plan, index, stop));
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

}  // namespace hydroarc
