// The readers of mex_args.hpp: arguments to hydroarc types, checked.
#include "mex_args.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "hydroarc/io/config.hpp"

namespace hydroarc::mex {

namespace {

constexpr double kAbsent = std::numeric_limits<double>::quiet_NaN();

bool isRealNumeric(const mxArray* a) {
  return a != nullptr && mxIsNumeric(a) && !mxIsComplex(a) && !mxIsSparse(a);
}

// The TOML text of one override's value; `key` names it in messages.
std::string tomlLiteral(const std::string& key, const mxArray* v, const std::string& what) {
  if (mxIsChar(v) && (mxGetM(v) == 1 || mxGetNumberOfElements(v) == 0)) {
    std::string q = "\"";
    for (char c : stringArg(v, what + ": key '" + key + "'")) {
      if (c == '"' || c == '\\') q += '\\';
      q += c;
    }
    return q + "\"";
  }
  if (mxGetNumberOfElements(v) == 1 && mxIsLogical(v)) {
    return mxIsLogicalScalarTrue(v) ? "true" : "false";
  }
  if (mxGetNumberOfElements(v) == 1 && isRealNumeric(v)) {
    const void* p = mxGetData(v);
    switch (mxGetClassID(v)) {
      case mxINT8_CLASS:
        return std::to_string(*static_cast<const std::int8_t*>(p));
      case mxUINT8_CLASS:
        return std::to_string(*static_cast<const std::uint8_t*>(p));
      case mxINT16_CLASS:
        return std::to_string(*static_cast<const std::int16_t*>(p));
      case mxUINT16_CLASS:
        return std::to_string(*static_cast<const std::uint16_t*>(p));
      case mxINT32_CLASS:
        return std::to_string(*static_cast<const std::int32_t*>(p));
      case mxUINT32_CLASS:
        return std::to_string(*static_cast<const std::uint32_t*>(p));
      case mxINT64_CLASS:
        return std::to_string(*static_cast<const std::int64_t*>(p));
      case mxUINT64_CLASS:
        return std::to_string(*static_cast<const std::uint64_t*>(p));
      default:
        break;
    }
    // Octave's numbers are doubles: an integral one is written as an integer
    // (an integer key takes only that, a real key reads it exactly); -0 and
    // beyond 2^53 stay floats.
    const double d = mxGetScalar(v);
    if (std::isfinite(d) && d == std::trunc(d) && std::fabs(d) <= 9007199254740992.0 &&
        !(d == 0.0 && std::signbit(d))) {
      return std::to_string(static_cast<long long>(d));
    }
    return formatTomlFloat(d);  // nan and inf too: the key's range refuses them
  }
  throw ArgError(what + ": key '" + key +
                 "': expected a logical, a real scalar or a char row vector, got " + describe(v));
}

// A struct field name's "__" is a key's "." (field names cannot hold dots).
std::string withDots(const std::string& name) {
  std::string out;
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (name[i] == '_' && i + 1 < name.size() && name[i + 1] == '_') {
      out.push_back('.');
      ++i;
    } else {
      out.push_back(name[i]);
    }
  }
  return out;
}

void applyValue(Scenario& sc, const std::string& key, const mxArray* v, const std::string& what);

void applyStruct(Scenario& sc, const mxArray* s, const std::string& prefix,
                 const std::string& what) {
  if (mxGetNumberOfElements(s) != 1) {
    throw ArgError(what + ": expected a 1x1 struct of keys, got " + describe(s));
  }
  const int n = mxGetNumberOfFields(s);
  for (int i = 0; i < n; ++i) {
    const std::string name = withDots(mxGetFieldNameByNumber(s, i));
    applyValue(sc, prefix.empty() ? name : prefix + "." + name, mxGetFieldByNumber(s, 0, i), what);
  }
}

void applyValue(Scenario& sc, const std::string& key, const mxArray* v, const std::string& what) {
  if (v == nullptr) throw ArgError(what + ": key '" + key + "': no value");
  if (mxIsStruct(v)) {
    applyStruct(sc, v, key, what);  // a nested table
    return;
  }
  applyOverride(sc, key + "=" + tomlLiteral(key, v, what));  // the --set parser and its checks
}

void applyCell(Scenario& sc, const mxArray* c, const std::string& what) {
  const std::size_t m = mxGetM(c);
  const std::size_t numel = mxGetNumberOfElements(c);
  if (numel == 0) return;
  const bool rows = mxGetNumberOfDimensions(c) == 2 && mxGetN(c) == 2;  // {key, value; ...}
  const bool pairs = m == 1 && numel % 2 == 0;                          // {key, value, ...}
  if (!rows && !pairs) {
    throw ArgError(what + ": expected an Nx2 cell {key, value; ...} or a 1x2N cell of " +
                   "name/value pairs, got " + describe(c));
  }
  const std::size_t count = numel / 2;
  for (std::size_t i = 0; i < count; ++i) {
    // Column-major: row i of an Nx2 cell is elements i and i + N.
    const mxArray* k = mxGetCell(c, rows ? i : 2 * i);
    const mxArray* v = mxGetCell(c, rows ? i + m : 2 * i + 1);
    const std::string where = what + ", pair " + std::to_string(i + 1);
    if (k == nullptr || !mxIsChar(k)) {
      throw ArgError(where + ": the key must be a char row vector, got " +
                     (k == nullptr ? std::string("[]") : describe(k)));
    }
    applyValue(sc, stringArg(k, where), v, what);
  }
}

void applyOverrides(Scenario& sc, const mxArray* o, const std::string& what) {
  if (mxIsStruct(o)) {
    applyStruct(sc, o, "", what);
  } else if (mxIsCell(o)) {
    applyCell(sc, o, what);
  } else {
    throw ArgError(what + ": expected a struct or a cell of keys, got " + describe(o));
  }
}

// One named field of a 1x1 struct, as a real scalar.
double fieldScalar(const mxArray* s, const char* name, const std::string& what) {
  const mxArray* f = mxGetField(s, 0, name);
  return scalarArg(f, what + "." + name);
}

// Every field of s is one of `names`; `required` of them must be there.
template <std::size_t N>
void checkFields(const mxArray* s, const std::array<const char*, N>& names, std::size_t required,
                 const std::string& what) {
  std::string list;
  for (const char* n : names) list += (list.empty() ? "" : ", ") + std::string(n);
  if (mxGetNumberOfElements(s) != 1) {
    throw ArgError(what + ": expected a 1x1 struct, got " + describe(s));
  }
  for (int i = 0; i < mxGetNumberOfFields(s); ++i) {
    const std::string f = mxGetFieldNameByNumber(s, i);
    bool known = false;
    for (const char* n : names) known = known || f == n;
    if (!known) throw ArgError(what + ": unknown field '" + f + "' (allowed: " + list + ")");
  }
  for (std::size_t i = 0; i < required; ++i) {
    if (mxGetFieldNumber(s, names[i]) < 0) {
      throw ArgError(what + ": no field '" + names[i] + "' (fields: " + list + "; the first " +
                     std::to_string(required) + " required)");
    }
  }
}

// A real double vector with lo..hi elements.
const double* vectorArg(const mxArray* a, std::size_t lo, std::size_t hi, const std::string& what) {
  const std::size_t n = mxGetNumberOfElements(a);
  if (!mxIsDouble(a) || mxIsComplex(a) || mxIsSparse(a) || n < lo || n > hi ||
      (mxGetM(a) != 1 && mxGetN(a) != 1)) {
    throw ArgError(what + ": expected a struct or a real double vector of " + std::to_string(lo) +
                   (lo == hi ? "" : " to " + std::to_string(hi)) + " elements, got " + describe(a));
  }
  return mxGetPr(a);
}

}  // namespace

