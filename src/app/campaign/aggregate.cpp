#include "hydroarc/campaign/aggregate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>

#include "hydroarc/model/random.hpp"

namespace hydroarc {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::uint64_t nameHash(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

/// The error of a row for the statistics: +inf for a diverged run.
double errorOf(const RunOutcome& r, bool rms) {
  if (r.status == RunStatus::kDiverged) return kInf;
  const double v = rms ? r.rms_error_rad : r.max_error_rad;
  return std::isfinite(v) ? v : kInf;
}

std::string num(double v) {
  if (std::isnan(v)) return "";
  return formatDouble(v);
}

std::string sci(double v) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return "inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}

std::string pct(double v) {
  if (std::isnan(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * v);
  return buf;
}

}  // namespace

double quantileType7(const std::vector<double>& x, double p) {
  if (x.empty()) return kNaN;
  const double h = static_cast<double>(x.size() - 1) * p;
  const double fl = std::floor(h);
  const auto j = static_cast<std::size_t>(fl);
  if (j + 1 >= x.size()) return x.back();
  const double g = h - fl;
  const double a = x[j];
  const double b = x[j + 1];
  if (g == 0.0 || a == b) return a;  // also inf == inf
  if (std::isinf(b)) return kInf;
  return a + g * (b - a);
}

std::pair<double, double> bootstrapInterval(const std::vector<double>& values, double p, int B,
                                            std::uint64_t seed) {
  if (values.empty()) return {kNaN, kNaN};
  SplitMix64 g(seed);
  const std::size_t n = values.size();
  std::vector<double> stats;
  stats.reserve(static_cast<std::size_t>(B));
  std::vector<double> re(n);
  for (int b = 0; b < B; ++b) {
    for (std::size_t k = 0; k < n; ++k) {
      // An index in [0, n): 53 random bits scaled (n < 2^53).
      const double u = static_cast<double>(g.next() >> 11) * 0x1.0p-53;
      re[k] = values[static_cast<std::size_t>(u * static_cast<double>(n))];
    }
    std::sort(re.begin(), re.end());
    stats.push_back(quantileType7(re, p));
  }
  std::sort(stats.begin(), stats.end());
  return {quantileType7(stats, 0.025), quantileType7(stats, 0.975)};
}

RunOutcome outcomeOf(const RunRow& r) {
  return RunOutcome{r.summary.rms_error_rad, r.summary.max_error_rad,
                    static_cast<std::uint32_t>(r.scenario),
                    static_cast<std::uint32_t>(r.controller), r.status};
}

std::vector<AggregateEntry> aggregateCampaign(const CampaignPlan& plan,
                                              const std::vector<RunRow>& rows) {
  std::vector<RunOutcome> outcomes;
  outcomes.reserve(rows.size());
  for (const RunRow& r : rows) outcomes.push_back(outcomeOf(r));
  return aggregateCampaign(plan, outcomes);
}

std::vector<AggregateEntry> aggregateCampaign(const CampaignPlan& plan,
                                              const std::vector<RunOutcome>& rows) {
  const std::size_t ns = plan.scenarios.size();
  const std::size_t nc = plan.controllers.size();
  std::vector<AggregateEntry> out(ns * nc);
  std::vector<std::vector<double>> rms(ns * nc), mx(ns * nc);
  std::vector<long> best(ns * nc, 0);
  std::vector<long> best_samples(ns, 0);
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].scenario = k / nc;
    out[k].controller = k % nc;
    rms[k].reserve(static_cast<std::size_t>(plan.spec.samples));  // one an item, no regrowth
    mx[k].reserve(static_cast<std::size_t>(plan.spec.samples));
  }
  for (const RunOutcome& r : rows) {
    AggregateEntry& e = out[r.scenario * nc + r.controller];
    ++e.n;
    switch (r.status) {
      case RunStatus::kFailed:
        ++e.failed;
        continue;
      case RunStatus::kDiverged:
        ++e.diverged;
        break;
      case RunStatus::kUnstable:
        ++e.unstable;
        break;
      case RunStatus::kChattering:
        ++e.chattering;
        break;
      case RunStatus::kSaturated:
        ++e.saturated;
        break;
      case RunStatus::kSafeState:
        ++e.safe_state;
        break;
      case RunStatus::kOk:
        break;
    }
    rms[r.scenario * nc + r.controller].push_back(errorOf(r, true));
    mx[r.scenario * nc + r.controller].push_back(errorOf(r, false));
  }
  // Best per (sample, scenario): the lowest RMS among the deployable
  // controllers whose run was ok or chattering (as compare: stable ones).
  for (long smp = 0; smp < plan.spec.samples; ++smp) {
    for (std::size_t s = 0; s < ns; ++s) {
      double lowest = kInf;
      std::size_t who = nc;
      for (std::size_t c = 0; c < nc; ++c) {
        const std::size_t idx = plan.index(smp, s, c);
        if (idx >= rows.size()) continue;
        const RunOutcome& r = rows[idx];
        if (isUpperBound(plan.controllers[c])) continue;
        if (r.status != RunStatus::kOk && r.status != RunStatus::kChattering) continue;
        if (r.rms_error_rad < lowest) {
          lowest = r.rms_error_rad;
          who = c;
        }
      }
      ++best_samples[s];
      if (who < nc) ++best[s * nc + who];
    }
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    AggregateEntry& e = out[k];
    std::vector<double>& a = rms[k];
    std::vector<double>& b = mx[k];
    const long valid = e.n - e.failed;
    e.failure_rate = valid > 0
                         ? static_cast<double>(e.diverged + e.unstable) / static_cast<double>(valid)
                         : kNaN;
    e.chattering_rate =
        valid > 0 ? static_cast<double>(e.chattering) / static_cast<double>(valid) : kNaN;
    const std::vector<double> unsorted = a;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    e.rms_median = quantileType7(a, 0.5);
    e.rms_p90 = quantileType7(a, 0.9);
    e.rms_p95 = quantileType7(a, 0.95);
    e.rms_p99 = quantileType7(a, 0.99);
    e.rms_worst = a.empty() ? kNaN : a.back();
    e.max_median = quantileType7(b, 0.5);
    e.max_p90 = quantileType7(b, 0.9);
    e.max_p95 = quantileType7(b, 0.95);
    e.max_p99 = quantileType7(b, 0.99);
    e.max_worst = b.empty() ? kNaN : b.back();
    // Seeded by the campaign's seed and the names: adding a controller or a
    // scenario changes no other entry's interval.
    const std::uint64_t seed =
        plan.spec.seed ^ nameHash(plan.scenarios[e.scenario]) ^
        (nameHash(std::string(controllerName(plan.controllers[e.controller]))) * 3);
    std::tie(e.rms_median_lo, e.rms_median_hi) =
        bootstrapInterval(unsorted, 0.5, kBootstrapResamples, seed);
    std::tie(e.rms_p95_lo, e.rms_p95_hi) =
        bootstrapInterval(unsorted, 0.95, kBootstrapResamples, seed + 1);
    e.best = isUpperBound(plan.controllers[e.controller]) || best_samples[e.scenario] == 0
                 ? kNaN
                 : static_cast<double>(best[k]) / static_cast<double>(best_samples[e.scenario]);
  }
  return out;
}

