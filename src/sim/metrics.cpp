#include "hydroarc/sim/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "hydroarc/interface/types.hpp"

namespace hydroarc {

RunSummary summarize(const Recording& rec, double window_start_s) {
  RunSummary s;
  s.samples = static_cast<long>(rec.rows.size());
  s.window_start_s = window_start_s;
  if (rec.rows.empty()) return s;
  s.window_end_s = rec.rows.back()[kColT];
  double sq = 0.0;
  long in_window = 0;
  long saturated = 0;
  double tv = 0.0;
  const std::array<double, kColumnCount>* prev = nullptr;
  for (const auto& row : rec.rows) {
    for (int c : {kColTheta, kColOmega, kColPLoad, kColU}) {
      if (!std::isfinite(row[static_cast<std::size_t>(c)])) ++s.non_finite_values;
    }
    s.max_abs_u_V = std::max(s.max_abs_u_V, std::fabs(row[kColU]));
    if (static_cast<unsigned>(row[kColStatus]) & kStatusSaturated) ++saturated;
    if (row[kColT] >= window_start_s) {
      const double e = row[kColTheta] - row[kColThetaRef];
      sq += e * e;
      s.max_error_rad = std::max(s.max_error_rad, std::fabs(e));
      ++in_window;
      if (prev != nullptr && (*prev)[kColT] >= window_start_s)
        tv += std::fabs(row[kColU] - (*prev)[kColU]);
    }
    prev = &row;
  }
  if (in_window > 0) s.rms_error_rad = std::sqrt(sq / static_cast<double>(in_window));
  const double len = s.window_end_s - window_start_s;
  if (len > 0.0) s.u_total_variation_V_per_s = tv / len;
  s.saturated_fraction = static_cast<double>(saturated) / static_cast<double>(rec.rows.size());
  return s;
}

}  // namespace hydroarc
