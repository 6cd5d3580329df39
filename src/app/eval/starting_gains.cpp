#include "hydroarc/eval/starting_gains.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "hydroarc/control/arc.hpp"  // kArcScales
#include "hydroarc/control/nnarc_dc_params.hpp"
#include "hydroarc/control/nnarc_params.hpp"

namespace hydroarc {

namespace {

// PID: derivative corner and filter corner [x w_c], integral corner [w_c / x].
constexpr double kPidDerivativeCorner = 4.0;
constexpr double kPidFilterCorner = 5.0;
constexpr double kPidIntegralCorner = 5.0;
// Backstepping: step-1 and step-2 poles [x w_c].
constexpr double kStep1Pole = 3.0;
constexpr double kStep2Pole = 5.0;
// Observer: poles at >= 5 w_c, eps >= 3 T, and the cross term's loop (below).
constexpr double kObserverSpeed = 5.0;
constexpr double kObserverPeriods = 3.0;
constexpr double kCrossTermMargin = 2.0;
// Adaptation loops: additive terms at w_c, the gains b2, b3 at w_c / 10.
constexpr double kAdditiveAdaptation = 1.0;
constexpr double kGainAdaptation = 0.1;

}  // namespace

PlantScales plantScales(const NominalModel& n) {
  PlantScales s;
  const double d = n.displacement_m3_per_rad;
  s.w_h = std::sqrt(n.b2_nominal * n.b3_nominal * d);
  s.w_s = 2.0 * std::numbers::pi / n.period_s;
  s.w_c = std::min(s.w_h / kHydraulicMargin, s.w_s / kSamplingMargin);
  s.k_u = n.valve_gain * std::sqrt(0.5 * n.supply_pressure_Pa) / d;
  s.k_u_max = n.valve_gain * std::sqrt(n.supply_pressure_Pa) / d;
  s.cross_gain = n.b2_nominal / (n.b3_nominal * d);
  s.x3_typ = n.supply_pressure_Pa / (4.0 * n.pressure_scale_Pa);
  s.rate_typ = s.k_u * n.u_max_V / 4.0;
  s.q_typ = d * s.rate_typ;
  return s;
}

namespace {

struct Backstepping {
  double lambda, k2, k3, eps, w_add, w_gain;
};

// lambda = w_c; the step poles k2 b2 / b2_min and k3 b3 / b3_min at 3 w_c and
// 5 w_c for b2, b3 at their nominal values (divisors: b2_min, b3_min for the
// paper's laws, the nominal values for nnarc_dc's).
Backstepping backstepping(const NominalModel& n, const PlantScales& s) {
  Backstepping b{};
  b.lambda = s.w_c;
  b.k2 = kStep1Pole * s.w_c * n.b2_min / n.b2_nominal;
  b.k3 = kStep2Pole * s.w_c * n.b3_min / n.b3_nominal;
  // The cross term -b2_hat s_hat / b3_hat of the flow command is a velocity
  // feedback of G times the kinematic flow; where G > 1 the observer must roll
  // it off below 1 by w_c: G / (1 + (eps w)^2) = 1 at eps w = sqrt(G - 1).
  const double cross = kCrossTermMargin * std::sqrt(std::max(s.cross_gain - 1.0, 0.0)) / s.w_c;
  b.eps = std::max({1.0 / (kObserverSpeed * s.w_c), kObserverPeriods * n.period_s, cross});
  b.w_add = kAdditiveAdaptation * s.w_c;
  b.w_gain = kGainAdaptation * s.w_c;
  return b;
}

double sq(double x) {
  return x * x;
}

}  // namespace

std::vector<std::pair<std::string, double>> plantStartingGains(const NominalModel& n,
                                                               ControllerType t) {
  const PlantScales s = plantScales(n);
  const Backstepping b = backstepping(n, s);
  // Adaptation gain of a gradient law dtheta = gamma S r sigma whose estimate
  // enters the error equation times a regressor of typical size r: the
  // (error, estimate) loop has the natural frequency sqrt(gamma S r^2 |phi|^2)
  // (|phi|^2 ~ 1 for the networks, 1 for arc); gamma puts it at w.
  const auto gamma = [](double w, double scale, double regressor) {
    return sq(w) / (scale * sq(regressor));
  };
  switch (t) {
    case ControllerType::kPid: {
      const double hf = 1.0 + kPidFilterCorner / kPidDerivativeCorner;  // (kp + kd/tau) / kp
      const double kp = s.w_c / (s.k_u_max * hf);
      return {{"pid.kp", kp},
              {"pid.ki", kp * s.w_c / kPidIntegralCorner},
              {"pid.kd", kp / (kPidDerivativeCorner * s.w_c)},
              {"pid.derivative_filter_s", std::max(1.0 / (kPidFilterCorner * s.w_c), n.period_s)}};
    }
    case ControllerType::kDrc:
      return {{"nnarc.lambda", b.lambda},
              {"nnarc.k2s1", b.k2},
              {"nnarc.k3s1", b.k3},
              {"observer.epsilon_s", b.eps}};
    case ControllerType::kNnarc:
    case ControllerType::kNnarcState: {
      const double s_f2 = defaultF2Network().output_scale;
      const double s_b2 = defaultB2Network().output_scale;
      const double s_f3 = defaultF3Network().output_scale;
      const double s_b3 = defaultB3Network().output_scale;
      return {{"nnarc.lambda", b.lambda},
              {"nnarc.k2s1", b.k2},
              {"nnarc.k3s1", b.k3},
              {"nnarc.f2.gamma", gamma(b.w_add, s_f2, 1.0)},        // sigma = s
              {"nnarc.b2.gamma", gamma(b.w_gain, s_b2, s.x3_typ)},  // s (alpha2a + z3)
              {"nnarc.f3.gamma", gamma(b.w_add, s_f3, 1.0)},        // z3
              {"nnarc.b3.gamma", gamma(b.w_gain, s_b3, s.q_typ)},   // alpha3a z3
              {"observer.epsilon_s", b.eps}};
    }
    case ControllerType::kNnarcDc: {
      // Its k2, k3 are divided by the nominal b2, b3 (not the minima), its
      // networks learn relative corrections (nnarc_dc_params.hpp): the weights'
      // sensitivities are b2_nom c and b3_nom A K_theta c, c the output scale.
      // The cross term -c b2_hat s / b3_hat is G c times the kinematic flow:
      // c = min(1, 1/G) keeps it at most 1 and the observer at its own rule.
      const double coupling = std::min(1.0, 1.0 / s.cross_gain);
      const double eps = std::max(1.0 / (kObserverSpeed * s.w_c), kObserverPeriods * n.period_s);
      const double sf2 = n.b2_nominal * defaultDcF2Network().output_scale;
      const double sb2 = n.b2_nominal * defaultDcB2Network().output_scale;
      const double sf3 =
          n.b3_nominal * n.displacement_m3_per_rad * defaultDcF3Network().output_scale;
      const double sb3 = n.b3_nominal * defaultDcB3Network().output_scale;
      return {
          {"nnarc_dc.lambda", b.lambda},
          {"nnarc_dc.lambda_i", sq(b.lambda) / 5.0},  // z1 poles well damped
          {"nnarc_dc.k2", kStep1Pole * s.w_c},
          {"nnarc_dc.k3", kStep2Pole * s.w_c},
          {"nnarc_dc.f2.gamma", gamma(b.w_add, sq(sf2), 1.0)},                  // sigma = s
          {"nnarc_dc.b2.gamma", gamma(b.w_gain, sq(sb2), s.x3_typ)},            // s x3
          {"nnarc_dc.f3.gamma", coupling * gamma(b.w_add, sq(sf3), 1.0)},       // z3 / c
          {"nnarc_dc.b3.gamma", coupling * gamma(b.w_gain, sq(sb3), s.q_typ)},  // alpha3a z3 / c
          {"nnarc_dc.coupling", coupling},
          {"observer.epsilon_s", eps}};
    }
    case ControllerType::kArc:
      return {{"arc.lambda", b.lambda},
              {"arc.k2", b.k2},
              {"arc.k3", b.k3},
              {"arc.b2.gamma", gamma(b.w_gain, kArcScales[0], s.x3_typ)},
              {"arc.damping.gamma", gamma(b.w_add, kArcScales[1], s.rate_typ)},
              {"arc.disturbance.gamma", gamma(b.w_add, kArcScales[2], 1.0)},
              {"arc.b3.gamma", gamma(b.w_gain, kArcScales[3], s.q_typ)},
              {"arc.leakage.gamma", gamma(b.w_add, kArcScales[4], s.x3_typ)},
              {"observer.epsilon_s", b.eps}};
  }
  return {};
}

std::vector<std::pair<std::string, double>> plantPriors(const NominalModel& n, ControllerType t) {
  switch (t) {
    case ControllerType::kNnarc:
    case ControllerType::kDrc:
      return {{"nnarc.b2.initial_output", n.b2_nominal}, {"nnarc.b3.initial_output", n.b3_nominal}};
    case ControllerType::kNnarcState:
      // Fed the true rate, unfiltered: its cross-term velocity feedback
      // b2_hat / (b3_hat A K_theta) is smallest with b2_hat at its declared least.
      return {{"nnarc.b2.initial_output", n.b2_min}, {"nnarc.b3.initial_output", n.b3_nominal}};
    case ControllerType::kArc:
      // Bounds as nnarc_dc's networks have them: up to 3x the nominal values.
      return {{"arc.b2.max", 3.0 * n.b2_nominal},
              {"arc.b2.initial", n.b2_nominal},
              {"arc.b3.max", 3.0 * n.b3_nominal},
              {"arc.b3.initial", n.b3_nominal},
              {"arc.damping.initial", 0.0}};
    case ControllerType::kPid:
    case ControllerType::kNnarcDc:  // its priors are the declared model by construction
      return {};
  }
  return {};
}

std::string describePlantStart(const PlantScales& s) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "plant-derived (w_h = %.4g rad/s, w_s = %.4g rad/s, w_c = %.4g rad/s, "
                "K_u = %.4g rad/s/V, G = %.3g)",
                s.w_h, s.w_s, s.w_c, s.k_u, s.cross_gain);
  return buf;
}

}  // namespace hydroarc
