// The writers of mex_args.hpp: hydroarc values as mxArrays.
#include <array>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include "hydroarc/io/config.hpp"
#include "mex_args.hpp"

namespace hydroarc::mex {

namespace {

// A 1x1 struct of real scalars, or the same values as a 1xN row.
mxArray* scalars(std::initializer_list<const char*> names, std::initializer_list<double> values,
                 bool vector) {
  if (vector) {
    mxArray* a = mxCreateDoubleMatrix(1, values.size(), mxREAL);
    std::copy(values.begin(), values.end(), mxGetPr(a));
    return a;
  }
  std::vector<const char*> n(names);
  mxArray* s = mxCreateStructMatrix(1, 1, static_cast<int>(n.size()), n.data());
  int i = 0;
  for (double v : values) mxSetFieldByNumber(s, 0, i++, mxCreateDoubleScalar(v));
  return s;
}

}  // namespace

mxArray* measurementOut(const Measurement& m, bool vector) {
  return scalars({"t_s", "theta_rad", "p_load_Pa", "p_supply_Pa", "p_A_Pa", "p_B_Pa"},
                 {m.t_s, m.theta_rad, m.p_load_Pa, m.p_supply_Pa, m.p_A_Pa, m.p_B_Pa}, vector);
}

mxArray* referenceOut(const ReferenceSample& r, bool vector) {
  return scalars({"theta_rad", "dtheta_rad_s", "ddtheta_rad_s2", "d3theta_rad_s3"},
                 {r.theta_rad, r.dtheta_rad_s, r.ddtheta_rad_s2, r.d3theta_rad_s3}, vector);
}

mxArray* stateOut(const PlantState& x, bool vector) {
  return scalars({"theta_rad", "omega_rad_s", "p_load_Pa"},
                 {x.theta_rad, x.omega_rad_s, x.p_load_Pa}, vector);
}

mxArray* estimatesOut(const ControllerEstimates& e) {
  return scalars(
      {"omega_hat_rad_s", "f2_hat_rad_s2", "b2_hat_rad_s2", "f3_hat_per_s", "b3_hat_per_m3"},
      {e.omega_hat, e.f2_hat, e.b2_hat, e.f3_hat, e.b3_hat}, false);
}

mxArray* summaryOut(const RunSummary& s, double saturation_limit, const double* wall_s) {
  // Field names first (a struct's fields are fixed at creation), in
  // summary.json's order, then the values.
  std::vector<std::string> names = {"status"};
  const bool div = diverged(s);
  if (div) names.emplace_back("diverged");
  forEachSummaryField(s, [&](const SummaryField& f, auto) {
    if (f.in(kInSummaryJson)) names.emplace_back(f.name);
  });
  names.emplace_back("window_s");
  if (wall_s != nullptr) names.emplace_back("wall_time_s");
  std::vector<const char*> cnames;
  for (const std::string& n : names) cnames.push_back(n.c_str());
  mxArray* out = mxCreateStructMatrix(1, 1, static_cast<int>(cnames.size()), cnames.data());

  int i = 0;
  const std::string status(runStatusName(classifyRun(s, saturation_limit)));
  mxSetFieldByNumber(out, 0, i++, mxCreateString(status.c_str()));
  if (div) mxSetFieldByNumber(out, 0, i++, mxCreateString(divergence(s).c_str()));
  const bool meaningless = s.non_finite_values > 0;  // summary.json's null
  forEachSummaryField(s, [&](const SummaryField& f, auto v) {
    if (!f.in(kInSummaryJson)) return;
    const double x = meaningless && f.in(kNullWhenNonFinite)
                         ? std::numeric_limits<double>::quiet_NaN()
                         : static_cast<double>(v);  // counts are exact below 2^53
    mxSetFieldByNumber(out, 0, i++, mxCreateDoubleScalar(x));
  });
  mxArray* w = mxCreateDoubleMatrix(1, 2, mxREAL);
  mxGetPr(w)[0] = s.window_start_s;
  mxGetPr(w)[1] = s.window_end_s;
  mxSetFieldByNumber(out, 0, i++, w);
  if (wall_s != nullptr) mxSetFieldByNumber(out, 0, i++, mxCreateDoubleScalar(*wall_s));
  return out;
}

mxArray* columnsOut(const Recording& rec) {
  std::array<const char*, kColumnCount> names{};
  for (std::size_t c = 0; c < names.size(); ++c) names[c] = kColumnNames[c].data();
  mxArray* out = mxCreateStructMatrix(1, 1, kColumnCount, names.data());
  const std::size_t n = rec.rows.size();
  for (int c = 0; c < kColumnCount; ++c) {
    mxArray* col = mxCreateDoubleMatrix(n, 1, mxREAL);
    double* p = mxGetPr(col);
    for (std::size_t k = 0; k < n; ++k) p[k] = rec.rows[k][static_cast<std::size_t>(c)];
    mxSetFieldByNumber(out, 0, c, col);
  }
  return out;
}

mxArray* keysOut() {
  const std::vector<KeyInfo> keys = schema();
  // mex.h takes the names as const char** (not const char* const*).
  std::array<const char*, 7> names = {"key", "type", "default", "allowed", "unit", "source", "doc"};
  mxArray* out = mxCreateStructMatrix(1, keys.size(), static_cast<int>(names.size()), names.data());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const KeyInfo& k = keys[i];
    int f = 0;
    for (const std::string* v :
         {&k.key, &k.type, &k.default_value, &k.allowed, &k.unit, &k.source, &k.doc}) {
      mxSetFieldByNumber(out, i, f++, mxCreateString(v->c_str()));
    }
  }
  return out;
}

}  // namespace hydroarc::mex
