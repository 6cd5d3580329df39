#pragma once
// mxArray <-> hydroarc types for the MEX gateway (mex.h's documented C API
// only, so the same code builds with MATLAB's mex and Octave's mkoctfile
// --mex). Every reader checks class, size and fields and throws ArgError
// naming the argument; nothing here calls mexErrMsgIdAndTxt (the gateway
// raises once every C++ object of the call is gone).

#include <mex.h>

#include <stdexcept>
#include <string>

#include "hydroarc/interface/types.hpp"
#include "hydroarc/sim/closed_loop.hpp"
#include "hydroarc/sim/metrics.hpp"
#include "hydroarc/sim/scenario.hpp"
#include "mex_registry.hpp"

namespace hydroarc::mex {

/// A wrong argument count, class, size or field (identifier hydroarc:args).
class ArgError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// "a 1x3 double", "a 2x2 cell", "a 1x1 struct": for messages.
std::string describe(const mxArray* a);

std::string stringArg(const mxArray* a, const std::string& what);
/// A real, finite or not, numeric scalar.
double scalarArg(const mxArray* a, const std::string& what);
/// A 1x2 uint64; anything else is a HandleError naming what it got.
Handle handleArg(const mxArray* a, const std::string& what);
mxArray* handleArray(const Handle& h);

/// The scenario of (SOURCE [, OVERRIDES]) as `hydroarc run SOURCE --set ...`
/// resolves it: SOURCE is '' (the built-in paper scenario) or a TOML file's
/// path; OVERRIDES (or SOURCE itself, on the defaults) is a 1x1 struct (field
/// names with '__' for '.', or nested structs) or a cell {key, value; ...}
/// (also a 1x2N cell of name/value pairs). Each value becomes the TOML text of
/// a --set (logical: true/false; integral double or integer class: an
/// integer; other double: a float; char: a TOML string) and goes through the
/// config layer's --set parser, in order; then the scenario is validated.
/// Throws the library's ConfigError for a bad key or value.
Scenario scenarioArgs(const mxArray* const* args, int n, const std::string& what);

/// A measurement: a 1x1 struct with fields t_s, theta_rad, p_load_Pa and
/// optionally p_supply_Pa, p_A_Pa, p_B_Pa (absent: NaN, not measured), or a
/// real double vector of 3 to 6 elements in that order.
Measurement measurementArg(const mxArray* a, const std::string& what);
/// A reference: a 1x1 struct {theta_rad, dtheta_rad_s, ddtheta_rad_s2, d3theta_rad_s3} or a 1x4
/// vector.
ReferenceSample referenceArg(const mxArray* a, const std::string& what);

/// 'struct' (default) or 'vector': the form of measure/reference/state outputs.
bool vectorForm(const mxArray* const* args, int n, int at, const std::string& what);

mxArray* measurementOut(const Measurement& m, bool vector);
mxArray* referenceOut(const ReferenceSample& r, bool vector);
/// The true state for logging: theta_rad, omega_rad_s, p_load_Pa.
mxArray* stateOut(const PlantState& x, bool vector);
mxArray* estimatesOut(const ControllerEstimates& e);

/// hydroarc.run()'s summary dict as a struct: status, diverged (only when the
/// run diverged), the results schema's summary.json fields in its order (NaN
/// where summary.json has null), window_s = [start, end] and, when wall_s is
/// given, wall_time_s. A field added to HYDROARC_RUN_SUMMARY appears here.
mxArray* summaryOut(const RunSummary& s, double saturation_limit, const double* wall_s);
/// The time series as a struct of Nx1 columns named as timeseries.csv's.
mxArray* columnsOut(const Recording& rec);
/// Every key of the schema as a 1xN struct array (key, type, default,
/// allowed, unit, source, doc).
mxArray* keysOut();

/// The summary of recorded columns (a struct with at least t, theta_ref,
/// theta, omega, p_load, u and status, of equal lengths, as `run` returns
/// or a loop records them), by the library's SummaryAccumulator.
RunSummary summaryOfColumns(const mxArray* cols, double window_start_s, const std::string& what);

}  // namespace hydroarc::mex
