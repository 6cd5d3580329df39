// What a campaign needs before it runs: memory for its rows, disk for its
// journal and runs.csv (CampaignFootprint, checkCampaignFits in engine.hpp).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <type_traits>

#include "hydroarc/campaign/aggregate.hpp"
#include "hydroarc/campaign/engine.hpp"

namespace hydroarc {
namespace fs = std::filesystem;

CampaignFootprint campaignFootprint(const CampaignPlan& plan) {
  // The longest plausible row: every metric with 17 digits, each drawn value
  // as long as the longest of its draw's texts, a short message.
  RunRow r;
  r.status = RunStatus::kChattering;
  forEachSummaryField(r.summary, [](const SummaryField&, auto& x) {
    if constexpr (std::is_same_v<std::remove_reference_t<decltype(x)>, long>) {
      x = 1000000000000L;
    } else {
      x = -1.2345678901234567e-100;
    }
  });
  r.message = std::string(64, 'm');
  for (std::size_t d = 0; d < plan.spec.draws.size(); ++d) {
    for (std::size_t k = 0; k < plan.spec.draws[d].keys.size(); ++k) r.drawn.emplace_back(24, 'x');
  }
  CampaignFootprint f;
  f.row_bytes = static_cast<double>(renderRow(plan, r).size() + 1);
  const double n = static_cast<double>(plan.itemCount());
  // Per item while it runs: where its row lies in the journal (offset and
  // length). While it publishes: the outcome the aggregates keep and their two
  // copies of its RMS and max error; for runs.h5 also the parsed row and its
  // columns (its strings as long as the line). The plan is not materialised;
  // runs.csv is streamed from the journal, one row at a time.
  double per_item = 12.0 + static_cast<double>(sizeof(RunOutcome)) + 16.0;
  if (plan.spec.format == OutputFormat::kHdf5) {
    per_item += static_cast<double>(sizeof(RunRow)) +
                static_cast<double>(r.drawn.size()) * (sizeof(std::string) + 32.0) + 64.0 +
                f.row_bytes + 8.0 * static_cast<double>(kSummaryFields.size());
  }
  f.memory_bytes = n * per_item;
  f.disk_bytes = n * (2.0 * f.row_bytes + 17.0);  // the journal (with checksums) and runs.csv
  return f;
}

namespace {

// A line of /proc/meminfo in bytes ("MemTotal:", "MemAvailable:"); -1 if absent.
double memInfoBytes(const std::string& wanted) {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0.0;
  std::string unit;
  while (in >> key >> kb >> unit) {
    if (key == wanted) return kb * 1024.0;
  }
  return -1.0;
}

std::string gigabytes(double b) {
  char s[32];
  std::snprintf(s, sizeof s, "%.3g GB", b / 1e9);
  return s;
}

}  // namespace

void checkCampaignFits(const CampaignPlan& plan, const fs::path& out_dir) {
  const CampaignFootprint f = campaignFootprint(plan);
  const double per_sample =
      static_cast<double>(plan.itemCount()) / static_cast<double>(std::max(1L, plan.spec.samples));
  const auto refuse = [&](const std::string& what, double need, double have, const char* has) {
    const double fits = std::floor(have / (need / static_cast<double>(plan.spec.samples)));
    throw ConfigError("campaign.samples", std::to_string(plan.spec.samples),
                      "a campaign that fits: its " + std::to_string(plan.itemCount()) + " runs (" +
                          formatDouble(per_sample) + " a sample, ~" +
                          formatDouble(std::round(f.row_bytes)) + " B a row) need about " +
                          gigabytes(need) + " of " + what + ", which " + has + " " +
                          gigabytes(have) + "; at most about " + formatDouble(fits) +
                          " samples here, or split it into campaigns with other seeds");
  };
  // Refused beyond the machine's memory (the same verdict on every run
  // there); beyond what is free now, only said.
  const double total = memInfoBytes("MemTotal:");
  if (total > 0.0 && f.memory_bytes > total) {
    refuse("memory", f.memory_bytes, total, "this machine has");
  }
  const double available = memInfoBytes("MemAvailable:");
  if (available > 0.0 && f.memory_bytes > available) {
    std::fprintf(stderr,
                 "hydroarc campaign: warning: its rows need about %s of memory, more than the "
                 "%s available now (the machine has %s)\n",
                 gigabytes(f.memory_bytes).c_str(), gigabytes(available).c_str(),
                 gigabytes(total).c_str());
  }
  if (out_dir.empty()) return;  // rows in memory only (the Python bindings)
  std::error_code ec;
  fs::path p = fs::absolute(out_dir, ec);
  while (!p.empty() && !fs::exists(p, ec) && p != p.root_path()) p = p.parent_path();
  const fs::space_info si = fs::space(p, ec);
  if (!ec && f.disk_bytes > static_cast<double>(si.available)) {
    refuse("disk on '" + p.string() + "'", f.disk_bytes, static_cast<double>(si.available),
           "has free");
  }
}

}  // namespace hydroarc
