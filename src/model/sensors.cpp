#include "hydroarc/model/sensors.hpp"

#include <cmath>

namespace hydroarc {

SensorModel::SensorModel(const SensorParams& p)
    : p_(p), noise_(static_cast<std::uint64_t>(p.pressure_noise_seed) ^ 0xbb67ae8584caa73bULL) {}

double SensorModel::encoderStep(int bits) {
  return 6.283185307179586 / std::ldexp(1.0, bits);
}

double SensorModel::quantiseAngle(double theta_rad, int bits) {
  if (bits <= 0) return theta_rad;
  const double q = encoderStep(bits);
  return q * std::round(theta_rad / q);
}

Measurement SensorModel::measure(double t, const PlantState& x) {
  Measurement m;
  m.t_s = t;
  m.theta_rad = quantiseAngle(x.theta_rad, p_.encoder_bits);
  m.p_load_Pa = x.p_load_Pa;
  if (p_.pressure_noise_std_Pa > 0.0) m.p_load_Pa += p_.pressure_noise_std_Pa * noise_.next();
  return m;
}

CommandDelay::CommandDelay(int samples)
    : buf_(static_cast<std::size_t>(samples > 0 ? samples : 0), 0.0) {}

double CommandDelay::push(double u_V) {
  if (buf_.empty()) return u_V;
  const double out = buf_[next_];  // computed N samples ago (0 V at the start)
  buf_[next_] = u_V;
  next_ = (next_ + 1) % buf_.size();
  return out;
}

}  // namespace hydroarc
