#pragma once
// Exogenous signals of a scenario: the reference trajectory (with analytic
// derivatives, which the backstepping controller needs) and the sea disturbance.
//
// References: the paper's sine (default), a sum of up to three sines, smoothed
// point-to-point moves (septic profile, jerk continuous) with dwell, and a
// linear chirp. Each returns theta_d and its first three derivatives in closed
// form. Disturbance: the paper's offset + sine, two more sines, a step and
// seeded band-limited noise. Only the plant sees the disturbance.

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "hydroarc/interface/types.hpp"
#include "hydroarc/model/random.hpp"

namespace hydroarc {

/// pi/2 rad/s: the frequency of the paper's reference and of its sea
/// disturbance (Sec. V).
inline constexpr double kPaperFrequencyRadPerS = std::numbers::pi / 2.0;

/// theta_d(t) = offset + amplitude * sin(frequency * t). The paper says only
/// "sinusoidal"; the design notes choose 0.5 rad at pi/2 rad/s.
struct SineReference {
  double offset_rad = 0.0;
  double amplitude_rad = 0.5;
  double frequency_rad_s = kPaperFrequencyRadPerS;

  ReferenceSample sample(double t) const {
    const double w = frequency_rad_s;
    const double s = std::sin(w * t);
    const double c = std::cos(w * t);
    ReferenceSample r;
    r.theta_rad = offset_rad + amplitude_rad * s;
    r.dtheta_rad_s = amplitude_rad * w * c;
    r.ddtheta_rad_s2 = -amplitude_rad * w * w * s;
    r.d3theta_rad_s3 = -amplitude_rad * w * w * w * c;
    return r;
  }
};

/// One component A sin(w t + phi) of a multi-sine.
struct SineComponent {
  double amplitude = 0.0;        ///< [rad] (reference) or [N m] (disturbance)
  double frequency_rad_s = 0.0;  ///< w
  double phase_rad = 0.0;        ///< phi
};

/// theta_d(t) = offset + sum_{i<3} A_i sin(w_i t + phi_i).
struct MultiSineReference {
  std::array<SineComponent, 3> components{
      {{.amplitude = 0.5, .frequency_rad_s = kPaperFrequencyRadPerS, .phase_rad = 0.0}, {}, {}}};

  ReferenceSample sample(double t, double offset_rad) const;
};

/// A repeating sequence of moves between angle_a and angle_b, each move a septic
/// (7th-order) polynomial in normalised time tau in [0, 1],
///   s(tau) = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7,
/// whose first three derivatives vanish at both ends, so that theta_d, its
/// rate, acceleration and jerk are continuous. One period of 2 (dwell + move):
/// dwell at a, move a -> b, dwell at b, move b -> a.
struct PointToPointReference {
  double angle_a_rad = 0.0;
  double angle_b_rad = 0.5;
  double move_time_s = 2.0;  ///< duration of one move, > 0
  double dwell_s = 1.0;      ///< time held at each end, >= 0

  ReferenceSample sample(double t) const;

  /// The normalised profile s(tau) and its derivatives d^k s/d tau^k, k = 0..3.
  static std::array<double, 4> septic(double tau);
};

/// Linear chirp theta_d = offset + A sin(phi(t)), phi(t) = w0 t + k t^2/2,
/// k = (w1 - w0) / sweep_time, for t <= sweep_time; afterwards the frequency
/// stays at w1 (phase continuous; theta_d'' jumps there by A k cos(phi), so put
/// sweep_time at or beyond the end of the run for a smooth reference).
struct ChirpReference {
  double amplitude_rad = 0.2;
  double start_frequency_rad_s = 0.5;
  double end_frequency_rad_s = 10.0;
  double sweep_time_s = 10.0;  ///< > 0

  ReferenceSample sample(double t, double offset_rad) const;
};

enum class ReferenceType { kSine, kMultiSine, kPointToPoint, kChirp };

/// The scenario's reference: the paper's sine (offset_rad, amplitude_rad,
/// frequency_rad_s) unless type selects another shape. offset_rad is shared by
/// the sine, the multi-sine and the chirp; point-to-point uses absolute angles.
struct Reference {
  ReferenceType type = ReferenceType::kSine;
  double offset_rad = 0.0;
  double amplitude_rad = 0.5;
  double frequency_rad_s = kPaperFrequencyRadPerS;
  MultiSineReference multisine{};
  PointToPointReference point_to_point{};
  ChirpReference chirp{};