std::string renderAggregateCsv(const CampaignPlan& plan, const std::vector<AggregateEntry>& a) {
  std::string o =
      "scenario,controller,upper_bound,n,failed,diverged,unstable,chattering,failure_rate,"
      "chattering_rate,rms_median,rms_p90,rms_p95,rms_p99,rms_worst,max_median,max_p90,max_p95,"
      "max_p99,max_worst,rms_median_ci_lo,rms_median_ci_hi,rms_p95_ci_lo,rms_p95_ci_hi,best,"
      "saturated,safe_state\n";
  for (const AggregateEntry& e : a) {
    const ControllerType t = plan.controllers[e.controller];
    o += plan.scenarios[e.scenario] + "," + std::string(controllerName(t)) + "," +
         (isUpperBound(t) ? "1" : "0") + "," + std::to_string(e.n) + "," +
         std::to_string(e.failed) + "," + std::to_string(e.diverged) + "," +
         std::to_string(e.unstable) + "," + std::to_string(e.chattering);
    for (double v :
         {e.failure_rate, e.chattering_rate, e.rms_median, e.rms_p90, e.rms_p95, e.rms_p99,
          e.rms_worst, e.max_median, e.max_p90, e.max_p95, e.max_p99, e.max_worst, e.rms_median_lo,
          e.rms_median_hi, e.rms_p95_lo, e.rms_p95_hi, e.best}) {
      o += ',';
      o += num(v);
    }
    o += ',';  // piecewise: GCC 12 warns falsely (-Wrestrict) on "," + std::string
    o += std::to_string(e.saturated);
    o += ',';
    o += std::to_string(e.safe_state);
    o += '\n';
  }
  return o;
}

