#pragma once
// Figures of merit of one run (design notes s. 6).

#include <cstdint>
#include <limits>
#include <string>

#include "hydroarc/sim/closed_loop.hpp"
#include "hydroarc/sim/run_summary.hpp"  // RunSummary, its fields, RunStatus
#include "hydroarc/sim/stop_token.hpp"

namespace hydroarc {

/// A run has diverged when it produced non-finite values (plant state or
/// command), or when its max tracking error over the window reached this
/// bound [rad] (0.1 rad at the elbow: the arm is no longer following).
inline constexpr double kDivergedErrorRad = 0.1;

/// Whether the run diverged (kDivergedErrorRad), and why: "" when it did
/// not, else e.g. "non-finite values from t = 2.31 s" or "max error 0.42 rad
/// >= 0.1 rad". The RMS and max error of a run with non-finite values are
/// not meaningful and are reported as null.
bool diverged(const RunSummary& s);
std::string divergence(const RunSummary& s);

/// The columns of one sample that the summary reads (kColT, kColThetaRef,
/// kColTheta, kColOmega, kColPLoad, kColU and kColStatus of its row).
struct SummarySample {
  double t = 0.0;
  double theta_ref = 0.0;
  double theta = 0.0;
  double omega = 0.0;
  double p_load = 0.0;
  double u = 0.0;
  std::uint32_t status = 0;
};

/// The summary of a run computed one row at a time, in O(1) memory, for
/// streaming runs of any length: add() every row in order, then finish().
/// summarize(Recording) is this accumulator over the stored rows, so both give
/// the same bits.
class SummaryAccumulator {
 public:
  explicit SummaryAccumulator(double window_start_s);
  void add(const Row& row);
  /// The same for a sample given by the columns it reads (no row built).
  void add(const SummarySample& x);
  RunSummary finish() const;

 private:
  RunSummary s_;
  double sq_ = 0.0;
  double tv_ = 0.0;
  long in_window_ = 0;
  long saturated_ = 0;
  long saturated_in_window_ = 0;
  bool has_prev_ = false;
  double prev_t_ = 0.0;
  double prev_u_ = 0.0;
};

RunSummary summarize(const Recording& rec, double window_start_s);

/// The closed loop of simulate() streamed into a SummaryAccumulator: no row is
/// built or stored and nothing is allocated per sample (the plant simulator
/// is set up once). Gives the bits of summarize(simulate(sc, controller,
/// true_rate), sc.simulation.window_start_s). A requested `stop` ends the run
/// within kStopCheckSamples samples by throwing Interrupted.
RunSummary simulateSummary(const Scenario& sc, Controller& controller,
                           TrueRateInput* true_rate = nullptr, const StopToken& stop = {});

}  // namespace hydroarc