std::string describe(const mxArray* a) {
  if (a == nullptr) return "nothing";
  std::string dims;
  const mwSize nd = mxGetNumberOfDimensions(a);
  const mwSize* d = mxGetDimensions(a);
  for (mwSize i = 0; i < nd; ++i) {
    if (i > 0) dims.push_back('x');
    dims.append(std::to_string(d[i]));
  }
  return "a " + dims + (mxIsComplex(a) ? " complex " : " ") + mxGetClassName(a);
}

std::string stringArg(const mxArray* a, const std::string& what) {
  if (a == nullptr || !mxIsChar(a) || (mxGetM(a) != 1 && mxGetNumberOfElements(a) != 0)) {
    throw ArgError(what + ": expected a char row vector, got " + describe(a));
  }
  // MATLAB's chars are UTF-16: room for the multi-byte encoding of each.
  std::vector<char> buf(4 * mxGetNumberOfElements(a) + 1);
  if (mxGetString(a, buf.data(), static_cast<mwSize>(buf.size())) != 0) {
    throw ArgError(what + ": cannot be read as text");
  }
  return std::string(buf.data());
}

double scalarArg(const mxArray* a, const std::string& what) {
  if (!isRealNumeric(a) || mxGetNumberOfElements(a) != 1) {
    throw ArgError(what + ": expected a real scalar, got " + describe(a));
  }
  return mxGetScalar(a);
}

