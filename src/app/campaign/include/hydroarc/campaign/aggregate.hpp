#pragma once
// Statistics of a campaign per (scenario, controller) (docs/campaigns.md):
// quantiles of the RMS and max error over the samples, failure and chattering
// rates, percentile-bootstrap 95 % intervals of the median and p95 of RMS, and
// how often each deployable controller had the lowest RMS.
//
// Quantiles are type 7 (Hyndman and Fan 1996; R's default, numpy's "linear"):
// for sorted x_1..x_n, q(p) = x_j + g (x_{j+1} - x_j) with h = (n - 1) p,
// j = floor(h) + 1, g = h - floor(h). A diverged run (non-finite values) counts
// as an error of +inf (worse than any finite one); a failed item (invalid drawn
// scenario) is left out of the quantiles and counted apart.

#include <cstdint>
#include <string>
#include <vector>

#include "hydroarc/campaign/engine.hpp"

namespace hydroarc {

/// Type-7 quantile of sorted values (ascending; +inf allowed) at p in [0, 1];
/// NaN for no values.
double quantileType7(const std::vector<double>& sorted, double p);

/// Percentile bootstrap: B resamples of size n with replacement (indices from
/// a SplitMix64 seeded by `seed`), the statistic quantileType7(., p) of each;
/// returns the 2.5 % and 97.5 % type-7 quantiles of the B statistics.
std::pair<double, double> bootstrapInterval(const std::vector<double>& values, double p, int B,
                                            std::uint64_t seed);

inline constexpr int kBootstrapResamples = 1000;

struct AggregateEntry {
  std::size_t scenario = 0;
  std::size_t controller = 0;
  long n = 0;       ///< rows (samples)
  long failed = 0;  ///< status failed (left out of the statistics below)
  long diverged = 0, unstable = 0, chattering = 0;
  long saturated = 0, safe_state = 0;  ///< status saturated, safe_state (after best in the CSV)
  double failure_rate = 0.0;           ///< (diverged + unstable) / (n - failed)
  double chattering_rate = 0.0;        ///< chattering / (n - failed)
  double rms_median = 0.0, rms_p90 = 0.0, rms_p95 = 0.0, rms_p99 = 0.0, rms_worst = 0.0;
  double max_median = 0.0, max_p90 = 0.0, max_p95 = 0.0, max_p99 = 0.0, max_worst = 0.0;
  double rms_median_lo = 0.0, rms_median_hi = 0.0;  ///< bootstrap 95 % interval
  double rms_p95_lo = 0.0, rms_p95_hi = 0.0;
  /// Fraction of samples in which this controller had the lowest RMS among the
  /// deployable controllers (isUpperBound excluded) whose run was ok or
  /// chattering; NaN for an upper bound.
  double best = 0.0;
};

/// What the statistics need of a row: 32 bytes an item, so that a campaign's
/// rows need not be held while its aggregates are computed.
struct RunOutcome {
  double rms_error_rad = 0.0;
  double max_error_rad = 0.0;
  std::uint32_t scenario = 0;
  std::uint32_t controller = 0;
  RunStatus status = RunStatus::kFailed;
};
RunOutcome outcomeOf(const RunRow& row);

/// rows: every item's row (or its outcome), in item order. The bootstrap seeds
/// come from campaign.seed and the scenario's and controller's names.
std::vector<AggregateEntry> aggregateCampaign(const CampaignPlan& plan,
                                              const std::vector<RunOutcome>& rows);
std::vector<AggregateEntry> aggregateCampaign(const CampaignPlan& plan,
                                              const std::vector<RunRow>& rows);

std::string renderAggregateCsv(const CampaignPlan& plan, const std::vector<AggregateEntry>& a);
std::string renderAggregateMarkdown(const CampaignPlan& plan, const std::vector<AggregateEntry>& a);

}  // namespace hydroarc
