#include "hydroarc/eval/tuning.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <stdexcept>
#include <tuple>

#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/closed_loop.hpp"
#include "hydroarc/sim/controller_factory.hpp"

namespace hydroarc {

bool isUnstable(const RunSummary& s) {
  return diverged(s);
}

double tuningCost(const RunSummary& s) {
  if (isUnstable(s)) return kFailedCostRad;
  const double chatter = std::max(0.0, s.u_total_variation_V_per_s / kChatterAllowanceVPerS - 1.0);
  const double j =
      s.rms_error_rad * (1.0 + kSaturationWeight * s.saturated_fraction) * (1.0 + chatter);
  return std::isfinite(j) ? j : kFailedCostRad;
}

bool isChattering(const RunSummary& s) {
  return !(s.u_total_variation_V_per_s <= kChatteringVPerS);
}

std::vector<std::string> tunedKeys(ControllerType t) {
  switch (t) {
    case ControllerType::kNnarc:
    case ControllerType::kNnarcState:  // its observer gives dx2_hat
      return {"nnarc.lambda",   "nnarc.k2s1",     "nnarc.k3s1",     "nnarc.f2.gamma",
              "nnarc.b2.gamma", "nnarc.f3.gamma", "nnarc.b3.gamma", "observer.epsilon_s"};
    case ControllerType::kDrc:  // no adaptation
      return {"nnarc.lambda", "nnarc.k2s1", "nnarc.k3s1", "observer.epsilon_s"};
    case ControllerType::kNnarcDc:
      return {"nnarc_dc.lambda",   "nnarc_dc.lambda_i", "nnarc_dc.k2",       "nnarc_dc.k3",
              "nnarc_dc.f2.gamma", "nnarc_dc.b2.gamma", "nnarc_dc.f3.gamma", "nnarc_dc.b3.gamma",
              "nnarc_dc.coupling", "observer.epsilon_s"};
    case ControllerType::kPid:
      return {"pid.kp", "pid.ki", "pid.kd", "pid.derivative_filter_s"};
    case ControllerType::kArc:
      return {"arc.lambda",
              "arc.k2",
              "arc.k3",
              "arc.b2.gamma",
              "arc.damping.gamma",
              "arc.disturbance.gamma",
              "arc.b3.gamma",
              "arc.leakage.gamma",
              "observer.epsilon_s"};
  }
  return {};
}

bool isTimeConstant(const std::string& key) {
  return key == "observer.epsilon_s" || key == "pid.derivative_filter_s";
}

double roundSignificant(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
  return std::strtod(buf, nullptr);
}

namespace {

Scenario withGains(const Scenario& base, ControllerType t, const std::vector<std::string>& keys,
                   const std::vector<double>& values) {
  Scenario sc = base;
  sc.controller.type = t;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    setKeyValue(sc, keys[i], values[i]);
  }
  validate(sc);
  return sc;
}

}  // namespace

RunSummary evaluateGains(const Scenario& base, ControllerType t,
                         const std::vector<std::string>& keys, const std::vector<double>& values,
                         const StopToken& stop) {
  const Scenario sc = withGains(base, t, keys, values);
  return simulateSummary(sc, stop);
}

TuningResult tuneController(const Scenario& tuning, ControllerType t, const TuningOptions& opt) {
  const CandidateCost one_run = [&tuning, t, &opt](const std::vector<std::string>& keys,
                                                   const std::vector<double>& values) {
    const RunSummary s = evaluateGains(tuning, t, keys, values, opt.stop);
    return std::make_pair(tuningCost(s), s);
  };
  return tuneController(tuning, t, opt, one_run);
}