Handle handleArg(const mxArray* a, const std::string& what) {
  if (a == nullptr || !mxIsUint64(a) || mxIsComplex(a) || mxGetNumberOfElements(a) != 2) {
    throw HandleError(what +
                      ": expected a handle (the 1x2 uint64 that hydroarc_mex returned), got " +
                      describe(a));
  }
  const auto* w = static_cast<const std::uint64_t*>(mxGetData(a));
  return Handle{w[0], w[1]};
}

mxArray* handleArray(const Handle& h) {
  mxArray* a = mxCreateNumericMatrix(1, 2, mxUINT64_CLASS, mxREAL);
  auto* w = static_cast<std::uint64_t*>(mxGetData(a));
  w[0] = h.nonce;
  w[1] = h.tag;
  return a;
}

Scenario scenarioArgs(const mxArray* const* args, int n, const std::string& what) {
  if (n > 2) {
    throw ArgError(what + ": expected (SOURCE [, OVERRIDES]), got " + std::to_string(n) +
                   " arguments");
  }
  Scenario sc;  // the built-in paper scenario
  int next = 0;
  if (n > 0 && mxIsChar(args[0])) {
    const std::string path = stringArg(args[0], what + ": SOURCE");
    if (!path.empty()) sc = loadScenarioFile(path);
    next = 1;
  } else if (n == 2) {
    throw ArgError(what + ": SOURCE must be '' or a TOML file's path, got " + describe(args[0]));
  }
  for (int i = next; i < n; ++i) applyOverrides(sc, args[i], what + ": OVERRIDES");
  validate(sc);  // the relations between keys, as the CLI checks them
  return sc;
}

Measurement measurementArg(const mxArray* a, const std::string& what) {
  static constexpr std::array<const char*, 6> kFields = {"t_s",         "theta_rad", "p_load_Pa",
                                                         "p_supply_Pa", "p_A_Pa",    "p_B_Pa"};
  Measurement m;
  if (a != nullptr && mxIsStruct(a)) {
    checkFields(a, kFields, 3, what);
    const auto opt = [&](const char* f) {
      return mxGetFieldNumber(a, f) < 0 ? kAbsent : fieldScalar(a, f, what);
    };
    m = Measurement{.t_s = fieldScalar(a, "t_s", what),
                    .theta_rad = fieldScalar(a, "theta_rad", what),
                    .p_load_Pa = fieldScalar(a, "p_load_Pa", what),
                    .p_supply_Pa = opt("p_supply_Pa"),
                    .p_A_Pa = opt("p_A_Pa"),
                    .p_B_Pa = opt("p_B_Pa")};
    return m;
  }
  if (a == nullptr) throw ArgError(what + ": missing");
  const double* v = vectorArg(a, 3, 6, what);
  const std::size_t n = mxGetNumberOfElements(a);
  m = Measurement{.t_s = v[0],
                  .theta_rad = v[1],
                  .p_load_Pa = v[2],
                  .p_supply_Pa = n > 3 ? v[3] : kAbsent,
                  .p_A_Pa = n > 4 ? v[4] : kAbsent,
                  .p_B_Pa = n > 5 ? v[5] : kAbsent};
  return m;
}

