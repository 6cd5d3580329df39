#pragma once
// The results schema: every field of a run's summary, declared once
// (X-list: type, name, default, unit, label, outputs, description), and the
// one status vocabulary of a run. runs.csv and runs.h5, summary.json,
// comparison.csv and the Python dicts and lists take their fields, names,
// units and labels from here (docs/results.md); a new metric is its line
// here, its computation and its test (and its row in the Python mirror and
// results.md, which tests hold to this list).

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <string_view>
#include <type_traits>

namespace hydroarc {

/// Which outputs carry a field besides runs.csv/runs.h5 (which carry all),
/// and how.
enum SummaryOutputs : unsigned {
  kInRunsOnly = 0,
  kInComparison = 1u << 0,   ///< comparison.csv
  kInSummaryJson = 1u << 1,  ///< summary.json and hydroarc.run()'s summary dict
  /// Meaningless once the run has non-finite values: null in summary.json,
  /// NaN in the dict (runs.csv keeps the number).
  kNullWhenNonFinite = 1u << 2,
};

// X(type, name, default, unit, label, outputs, description), in the column
// order of runs.csv. summary.json and the dict give the window as one pair
// "window_s": [window_start_s, window_end_s] after the fields they carry.
#define HYDROARC_RUN_SUMMARY(X)                                                                    \
  X(double, rms_error_rad, 0.0, "rad", "RMS tracking error",                                       \
    kInComparison | kInSummaryJson | kNullWhenNonFinite,                                           \
    "RMS of theta - theta_ref over the window")                                                    \
  X(double, max_error_rad, 0.0, "rad", "max tracking error",                                       \
    kInComparison | kInSummaryJson | kNullWhenNonFinite,                                           \
    "max |theta - theta_ref| over the window")                                                     \
  X(double, max_abs_u_V, 0.0, "V", "max |u|", kInComparison | kInSummaryJson,                      \
    "largest |u| over the whole run")                                                              \
  X(double, u_total_variation_V_per_s, 0.0, "V/s", "u total variation",                            \
    kInComparison | kInSummaryJson,                                                                \
    "sum |u_k - u_{k-1}| over the window divided by its length (chattering above 20 V/s)")         \
  X(double, saturated_fraction, 0.0, "", "saturated fraction", kInComparison | kInSummaryJson,     \
    "fraction of the run's samples with a clipped command")                                        \
  X(long, samples, 0, "", "samples", kInSummaryJson, "control samples of the run")                 \
  X(long, non_finite_values, 0, "", "non-finite values", kInComparison | kInSummaryJson,           \
    "non-finite entries in the reference, plant and command columns")                              \
  X(double, first_non_finite_t_s, std::numeric_limits<double>::quiet_NaN(), "s",                   \
    "first non-finite value", kInRunsOnly,                                                         \
    "time of the first sample with a non-finite entry; NaN if none")                               \
  X(double, window_start_s, 0.0, "s", "window start", kInRunsOnly,                                 \
    "start of the steady-state window [window_start_s, window_end_s]")                             \
  X(double, window_end_s, 0.0, "s", "window end", kInRunsOnly,                                     \
    "end of the window: the last sample's time")                                                   \
  X(long, safe_state_samples, 0, "", "safe-state samples", kInComparison | kInSummaryJson,         \
    "samples of the window in which the controller was in its safe state (status value 8: valve "  \
    "centred, no adaptation)")                                                                     \
  X(long, fault_samples, 0, "", "fault samples", kInComparison | kInSummaryJson,                   \
    "samples of the window with a measurement or reference fault (status values 16, 32, 64, 128, " \
    "2048)")                                                                                       \
  X(double, saturated_window_fraction, 0.0, "", "saturated fraction of the window",                \
    kInComparison | kInSummaryJson, "fraction of the window's samples with a clipped command")

#define HYDROARC_SUMMARY_MEMBER(type, name, value, unit, label, outputs, doc) type name = value;
struct RunSummary {
  HYDROARC_RUN_SUMMARY(HYDROARC_SUMMARY_MEMBER)
};
#undef HYDROARC_SUMMARY_MEMBER

/// One field of the schema.
struct SummaryField {
  std::string_view name;
  bool integer;  ///< a count (long), exact in float64
  std::string_view unit;
  std::string_view label;
  unsigned outputs;  ///< SummaryOutputs
  std::string_view description;
  bool in(SummaryOutputs o) const { return (outputs & o) != 0u; }
};

#define HYDROARC_SUMMARY_FIELD(type, name, value, unit, label, outputs, doc) \
  SummaryField{#name, std::is_same_v<type, long>, unit, label, outputs, doc},
inline constexpr std::array kSummaryFields = {HYDROARC_RUN_SUMMARY(HYDROARC_SUMMARY_FIELD)};
#undef HYDROARC_SUMMARY_FIELD

/// Calls f(field, member) for every field of s in schema order (member is a
/// double& or long&, const for a const s).
template <class S, class F>
void forEachSummaryField(S& s, F&& f) {
  std::size_t i = 0;
#define HYDROARC_SUMMARY_VISIT(type, name, value, unit, label, outputs, doc) \
  f(kSummaryFields[i++], s.name);
  HYDROARC_RUN_SUMMARY(HYDROARC_SUMMARY_VISIT)
#undef HYDROARC_SUMMARY_VISIT
}

/// The status of a run, one vocabulary for every output, best first; a run
/// takes the worst that applies:
///   ok: finite, max error < kDivergedErrorRad, the command within the
///       chattering allowance, never in the safe state, saturated over at
///       most the limit of the window (simulation.saturation_limit);
///   chattering: ok but for u_total_variation_V_per_s > kChatteringVPerS;
///   saturated: the command clipped over more than the limit of the window
///       (the valve, not the controller, decided the run);
///   safe_state: the controller was in its safe state on a sample of the
///       window (it tracked nothing there);
///   unstable: finite values, but the max error reached kDivergedErrorRad
///       (the arm no longer follows, e.g. a limit cycle);
///   diverged: non-finite values (the loop blew up);
///   failed: no run (the scenario was invalid or the run threw; campaigns).
enum class RunStatus { kOk, kChattering, kSaturated, kSafeState, kUnstable, kDiverged, kFailed };
inline constexpr std::array<std::string_view, 7> kRunStatusNames = {
    "ok", "chattering", "saturated", "safe_state", "unstable", "diverged", "failed"};
/// Command total variation above which a run chatters [V/s].
inline constexpr double kChatteringVPerS = 20.0;
/// Default of simulation.saturation_limit: the saturated fraction of the
/// window above which a run's status is saturated.
inline constexpr double kDefaultSaturationLimit = 0.1;

constexpr std::string_view runStatusName(RunStatus s) {
  return kRunStatusNames[static_cast<std::size_t>(s)];
}
std::optional<RunStatus> parseRunStatus(std::string_view s);
/// The status of a run that ran (never kFailed), with the scenario's
/// simulation.saturation_limit.
RunStatus classifyRun(const RunSummary& s, double saturation_limit = kDefaultSaturationLimit);

}  // namespace hydroarc
