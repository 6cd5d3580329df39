#pragma once
// Chamber pressure transducers p_A, p_B of the two-chamber plant (keys
// sensors.chamber_a.*, sensors.chamber_b.*): each reads
//   y = q round((p + offset + sigma n_k) / q)      (q = resolution; q = 0: no rounding)
// with its own seeded white Gaussian noise n_k, one draw per control sample.
// Off by default: Measurement::p_A_Pa and p_B_Pa are then NaN and nothing
// else of the measurement changes (the p_L reading is sensors.pressure_*'s).

#include <cmath>
#include <cstdint>
#include <limits>

#include "hydroarc/model/random.hpp"
#include "hydroarc/params/param.hpp"

namespace hydroarc {

// X: type, name, default, range, unit, source, description.
#define HYDROARC_CHAMBER_SENSOR(X)                                                             \
  X(bool, enabled, false, anyValue(), "", "ours",                                              \
    "the chamber has a pressure transducer (plant.model = two_chamber only; off = NaN)")       \
  X(double, offset_Pa, 0.0, within(-1e7, 1e7), "Pa", "ours", "constant offset of the reading") \
  X(double, noise_std_Pa, 0.0, atLeast(0.0, 1e7), "Pa", "ours",                                \
    "std of white Gaussian noise on the reading, one draw per sample (0 = none)")              \
  X(double, resolution_Pa, 0.0, atLeast(0.0, 1e7), "Pa", "ours",                               \
    "the reading is rounded to a multiple of this (0 = none)")                                 \
  X(int, noise_seed, 1, within(0, 2147483647.0), "", "ours",                                   \
    "seed of this transducer's noise stream (SplitMix64, Box-Muller)")

struct ChamberSensorParams {
  HYDROARC_PARAMS(ChamberSensorParams, HYDROARC_CHAMBER_SENSOR)
};

class ChamberPressureSensor {
 public:
  /// stream: a constant that makes the A and B streams differ for one seed.
  ChamberPressureSensor(const ChamberSensorParams& p, std::uint64_t stream)
      : p_(p), noise_(static_cast<std::uint64_t>(p.noise_seed) ^ stream) {}

  /// The reading for the true absolute pressure p [Pa abs]; NaN when off.
  double read(double p_Pa) {
    if (!p_.enabled) return std::numeric_limits<double>::quiet_NaN();
    double y = p_Pa + p_.offset_Pa;
    if (p_.noise_std_Pa > 0.0) y += p_.noise_std_Pa * noise_.next();
    if (p_.resolution_Pa > 0.0) y = p_.resolution_Pa * std::round(y / p_.resolution_Pa);
    return y;
  }

 private:
  ChamberSensorParams p_;
  NormalSource noise_;
};

inline constexpr std::uint64_t kChamberAStream = 0x3c6ef372fe94f82bULL;
inline constexpr std::uint64_t kChamberBStream = 0xa54ff53a5f1d36f1ULL;

}  // namespace hydroarc