  ReferenceSample sample(double t) const {
    switch (type) {
      case ReferenceType::kMultiSine:
        return multisine.sample(t, offset_rad);
      case ReferenceType::kPointToPoint:
        return point_to_point.sample(t);
      case ReferenceType::kChirp:
        return chirp.sample(t, offset_rad);
      case ReferenceType::kSine:
        break;
    }
    return SineReference{.offset_rad = offset_rad,
                         .amplitude_rad = amplitude_rad,
                         .frequency_rad_s = frequency_rad_s}
        .sample(t);
  }
};

/// Sea disturbance torque. The paper's Sec. V: tau_d = 30 + 10 sin(pi/2 t) N m;
/// optionally two more sines, a step and band-limited noise (see
/// DisturbanceGenerator). torque() is the deterministic part only.
struct SeaDisturbance {
  double offset_Nm = 30.0;
  double amplitude_Nm = 10.0;
  double frequency_rad_s = kPaperFrequencyRadPerS;
  SineComponent sine2{};  ///< amplitude [N m]; 0 = off
  SineComponent sine3{};
  double step_time_s = 0.0;  ///< a step of step_Nm from this time on
  double step_Nm = 0.0;      ///< 0 = off
  /// Band-limited noise: white noise through the low-pass
  /// w_c^2 / (s^2 + sqrt(2) w_c s + w_c^2), stationary standard deviation noise_std_Nm.
  double noise_std_Nm = 0.0;  ///< 0 = off
  double noise_cutoff_rad_s = 2.0;
  double noise_step_s = 1e-3;  ///< sample interval of the exact discretisation
  int noise_seed = 1;

  /// Offset + sines + step [N m]; terms that are off are skipped, so the paper
  /// scenario computes exactly offset + amplitude sin(w t).
  double torque(double t) const {
    double tau = offset_Nm + amplitude_Nm * std::sin(frequency_rad_s * t);
    if (sine2.amplitude != 0.0)
      tau += sine2.amplitude * std::sin(sine2.frequency_rad_s * t + sine2.phase_rad);
    if (sine3.amplitude != 0.0)
      tau += sine3.amplitude * std::sin(sine3.frequency_rad_s * t + sine3.phase_rad);
    if (step_Nm != 0.0 && t >= step_time_s) tau += step_Nm;
    return tau;
  }
};

/// Stationary Gauss-Markov noise y(t): white noise through the second-order
/// Butterworth low-pass H(s) = w_c^2 / (s^2 + 2 zeta w_c s + w_c^2), zeta = 1/sqrt(2).
/// Discretised exactly at the interval dt: with z = (y, dy/dt),
///   z_{j+1} = Phi z_j + L n_j,  Phi = exp(A dt),  L L^T = P - Phi P Phi^T,
/// where P = diag(sigma^2, sigma^2 w_c^2) is the stationary covariance and n_j are
/// independent N(0, I) draws of the seeded NormalSource; z_0 is drawn from N(0, P),
/// so the process is stationary from t = 0 and its statistics do not depend on dt.
/// Between samples y is interpolated linearly, so y(t) is continuous and can be
/// evaluated at the RK4 stages. Times are expected in (nearly) increasing order;
/// the last few samples are kept, and an earlier time regenerates from the start.
class BandLimitedNoise {
 public:
  BandLimitedNoise(double std_dev, double cutoff_rad_s, double dt_s, std::uint64_t seed);

  double at(double t);
  /// The j-th sample y_j = y(j dt).
  double sample(long j);

  /// Phi = exp(A dt) of the filter, row-major {Phi11, Phi12, Phi21, Phi22}.
  static std::array<double, 4> transition(double cutoff_rad_s, double dt_s);

 private:
  static constexpr long kKeep = 8;  ///< samples kept behind the newest one
  void restart();
  void advance();

  double sigma_, wc_, dt_;
  std::uint64_t seed_;
  std::array<double, 4> phi_{};
  double l11_ = 0.0, l21_ = 0.0, l22_ = 0.0;  ///< Cholesky factor of the step covariance
  NormalSource normal_{0};
  double y_ = 0.0, v_ = 0.0;  ///< state of the newest sample
  long newest_ = -1;          ///< index of the newest sample
  std::array<double, kKeep> ring_{};
};

/// The disturbance torque as the plant sees it: SeaDisturbance::torque plus the
/// band-limited noise when noise_std_Nm > 0. The torque is a function of t
/// alone; the last one is kept, so that a time asked again (RK4's stages 2 and
/// 3 share theirs) costs no sine.
class DisturbanceGenerator {
 public:
  explicit DisturbanceGenerator(const SeaDisturbance& d);
  double torque(double t) {
    const auto bits = std::bit_cast<std::uint64_t>(t);
    if (has_last_ && bits == last_t_bits_) return last_tau_;
    last_tau_ = compute(t);
    last_t_bits_ = bits;
    has_last_ = true;
    return last_tau_;
  }

 private:
  double compute(double t);

  SeaDisturbance d_;
  bool noisy_;
  BandLimitedNoise noise_;
  bool has_last_ = false;
  std::uint64_t last_t_bits_ = 0;  ///< the bits of the last time asked
  double last_tau_ = 0.0;
};

}  // namespace hydroarc
