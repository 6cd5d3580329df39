#include "hydroarc/model/signals.hpp"

#include <algorithm>

namespace hydroarc {

ReferenceSample MultiSineReference::sample(double t, double offset_rad) const {
  ReferenceSample r;
  r.theta_rad = offset_rad;
  for (const SineComponent& c : components) {
    if (c.amplitude == 0.0) continue;
    const double w = c.frequency_rad_s;
    const double s = std::sin(w * t + c.phase_rad);
    const double co = std::cos(w * t + c.phase_rad);
    r.theta_rad += c.amplitude * s;
    r.dtheta_rad_s += c.amplitude * w * co;
    r.ddtheta_rad_s2 -= c.amplitude * w * w * s;
    r.d3theta_rad_s3 -= c.amplitude * w * w * w * co;
  }
  return r;
}

std::array<double, 4> PointToPointReference::septic(double tau) {
  // s = 35 t^4 - 84 t^5 + 70 t^6 - 20 t^7, in Horner form.
  const double t = std::clamp(tau, 0.0, 1.0);
  const double t2 = t * t;
  const double t3 = t2 * t;
  return {t3 * t * (35.0 + t * (-84.0 + t * (70.0 - 20.0 * t))),
          t3 * (140.0 + t * (-420.0 + t * (420.0 - 140.0 * t))),
          t2 * (420.0 + t * (-1680.0 + t * (2100.0 - 840.0 * t))),
          t * (840.0 + t * (-5040.0 + t * (8400.0 - 4200.0 * t)))};
}

ReferenceSample PointToPointReference::sample(double t) const {
  const double period = 2.0 * (dwell_s + move_time_s);
  double tc = std::fmod(std::max(t, 0.0), period);  // time within the period
  double from = angle_a_rad;
  double to = angle_b_rad;
  if (tc >= dwell_s + move_time_s) {  // second half: dwell at b, move b -> a
    tc -= dwell_s + move_time_s;
    from = angle_b_rad;
    to = angle_a_rad;
  }
  ReferenceSample r;
  if (tc < dwell_s) {
    r.theta_rad = from;
    return r;
  }
  const double tm = move_time_s;
  const std::array<double, 4> s = septic((tc - dwell_s) / tm);
  const double d = to - from;
  r.theta_rad = from + d * s[0];
  r.dtheta_rad_s = d * s[1] / tm;
  r.ddtheta_rad_s2 = d * s[2] / (tm * tm);
  r.d3theta_rad_s3 = d * s[3] / (tm * tm * tm);
  return r;
}

ReferenceSample ChirpReference::sample(double t, double offset_rad) const {
  const double k = (end_frequency_rad_s - start_frequency_rad_s) / sweep_time_s;
  double phi = 0.0;  // phase
  double w = 0.0;    // d phi / dt
  double dw = 0.0;   // d^2 phi / dt^2
  if (t <= sweep_time_s) {
    phi = start_frequency_rad_s * t + 0.5 * k * t * t;
    w = start_frequency_rad_s + k * t;
    dw = k;
  } else {
    const double ts = sweep_time_s;
    phi = start_frequency_rad_s * ts + 0.5 * k * ts * ts + end_frequency_rad_s * (t - ts);
    w = end_frequency_rad_s;
  }
  const double s = std::sin(phi);
  const double c = std::cos(phi);
  const double a = amplitude_rad;
  ReferenceSample r;
  r.theta_rad = offset_rad + a * s;
  r.dtheta_rad_s = a * w * c;
  r.ddtheta_rad_s2 = a * (dw * c - w * w * s);
  r.d3theta_rad_s3 = -a * (w * w * w * c + 3.0 * dw * w * s);  // phi''' = 0
  return r;
}

std::array<double, 4> BandLimitedNoise::transition(double cutoff_rad_s, double dt_s) {
  // zeta = 1/sqrt(2): decay rate a = zeta w_c equals the damped frequency w_d.
  const double wd = cutoff_rad_s / std::sqrt(2.0);
  const double e = std::exp(-wd * dt_s);
  const double c = std::cos(wd * dt_s);
  const double s = std::sin(wd * dt_s);
  return {e * (c + s), e * s / wd, -e * cutoff_rad_s * cutoff_rad_s * s / wd, e * (c - s)};
}

BandLimitedNoise::BandLimitedNoise(double std_dev, double cutoff_rad_s, double dt_s,
                                   std::uint64_t seed)
    : sigma_(std_dev), wc_(cutoff_rad_s), dt_(dt_s), seed_(seed) {
  phi_ = transition(wc_, dt_);
  // Step covariance Q = q w^4 int_0^dt g(r) g(r)^T dr with g = (Phi12(r), Phi22(r)),
  // q = 4 zeta sigma^2 / w (white-noise intensity giving var y = sigma^2). The
  // integrand is positive and smooth (w dt <= 0.5 is validated), so 5-point
  // Gauss-Legendre is accurate to ~1e-10 and free of the cancellation in P - Phi P Phi^T.
  static constexpr std::array<double, 5> kNode = {0.0, -0.5384693101056831, 0.5384693101056831,
                                                  -0.9061798459386640, 0.9061798459386640};
  static constexpr std::array<double, 5> kWeight = {0.5688888888888889, 0.4786286704993665,
                                                    0.4786286704993665, 0.2369268850561891,
                                                    0.2369268850561891};
  double q11 = 0.0, q12 = 0.0, q22 = 0.0;
  for (std::size_t i = 0; i < kNode.size(); ++i) {
    const std::array<double, 4> p = transition(wc_, 0.5 * dt_ * (1.0 + kNode[i]));
    q11 += kWeight[i] * p[1] * p[1];
    q12 += kWeight[i] * p[1] * p[3];
    q22 += kWeight[i] * p[3] * p[3];
  }
  const double q = 4.0 * std::sqrt(0.5) * sigma_ * sigma_ / wc_;
  const double f = q * wc_ * wc_ * wc_ * wc_ * 0.5 * dt_;
  q11 *= f;
  q12 *= f;
  q22 *= f;
  l11_ = std::sqrt(q11);
  l21_ = l11_ > 0.0 ? q12 / l11_ : 0.0;
  l22_ = std::sqrt(std::max(q22 - l21_ * l21_, 0.0));
  restart();
}

void BandLimitedNoise::restart() {
  // Its own stream: the same seed number gives other draws than the sensors'.
  normal_ = NormalSource(seed_ ^ 0x6a09e667f3bcc909ULL);
  y_ = sigma_ * normal_.next();
  v_ = sigma_ * wc_ * normal_.next();
  newest_ = 0;
  ring_[0] = y_;
}

void BandLimitedNoise::advance() {
  const double n0 = normal_.next();
  const double n1 = normal_.next();
  const double y = phi_[0] * y_ + phi_[1] * v_ + l11_ * n0;
  const double v = phi_[2] * y_ + phi_[3] * v_ + l21_ * n0 + l22_ * n1;
  y_ = y;
  v_ = v;
  ++newest_;
  ring_[static_cast<std::size_t>(newest_ % kKeep)] = y_;
}

double BandLimitedNoise::sample(long j) {
  if (j < 0) j = 0;
  if (j <= newest_ - kKeep) restart();  // older than what is kept: regenerate
  while (newest_ < j) advance();
  return ring_[static_cast<std::size_t>(j % kKeep)];
}

double BandLimitedNoise::at(double t) {
  const double u = std::max(t, 0.0) / dt_;
  const double jf = std::floor(u);
  const long j = static_cast<long>(jf);
  const double y1 = sample(j + 1);  // first, so that y_j is still kept
  const double y0 = sample(j);
  return y0 + (u - jf) * (y1 - y0);
}

DisturbanceGenerator::DisturbanceGenerator(const SeaDisturbance& d)
    : d_(d),
      noisy_(d.noise_std_Nm > 0.0),
      noise_(d.noise_std_Nm, d.noise_cutoff_rad_s, d.noise_step_s,
             static_cast<std::uint64_t>(d.noise_seed)) {}

double DisturbanceGenerator::compute(double t) {
  const double tau = d_.torque(t);
  return noisy_ ? tau + noise_.at(t) : tau;
}

}  // namespace hydroarc
