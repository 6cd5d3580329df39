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
  ++s_.samples;
  for (int c : {kColThetaRef, kColTheta, kColOmega, kColPLoad, kColU}) {
    if (!std::isfinite(row[static_cast<std::size_t>(c)])) {
      if (s_.non_finite_values == 0) s_.first_non_finite_t_s = row[kColT];
      ++s_.non_finite_values;
    }
  }
  s_.max_abs_u_V = std::max(s_.max_abs_u_V, std::fabs(row[kColU]));
  if (static_cast<unsigned>(row[kColStatus]) & kStatusSaturated) ++saturated_;
  if (row[kColT] >= s_.window_start_s) {
    const double e = row[kColTheta] - row[kColThetaRef];
    sq_ += e * e;
    s_.max_error_rad = std::max(s_.max_error_rad, std::fabs(e));
    ++in_window_;
    if (has_prev_ && prev_t_ >= s_.window_start_s) tv_ += std::fabs(row[kColU] - prev_u_);
  }
  has_prev_ = true;
  prev_t_ = row[kColT];
  prev_u_ = row[kColU];
}

RunSummary SummaryAccumulator::finish() const {
  RunSummary s = s_;
  if (s.samples == 0) return s;
  s.window_end_s = prev_t_;
  if (in_window_ > 0) s.rms_error_rad = std::sqrt(sq_ / static_cast<double>(in_window_));
  const double len = s.window_end_s - s.window_start_s;
  if (len > 0.0) s.u_total_variation_V_per_s = tv_ / len;
  s.saturated_fraction = static_cast<double>(saturated_) / static_cast<double>(s.samples);
  return s;
}

bool diverged(const RunSummary& s) {
  return s.non_finite_values > 0 || !(s.max_error_rad < kDivergedErrorRad) ||
         !std::isfinite(s.rms_error_rad);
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
