#pragma once
// ARC's own gains (keys arc.*): feedback gains and the five adapted physical
// parameters; its nominal values and observer are the shared NominalModel.

#include <string>
#include <type_traits>
#include <utility>

#include "hydroarc/params/param.hpp"

namespace hydroarc {

/// One adapted parameter: start value, projection bounds and adaptation gain
/// (keys arc.<parameter>.*).
struct ArcParameter {
  double initial = 0.0;
  double min = 0.0;  ///< lower projection bound
  double max = 0.0;  ///< upper projection bound
  double gamma = 0.0;

  static void checkRelations(const ArcParameter& a, const KeyPath& path) {
    if (!(a.max > a.min)) {
      relationError(path.key("max"), a.max, "> " + path.key("min") + " = " + formatDouble(a.min));
    }
    if (!(a.initial >= a.min && a.initial <= a.max)) {
      relationError(path.key("initial"), a.initial,
                    "in [" + path.key("min") + ", " + path.key("max") + "] = [" +
                        formatDouble(a.min) + ", " + formatDouble(a.max) + "]");
    }
  }
};

/// A divisor (b2 = theta1, b3 = theta4): its lower bound is the declared
/// controller.b2_min or controller.b3_min, not a key of its own.
struct ArcDivisor {
  double initial = 0.0;
  double max = 0.0;  ///< upper projection bound
  double gamma = 0.0;
};

struct ArcGains;

/// The keys arc.<name>.initial, .min (not for a divisor), .max and .gamma of
/// one adapted parameter; `meaning` says which physical value it is.
template <class V, class Get>
void visitArcParameter(V& v, const std::string& name, Get get, const std::string& unit,
                       const std::string& meaning) {
  v.field(
      ParamInfo{name + ".initial", anyValue(), unit, "ours", "start estimate of " + meaning},
      [get](auto& s) -> auto& { return get(s).initial; });
  using P = std::remove_cvref_t<decltype(get(std::declval<ArcGains&>()))>;
  if constexpr (requires(P p) { p.min; }) {
    v.field(
        ParamInfo{name + ".min", anyValue(), unit, "ours", "lower projection bound of " + name},
        [get](auto& s) -> auto& { return get(s).min; });
  }
  v.field(
      ParamInfo{name + ".max", anyValue(), unit, "ours", "upper projection bound of " + name},
      [get](auto& s) -> auto& { return get(s).max; });
  v.field(
      ParamInfo{name + ".gamma", atLeast(0.0), "", "ours",
                "adaptation gain, normalised as nnarc.<net>.gamma (arc.hpp)"},
      [get](auto& s) -> auto& { return get(s).gamma; });
}

// X: type, name, default, range, unit, source, description.
#define HYDROARC_ARC_GAINS(X)                            \
  X(double, lambda, 200.0, above(0.0), "1/s", "ours",    \
    "arc sliding-surface slope: s = dz1 + lambda z1")    \
  X(double, k2, 300.0, atLeast(0.0), "1/s", "ours",      \
    "arc step-1 feedback: alpha2s = -(k2/b2_min) s_hat") \
  X(double, k3, 3000.0, atLeast(0.0), "1/s", "ours", "arc step-2 feedback: q_s = -(k3/b3_min) z3")

struct ArcGains {
  HYDROARC_PARAMS(ArcGains, HYDROARC_ARC_GAINS)
  /// Adapt the parameter estimates (false: they keep their initial values).
  /// Set from controller.adapt (makeController), not a key of its own.
  bool adapt = true;
  // Starts: b2, b3 rounded down from nominal as for NNARC; b/I likewise
  // (20/0.022 = 909 -> 800); disturbance and leakage unknown (0).
  /// theta1 = b2 = K_T A S_c / I [rad/s^2], lower bound controller.b2_min
  ArcDivisor b2{.initial = 8000.0, .max = 20000.0, .gamma = 30.0};
  /// theta2 = b / I, viscous damping [1/s]
  ArcParameter damping{.initial = 800.0, .min = 0.0, .max = 5000.0, .gamma = 2000.0};
  /// theta3 = d_n / I, lumped constant disturbance [rad/s^2]
  ArcParameter disturbance{.initial = 0.0, .min = -5000.0, .max = 5000.0, .gamma = 2000.0};
  /// theta4 = b3 = 4 beta_e / (V_t S_c) [1/m^3], lower bound controller.b3_min
  ArcDivisor b3{.initial = 7.5e7, .max = 2e8, .gamma = 30.0};
  /// theta5 = b3 C_m S_c, leakage [1/s]
  ArcParameter leakage{.initial = 0.0, .min = 0.0, .max = 20000.0, .gamma = 30.0};

  template <class V>
  static void visitMore(V& v) {
    visitArcParameter(
        v, "b2", [](auto& s) -> auto& { return s.b2; }, "rad/s^2",
        "theta1 = b2 = K_T A S_c / I (lower bound: controller.b2_min)");
    visitArcParameter(
        v, "damping", [](auto& s) -> auto& { return s.damping; }, "1/s",
        "theta2 = b / I, viscous damping");
    visitArcParameter(
        v, "disturbance", [](auto& s) -> auto& { return s.disturbance; }, "rad/s^2",
        "theta3 = d_n / I, lumped constant disturbance");
    visitArcParameter(
        v, "b3", [](auto& s) -> auto& { return s.b3; }, "1/m^3",
        "theta4 = b3 = 4 beta_e / (V_t S_c) (lower bound: controller.b3_min)");
    visitArcParameter(
        v, "leakage", [](auto& s) -> auto& { return s.leakage; }, "1/s",
        "theta5 = b3 C_m S_c, leakage");
  }
  static void checkRelations(const ArcGains& g, const KeyPath& path) {
    ArcParameter::checkRelations(g.damping, KeyPath{path.key("damping."), path.root});
    ArcParameter::checkRelations(g.disturbance, KeyPath{path.key("disturbance."), path.root});
    ArcParameter::checkRelations(g.leakage, KeyPath{path.key("leakage."), path.root});
  }
};

inline const KeyPath kArcKeys{"arc.", ""};

}  // namespace hydroarc
