#pragma once
// One automated tuning procedure, the same for every controller:
//  - the searched gains are each controller's feedback and adaptation gains
//    and its filter time constant (tunedKeys), in log space, boxed to
//    [start / 100, start * 100];
//  - the start is derived from the tuning scenario's declared nominal model
//    and control period (plantStartingGains, eval/starting_gains.hpp), not
//    from the compiled-in defaults; the estimates' start values the declared
//    model fixes (plantPriors) are applied and not searched;
//  - stage 1: the start, then all gains scaled together by s (time
//    constants by 1/s) for s in TuningOptions::scales - a coarse global look
//    that finds a stable region when the start is not stable there;
//  - stage 2: Nelder-Mead (reflection 1, expansion 2, contraction 1/2, shrink
//    1/2) from the best of stage 1, initial simplex steps of a factor 3; when the
//    simplex has collapsed (< 1e-3 in log units) it restarts around the best
//    point, so the whole budget is always spent;
//  - candidates are rounded to 4 significant digits (the value written to the
//    tuned file is the value that was evaluated), repeated candidates are
//    looked up, not re-simulated;
//  - a fixed budget of closed-loop simulations of the tuning scenario;
//  - the cost tuningCost() below.
// Deterministic: no clocks, no randomness; the same inputs give the same gains.

#include <functional>
#include <string>
#include <vector>

#include "hydroarc/control/controller_type.hpp"
#include "hydroarc/eval/starting_gains.hpp"
#include "hydroarc/sim/metrics.hpp"
#include "hydroarc/sim/scenario.hpp"

namespace hydroarc {

/// Cost of an unstable or rejected run [rad]: worse than any run that stays
/// finite and within kDivergedErrorRad (sim/metrics.hpp) (whose cost is at most a few rad even
/// when limit-cycling, so the search still has a slope there).
inline constexpr double kFailedCostRad = 1e3;
/// Weight of the saturated fraction in the cost.
inline constexpr double kSaturationWeight = 10.0;
/// Command total variation above which the cost grows: the chattering
/// threshold of the status vocabulary [V/s].
inline constexpr double kChatterAllowanceVPerS = kChatteringVPerS;

bool isUnstable(const RunSummary& s);

/// J = rms_error_rad * (1 + 10 saturated_fraction)
///       * (1 + max(0, u_total_variation_V_per_s / 20 - 1))  [rad],
/// or kFailedCostRad for an unstable run.
double tuningCost(const RunSummary& s);
/// The command varies more than the chattering allowance (20 V/s).
bool isChattering(const RunSummary& s);

/// The gains the tuner searches for a controller (schema keys, all > 0).
std::vector<std::string> tunedKeys(ControllerType t);
/// Keys that are time constants (observer eps, derivative filter): stage 1
/// divides them by the scale that multiplies the gains.
bool isTimeConstant(const std::string& key);

struct TuningOptions {
  int budget = 200;             ///< closed-loop simulations per controller
  double range_factor = 100.0;  ///< box: [start / f, start * f]
  double initial_step = 3.0;    ///< initial simplex: each gain times this factor
  int significant_digits = 4;   ///< candidates rounded to this many digits
  /// Stage 1: common gain scales tried after the defaults.
  std::vector<double> scales = {0.5, 0.25, 0.125, 0.0625, 0.03125, 2.0, 4.0};
  /// Called after each closed-loop simulation of the budget (also a rejected
  /// candidate, which counts as one); optional, never changes the result. With
  /// several controllers tuned in parallel it is called from several threads.
  std::function<void()> on_simulation;
  /// What the cost is, for the tuned file's header; "" = tuningCost of one run
  /// of the tuning scenario. A robust tune states its statistic here.
  std::string objective;
  /// A requested stop ends the search: the candidate in flight throws
  /// Interrupted within kStopCheckSamples samples and tuneController rethrows
  /// it (never a failed candidate, never a partial result).
  StopToken stop;
};

struct TuningResult {
  ControllerType type = ControllerType::kNnarc;
  std::vector<std::string> keys;
  std::vector<double> start;  ///< plantStartingGains, in the order of keys
  std::vector<double> best;
  /// Fixed from the declared model (plantPriors), written to the tuned file.
  std::vector<std::pair<std::string, double>> priors;
  PlantScales scales{};  ///< what the start was derived from
  double start_cost = 0.0;
  double best_cost = 0.0;
  RunSummary start_summary{};
  RunSummary best_summary{};
  int simulations = 0;  ///< closed-loop runs spent (== budget)
  int restarts = 0;
};

/// v rounded to `digits` significant digits (as printf's %.*e reads back):
/// the tuner's candidates and the tuned file's start.
double roundSignificant(double v, int digits);

/// Evaluates one set of gains on the scenario (controller.type set to t).
RunSummary evaluateGains(const Scenario& base, ControllerType t,
                         const std::vector<std::string>& keys, const std::vector<double>& values,
                         const StopToken& stop = {});

/// The cost of one candidate: J, and the run summary the tuned file reports
/// for it. `keys`/`values` are the priors (plantPriors) followed by the tuned
/// keys' candidate values, to be applied in that order (applyOverride). May
/// throw (the candidate then costs kFailedCostRad).
using CandidateCost = std::function<std::pair<double, RunSummary>(
    const std::vector<std::string>& keys, const std::vector<double>& values)>;

/// Tunes controller t on the tuning scenario, from the start its declared
/// nominal model gives. Throws ConfigError if that start is not finite and > 0.
TuningResult tuneController(const Scenario& tuning, ControllerType t, const TuningOptions& opt);
/// The same procedure, start, priors and budget with another cost (e.g. a
/// campaign statistic); `tuning` gives the declared nominal model the start
/// comes from. The three-argument form is this with the cost of one run of
/// `tuning` (evaluateGains, tuningCost).
TuningResult tuneController(const Scenario& tuning, ControllerType t, const TuningOptions& opt,
                            const CandidateCost& cost);

/// The TOML fragment configs/tuned/<profile>/<name>.toml: controller.type, the
/// priors and the tuned gains, with a header that states the profile, the
/// tuning scenario, the start, the procedure, budget, cost and result.
std::string renderTunedToml(const TuningResult& r, const TuningOptions& opt,
                            const std::string& tuning_source, const std::string& profile);

}  // namespace hydroarc