std::string renderAggregateMarkdown(const CampaignPlan& plan,
                                    const std::vector<AggregateEntry>& a) {
  std::string o = "# Campaign " + plan.spec.name + "\n\n";
  o += std::to_string(plan.spec.samples) + " samples (seed " + std::to_string(plan.spec.seed) +
       ") of " + std::to_string(plan.spec.draws.size()) + " drawn parameters";
  o += plan.spec.draws.empty() ? "" : " (";
  for (std::size_t d = 0; d < plan.spec.draws.size(); ++d) {
    o += (d ? ", " : "") + std::string("`") + plan.spec.draws[d].name + "`";
  }
  o += plan.spec.draws.empty() ? "" : ")";
  o += ". Errors in rad over each run's window; quantiles type 7 (linear interpolation); a "
       "diverged run counts as an infinite error, a failed one (invalid drawn scenario) is left "
       "out. Failure = diverged (non-finite) or unstable (max error >= 0.1 rad). 95 % intervals: "
       "percentile bootstrap, " +
       std::to_string(kBootstrapResamples) +
       " resamples. Best: share of the samples in which the controller had the lowest RMS among "
       "the deployable ones that ran ok or chattering; **nnarc_state is an upper bound** (fed the "
       "true rate) and never counted.\n";
  for (std::size_t s = 0; s < plan.scenarios.size(); ++s) {
    o += "\n## " + plan.scenarios[s] + " (`" + plan.scenario_titles[s] + "`)\n\n";
    o += "| controller | n | failed | failure | chattering | RMS median [95 % CI] | RMS p90 | RMS "
         "p95 [95 % CI] | RMS p99 | RMS worst | max median | max p95 | max worst | best |\n";
    o += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const AggregateEntry& e : a) {
      if (e.scenario != s) continue;
      const ControllerType t = plan.controllers[e.controller];
      o += "| " + std::string(controllerName(t)) + (isUpperBound(t) ? " (upper bound)" : "") +
           (plan.tuned_files[e.scenario * plan.controllers.size() + e.controller].empty()
                ? " (defaults)"
                : "") +
           " | " + std::to_string(e.n) + " | " + std::to_string(e.failed) + " | " +
           pct(e.failure_rate) + " | " + pct(e.chattering_rate) + " | " + sci(e.rms_median) + " [" +
           sci(e.rms_median_lo) + ", " + sci(e.rms_median_hi) + "] | " + sci(e.rms_p90) + " | " +
           sci(e.rms_p95) + " [" + sci(e.rms_p95_lo) + ", " + sci(e.rms_p95_hi) + "] | " +
           sci(e.rms_p99) + " | " + sci(e.rms_worst) + " | " + sci(e.max_median) + " | " +
           sci(e.max_p95) + " | " + sci(e.max_worst) + " | " + pct(e.best) + " |\n";
    }
  }
  return o;
}

}  // namespace hydroarc
