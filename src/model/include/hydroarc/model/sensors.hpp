#pragma once
// Sensor and timing models between the plant and the controller (all off by
// default, i.e. the paper's ideal sensors and instantaneous command):
//  - an absolute joint encoder of encoder_bits per revolution: the angle is
//    rounded to the nearest multiple of q = 2 pi / 2^bits (zero calibrated to
//    the middle of a count, so the error is in [-q/2, q/2]);
//  - additive Gaussian noise on the load-pressure reading (seeded, white at the
//    control rate);
//  - a computation delay of N control samples: the command computed at sample
//    k is applied by the valve driver from sample k + N (0 V before that).
// The controller only ever sees the output of SensorModel::measure.

#include <cstdint>
#include <vector>

#include "hydroarc/interface/types.hpp"
#include "hydroarc/model/chamber_sensors.hpp"
#include "hydroarc/model/random.hpp"
#include "hydroarc/model/swing_cylinder.hpp"
#include "hydroarc/params/param.hpp"

namespace hydroarc {

// Keys sensors.* (X: type, name, default, range, unit, source, description).
#define HYDROARC_SENSORS(X)                                                            \
  X(int, encoder_bits, 0, within(0, 32), "", "ours",                                   \
    "absolute encoder: the angle reading is rounded to 2 pi / 2^bits (0 = exact)")     \
  X(double, pressure_noise_std_Pa, 0.0, atLeast(0.0, 1e7), "Pa", "ours",               \
    "std of white Gaussian noise on the p_L reading, one draw per sample (0 = exact)") \
  X(int, pressure_noise_seed, 1, within(0, 2147483647.0), "", "ours",                  \
    "seed of the pressure-noise stream (SplitMix64, Box-Muller)")

struct SensorParams {
  HYDROARC_PARAMS(SensorParams, HYDROARC_SENSORS)
  ChamberSensorParams chamber_a{};  ///< sensors.chamber_a.*: p_A (two_chamber only)
  ChamberSensorParams chamber_b{};  ///< sensors.chamber_b.*: p_B (two_chamber only)
  template <class V>
  static void visitMore(V& v) {
    v.block(
        "chamber_a.", [](auto& s) -> auto& { return s.chamber_a; });
    v.block(
        "chamber_b.", [](auto& s) -> auto& { return s.chamber_b; });
  }
};

class SensorModel {
 public:
  explicit SensorModel(const SensorParams& p);

  /// What the sensors report at time t for the true plant state x. Draws one
  /// noise value per call when the pressure noise is on.
  Measurement measure(double t, const PlantState& x);

  /// theta rounded to the encoder's resolution 2 pi / 2^bits (bits = 0: theta).
  static double quantiseAngle(double theta_rad, int bits);
  /// The resolution 2 pi / 2^bits [rad].
  static double encoderStep(int bits);

 private:
  SensorParams p_;
  NormalSource noise_;
};

/// The command path's transport delay of N samples, as a ring buffer sized once.
class CommandDelay {
 public:
  explicit CommandDelay(int samples);
  /// Takes the command computed at this sample, returns the one to apply now.
  double push(double u_V);

 private:
  std::vector<double> buf_;
  std::size_t next_ = 0;
};

}  // namespace hydroarc
