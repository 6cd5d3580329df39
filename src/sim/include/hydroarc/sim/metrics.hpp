#pragma once
// Figures of merit of one run (design notes s. 6).

#include "hydroarc/sim/closed_loop.hpp"

namespace hydroarc {

struct RunSummary {
  double window_start_s = 0.0;  ///< steady-state window [window_start_s, window_end_s]
  double window_end_s = 0.0;
  double rms_error_rad = 0.0;  ///< RMS of theta - theta_ref over the window
  double max_error_rad = 0.0;  ///< max |theta - theta_ref| over the window
  double max_abs_u_V = 0.0;    ///< over the whole run
  /// sum |u_k - u_{k-1}| over the window divided by its length (chattering) [V/s]
  double u_total_variation_V_per_s = 0.0;
  double saturated_fraction = 0.0;  ///< samples with a clipped command, whole run
  long samples = 0;
  long non_finite_values = 0;  ///< non-finite entries in the plant/command columns
};

RunSummary summarize(const Recording& rec, double window_start_s);

}  // namespace hydroarc