ReferenceSample referenceArg(const mxArray* a, const std::string& what) {
  // Each field carries its unit, as in Python and the C++ struct.
  static constexpr std::array<const char*, 4> kFields = {"theta_rad", "dtheta_rad_s",
                                                         "ddtheta_rad_s2", "d3theta_rad_s3"};
  if (a != nullptr && mxIsStruct(a)) {
    checkFields(a, kFields, 4, what);
    return ReferenceSample{.theta_rad = fieldScalar(a, "theta_rad", what),
                           .dtheta_rad_s = fieldScalar(a, "dtheta_rad_s", what),
                           .ddtheta_rad_s2 = fieldScalar(a, "ddtheta_rad_s2", what),
                           .d3theta_rad_s3 = fieldScalar(a, "d3theta_rad_s3", what)};
  }
  if (a == nullptr) throw ArgError(what + ": missing");
  const double* v = vectorArg(a, 4, 4, what);
  return ReferenceSample{
      .theta_rad = v[0], .dtheta_rad_s = v[1], .ddtheta_rad_s2 = v[2], .d3theta_rad_s3 = v[3]};
}

bool vectorForm(const mxArray* const* args, int n, int at, const std::string& what) {
  if (n <= at) return false;
  const std::string form = stringArg(args[at], what + ": FORM");
  if (form == "struct") return false;
  if (form == "vector") return true;
  throw ArgError(what + ": FORM = '" + form + "': allowed 'struct' or 'vector'");
}

RunSummary summaryOfColumns(const mxArray* cols, double window_start_s, const std::string& what) {
  static constexpr std::array<const char*, 7> kNeeded = {"t",      "theta_ref", "theta", "omega",
                                                         "p_load", "u",         "status"};
  if (cols == nullptr || !mxIsStruct(cols) || mxGetNumberOfElements(cols) != 1) {
    throw ArgError(what + ": expected a 1x1 struct of columns (t, theta_ref, theta, omega, " +
                   "p_load, u, status), got " + describe(cols));
  }
  std::array<const double*, kNeeded.size()> p{};
  std::size_t rows = 0;
  for (std::size_t i = 0; i < kNeeded.size(); ++i) {
    const mxArray* c = mxGetField(cols, 0, kNeeded[i]);
    const std::string w = what + "." + kNeeded[i];
    if (c == nullptr) throw ArgError(what + ": no column '" + kNeeded[i] + "'");
    const std::size_t n = mxGetNumberOfElements(c);
    if (!mxIsDouble(c) || mxIsComplex(c) || mxIsSparse(c) || (mxGetM(c) != 1 && mxGetN(c) != 1)) {
      throw ArgError(w + ": expected a real double vector, got " + describe(c));
    }
    if (i > 0 && n != rows) {
      throw ArgError(w + ": " + std::to_string(n) + " rows, but t has " + std::to_string(rows));
    }
    rows = n;
    p[i] = mxGetPr(c);
  }
  SummaryAccumulator acc(window_start_s);
  for (std::size_t k = 0; k < rows; ++k) {
    const double st = p[6][k];
    if (!(st >= 0.0 && st <= 4294967295.0 && st == std::trunc(st))) {
      throw ArgError(what + ".status(" + std::to_string(k + 1) + ") = " + formatDouble(st) +
                     ": allowed status bits, an integer in [0, 2^32)");
    }
    acc.add(SummarySample{.t = p[0][k],
                          .theta_ref = p[1][k],
                          .theta = p[2][k],
                          .omega = p[3][k],
                          .p_load = p[4][k],
                          .u = p[5][k],
                          .status = static_cast<std::uint32_t>(st)});
  }
  return acc.finish();
}

}  // namespace hydroarc::mex
