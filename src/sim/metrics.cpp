#include "hydroarc/sim/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "hydroarc/interface/types.hpp"
#include "hydroarc/params/param.hpp"  // formatDouble

namespace hydroarc {

SummaryAccumulator::SummaryAccumulator(double window_start_s) {
  s_.window_start_s = window_start_s;
}

void SummaryAccumulator::add(const Row& row) {
  add(SummarySample{.t = row[kColT],
                    .theta_ref = row[kColThetaRef],
                    .theta = row[kColTheta],
                    .omega = row[kColOmega],
                    .p_load = row[kColPLoad],
                    .u = row[kColU],
                    .status = static_cast<std::uint32_t>(row[kColStatus])});
}

void SummaryAccumulator::add(const SummarySample& x) {
  ++s_.samples;
  for (double v : {x.theta_ref, x.theta, x.omega, x.p_load, x.u}) {
    if (!std::isfinite(v)) {
      if (s_.non_finite_values == 0) s_.first_non_finite_t_s = x.t;
      ++s_.non_finite_values;
    }
  }
  s_.max_abs_u_V = std::max(s_.max_abs_u_V, std::fabs(x.u));
  if (x.status & kStatusSaturated) ++saturated_;
  if (x.t >= s_.window_start_s) {
    const double e = x.theta - x.theta_ref;
    sq_ += e * e;
    s_.max_error_rad = std::max(s_.max_error_rad, std::fabs(e));
    ++in_window_;
    if (has_prev_ && prev_t_ >= s_.window_start_s) tv_ += std::fabs(x.u - prev_u_);
    if (x.status & kStatusSafeState) ++s_.safe_state_samples;
    if (x.status & kFaultBits) ++s_.fault_samples;
    if (x.status & kStatusSaturated) ++saturated_in_window_;
  }
  has_prev_ = true;
  prev_t_ = x.t;
  prev_u_ = x.u;
}

RunSummary SummaryAccumulator::finish() const {
  RunSummary s = s_;
  if (s.samples == 0) return s;
  s.window_end_s = prev_t_;
  if (in_window_ > 0) s.rms_error_rad = std::sqrt(sq_ / static_cast<double>(in_window_));
  const double len = s.window_end_s - s.window_start_s;
  if (len > 0.0) s.u_total_variation_V_per_s = tv_ / len;
  s.saturated_fraction = static_cast<double>(saturated_) / static_cast<double>(s.samples);
  if (in_window_ > 0) {
    s.saturated_window_fraction =
        static_cast<double>(saturated_in_window_) / static_cast<double>(in_window_);
  }
  return s;
}

bool diverged(const RunSummary& s) {
  return s.non_finite_values > 0 || !(s.max_error_rad < kDivergedErrorRad) ||
         !std::isfinite(s.rms_error_rad);
}

std::optional<RunStatus> parseRunStatus(std::string_view s) {
  for (std::size_t i = 0; i < kRunStatusNames.size(); ++i) {
    if (s == kRunStatusNames[i]) return static_cast<RunStatus>(i);
  }
  return std::nullopt;
}

RunStatus classifyRun(const RunSummary& s, double saturation_limit) {
  if (s.non_finite_values > 0 || !std::isfinite(s.rms_error_rad) ||
      !std::isfinite(s.max_error_rad)) {
    return RunStatus::kDiverged;
  }
  if (diverged(s)) return RunStatus::kUnstable;  // finite, max error >= kDivergedErrorRad
  if (s.safe_state_samples > 0) return RunStatus::kSafeState;
  if (s.saturated_window_fraction > saturation_limit) return RunStatus::kSaturated;
  if (!(s.u_total_variation_V_per_s <= kChatteringVPerS)) return RunStatus::kChattering;
  return RunStatus::kOk;
}

std::string divergence(const RunSummary& s) {
  if (s.non_finite_values > 0) {
    return "non-finite values from t = " + formatDouble(s.first_non_finite_t_s) + " s";
  }
  if (!std::isfinite(s.rms_error_rad)) return "non-finite tracking error";
  if (!(s.max_error_rad < kDivergedErrorRad)) {
    return "max error " + formatDouble(s.max_error_rad) +
           " rad >= " + formatDouble(kDivergedErrorRad) + " rad";
  }
  return "";
}

RunSummary summarize(const Recording& rec, double window_start_s) {
  SummaryAccumulator acc(window_start_s);
  for (const auto& row : rec.rows) acc.add(row);
  return acc.finish();
}

}  // namespace hydroarc