TuningResult tuneController(const Scenario& tuning, ControllerType t, const TuningOptions& opt,
                            const CandidateCost& evaluate) {
  TuningResult res;
  res.type = t;
  res.keys = tunedKeys(t);
  const std::size_t n = res.keys.size();
  Scenario base = tuning;
  base.controller.type = t;
  const NominalModel& nominal = tuning.controller.nominal;
  res.scales = plantScales(nominal);
  res.priors = plantPriors(nominal, t);
  for (const auto& [key, value] : res.priors) setKeyValue(base, key, value);
  const auto start = plantStartingGains(nominal, t);
  if (start.size() != n) throw std::logic_error("plantStartingGains does not cover tunedKeys");
  std::vector<double> lo(n), hi(n), x0(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = start[i].second;
    if (start[i].first != res.keys[i]) {
      throw std::logic_error("plantStartingGains: " + start[i].first + " for " + res.keys[i]);
    }
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw ConfigError(res.keys[i], formatDouble(v),
                        "a start > 0 to tune in log space (from the declared nominal model: " +
                            describePlantStart(res.scales) + ")");
    }
    res.start.push_back(v);
    x0[i] = std::log(v);
    lo[i] = std::log(v / opt.range_factor);
    hi[i] = std::log(v * opt.range_factor);
  }

  // A start outside a key's range (an implausible declared arm) is bad input,
  // not a run that failed.
  try {
    std::vector<double> g(n);
    for (std::size_t i = 0; i < n; ++i)
      g[i] = roundSignificant(res.start[i], opt.significant_digits);
    (void)withGains(base, t, res.keys, g);
  } catch (const ConfigError& e) {
    throw ConfigError(e.key(), e.value(),
                      e.allowed() + " (the tuner's start from the declared nominal model: " +
                          describePlantStart(res.scales) + ")");
  }

  // Cost of a point in log space; candidates are rounded, looked up, or run.
  std::map<std::vector<double>, std::pair<double, RunSummary>> seen;
  const auto gains = [&](const std::vector<double>& x) {
    std::vector<double> g(n);
    for (std::size_t i = 0; i < n; ++i) {
      g[i] = roundSignificant(std::exp(std::clamp(x[i], lo[i], hi[i])), opt.significant_digits);
    }
    return g;
  };
  const auto cost = [&](const std::vector<double>& x) -> double {
    const std::vector<double> g = gains(x);
    const auto it = seen.find(g);
    if (it != seen.end()) return it->second.first;
    RunSummary s{};
    double j = kFailedCostRad;
    ++res.simulations;
    try {
      // The priors first, then the candidate: the scenario evaluateGains runs.
      std::vector<std::string> keys;
      std::vector<double> values;
      for (const auto& [key, value] : res.priors) {
        keys.push_back(key);
        values.push_back(value);
      }
      keys.insert(keys.end(), res.keys.begin(), res.keys.end());
      values.insert(values.end(), g.begin(), g.end());
      opt.stop.throwIfRequested();
      std::tie(j, s) = evaluate(keys, values);
    } catch (const Interrupted&) {
      throw;  // a stop is no verdict on the gains
    } catch (const std::exception&) {
      j = kFailedCostRad;  // rejected gains count as a failed run
    }
    if (opt.on_simulation) opt.on_simulation();
    seen.emplace(g, std::make_pair(j, s));
    return j;
  };
  const auto budgetLeft = [&]() { return res.simulations < opt.budget; };
  const auto clampX = [&](std::vector<double> x) {
    for (std::size_t i = 0; i < n; ++i) x[i] = std::clamp(x[i], lo[i], hi[i]);
    return x;
  };

  const double step = std::log(opt.initial_step);
  std::vector<std::vector<double>> simplex;
  std::vector<double> f;
  // Restarts alternate the direction of the steps, so that a restart does not
  // rebuild a simplex whose points were all evaluated before.
  const auto build = [&](const std::vector<double>& centre) {
    const double d = (res.restarts % 2 == 0) ? step : -step;
    simplex.assign(1, centre);
    f.assign(1, cost(centre));
    for (std::size_t i = 0; i < n && budgetLeft(); ++i) {
      std::vector<double> x = centre;
      x[i] = (x[i] + d <= hi[i] && x[i] + d >= lo[i]) ? x[i] + d : x[i] - d;
      simplex.push_back(clampX(x));
      f.push_back(cost(simplex.back()));
    }
  };
  // Stage 1: one common scale s of every gain (time constants by 1/s), on a
  // coarse log grid; the start comes first (s = 1).
  res.start_cost = cost(x0);
  res.start_summary = seen.at(gains(x0)).second;
  std::vector<double> centre = x0;
  double f_centre = res.start_cost;
  for (double s : opt.scales) {
    if (!budgetLeft()) break;
    std::vector<double> x = x0;
    for (std::size_t i = 0; i < n; ++i) {
      x[i] += (isTimeConstant(res.keys[i]) ? -1.0 : 1.0) * std::log(s);
    }
    x = clampX(x);
    const double fx = cost(x);
    if (fx < f_centre) {
      f_centre = fx;
      centre = x;
    }
  }
  // Stage 2: Nelder-Mead from the best scale.
  build(centre);

  // Repeated candidates cost nothing, so the loop is also capped in iterations.
  long iterations = 0;
  const long max_iterations = 50L * std::max(opt.budget, 1);
  while (budgetLeft() && simplex.size() == n + 1 && ++iterations < max_iterations) {
    std::vector<std::size_t> order(n + 1);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return f[a] < f[b]; });
    std::vector<std::vector<double>> s2;
    std::vector<double> f2;
    for (std::size_t k : order) {
      s2.push_back(simplex[k]);
      f2.push_back(f[k]);
    }
    simplex.swap(s2);
    f.swap(f2);

    double diameter = 0.0;
    for (std::size_t k = 1; k <= n; ++k) {
      for (std::size_t i = 0; i < n; ++i) {
        diameter = std::max(diameter, std::fabs(simplex[k][i] - simplex[0][i]));
      }
    }
    if (diameter < 1e-3) {  // collapsed: restart around the best point
      ++res.restarts;
      const std::vector<double> best = simplex[0];
      const double fb = f[0];
      build(best);
      f[0] = fb;
      continue;
    }

    std::vector<double> c(n, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      for (std::size_t i = 0; i < n; ++i) c[i] += simplex[k][i] / static_cast<double>(n);
    }
    const auto along = [&](double a) {  // c + a (c - worst)
      std::vector<double> x(n);
      for (std::size_t i = 0; i < n; ++i) x[i] = c[i] + a * (c[i] - simplex[n][i]);
      return clampX(x);
    };
    const std::vector<double> xr = along(1.0);
    const double fr = cost(xr);
    if (fr < f[0]) {
      if (!budgetLeft()) {
        simplex[n] = xr;
        f[n] = fr;
        break;
      }
      const std::vector<double> xe = along(2.0);
      const double fe = cost(xe);
      simplex[n] = fe < fr ? xe : xr;
      f[n] = std::min(fe, fr);
    } else if (fr < f[n - 1]) {
      simplex[n] = xr;
      f[n] = fr;
    } else {
      if (!budgetLeft()) break;
      const bool outside = fr < f[n];
      const std::vector<double> xc = along(outside ? 0.5 : -0.5);
      const double fc = cost(xc);
      if (fc < std::min(fr, f[n])) {
        simplex[n] = xc;
        f[n] = fc;
      } else {  // shrink towards the best point
        for (std::size_t k = 1; k <= n && budgetLeft(); ++k) {
          for (std::size_t i = 0; i < n; ++i) {
            simplex[k][i] = simplex[0][i] + 0.5 * (simplex[k][i] - simplex[0][i]);
          }
          f[k] = cost(simplex[k]);
        }
      }
    }
  }

  // The best point ever evaluated (the simplex holds it, but a restart may not).
  double best = res.start_cost;
  std::vector<double> best_g = gains(x0);
  for (const auto& [g, v] : seen) {
    if (v.first < best) {
      best = v.first;
      best_g = g;
    }
  }
  res.best = best_g;
  res.best_cost = best;
  res.best_summary = seen.at(best_g).second;
  return res;
}

}  // namespace hydroarc
