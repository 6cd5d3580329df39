#pragma once
// Starting gains from the declared plant: the tuner's start (and, through its
// box, its search range) for every controller, computed from the declared
// nominal model and the control period alone, so that a user who declares
// another arm gets stable gains to start from. The rules and their sources are
// in docs/tuning.md ("Starting gains from the plant"); in short:
//   w_h = sqrt(b2_nominal b3_nominal A K_theta)       hydraulic natural frequency
//         (the linearisation of dx2 = b2 x3, dx3 = b3 (q - A K_theta x2))
//   w_s = 2 pi / T                                    sampling rate
//   w_c = min(w_h / 20, w_s / 40)                     design bandwidth
//   K_u = K_q K_v sqrt(P_s / 2) / (A K_theta)         joint rate per volt at half
//         the supply drop; K_u,max = the same at the full drop (no load)
//   G   = b2_nominal / (b3_nominal A K_theta)         the gain of the backstepping's
//         cross term b2_hat s_hat / b3_hat as a velocity feedback, relative to
//         the kinematic flow (= b2^2 / w_h^2)
// PID: derivative corner 4 w_c, filter 1/(5 w_c), integral corner w_c / 5, and
//   kp such that the high-frequency gain kp + kd / tau = 2.25 kp, times K_u,max,
//   is w_c (Merritt's K_v < 2 zeta_h w_h, with margin). Backstepping: lambda = w_c, step poles at 3
//   w_c and 5 w_c, observer eps = max(1/(5 w_c), 3 T, 2 sqrt(G - 1) / w_c), adaptation loops at w_c
//   (additive terms) and w_c / 10 (the gains b2, b3).

#include <string>
#include <utility>
#include <vector>

#include "hydroarc/control/controller_type.hpp"
#include "hydroarc/control/nominal_model.hpp"

namespace hydroarc {

/// The design bandwidth's margins below the hydraulic mode and the sampling rate.
inline constexpr double kHydraulicMargin = 20.0;
inline constexpr double kSamplingMargin = 40.0;

/// What the rules read from the declared plant.
struct PlantScales {
  double w_h = 0.0;         ///< hydraulic natural frequency [rad/s]
  double w_s = 0.0;         ///< sampling rate 2 pi / T [rad/s]
  double w_c = 0.0;         ///< design bandwidth min(w_h / 20, w_s / 40) [rad/s]
  double k_u = 0.0;         ///< joint rate per volt at half the supply drop [rad/s/V]
  double k_u_max = 0.0;     ///< the same at the full supply drop [rad/s/V]
  double cross_gain = 0.0;  ///< G = b2_nominal / (b3_nominal A K_theta) [-]
  double x3_typ = 0.0;      ///< typical scaled load pressure P_s / (4 S_c) [-]
  double rate_typ = 0.0;    ///< typical joint rate K_u u_max / 4 [rad/s]
  double q_typ = 0.0;       ///< typical flow A K_theta rate_typ [m^3/s]
};

PlantScales plantScales(const NominalModel& n);

/// A value for every key of tunedKeys(t), in that order, from the declared
/// nominal model and control period (finite, > 0).
std::vector<std::pair<std::string, double>> plantStartingGains(const NominalModel& n,
                                                               ControllerType t);

/// The estimates' start values that the declared model fixes, for the
/// controllers whose defaults are the paper arm's numbers (not searched;
/// written to the tuned files): nnarc's b2 and b3 networks start at
/// b2_nominal (nnarc_state: b2_min, see docs/tuning.md) and b3_nominal; arc's
/// theta1, theta4 at b2_nominal, b3_nominal (upper bounds 3x those) and its
/// damping theta2 at 0 (not declared). Empty for pid. Applied in this order.
std::vector<std::pair<std::string, double>> plantPriors(const NominalModel& n, ControllerType t);

/// "plant-derived (w_h = ... rad/s, w_c = ... rad/s, ...)" for the tuned files.
std::string describePlantStart(const PlantScales& s);

}  // namespace hydroarc
