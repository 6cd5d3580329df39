#pragma once
// Seeded random numbers for the sensor and disturbance models, written out here
// so that a run's bits depend only on the seed, never on the standard library's
// distribution implementations (which differ between vendors and versions).
//
// SplitMix64 (Steele, Lea, Flood, "Fast splittable pseudorandom number
// generators", OOPSLA 2014; the constants of Vigna's public-domain reference
// splitmix64.c) and the Box-Muller transform (Box, Muller 1958).

#include <cmath>
#include <cstdint>

namespace hydroarc {

/// SplitMix64: a 64-bit state advanced by a Weyl increment and scrambled.
/// Passes BigCrush; period 2^64. Cheap enough for one draw per plant step.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed = 0) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  /// Uniform on (0, 1]: the top 53 bits, shifted by one so that log() is finite.
  double uniformOpenZero() { return static_cast<double>((next() >> 11) + 1) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

/// Standard normal variates by the Box-Muller transform: two uniforms give two
/// independent N(0, 1) values, z0 = r cos(2 pi u2), z1 = r sin(2 pi u2) with
/// r = sqrt(-2 ln u1); the second is kept for the next call.
class NormalSource {
 public:
  explicit NormalSource(std::uint64_t seed = 0) : rng_(seed) {}

  /// Box-Muller for given uniforms (u1 in (0, 1], u2 in (0, 1]); exposed for tests.
  static void boxMuller(double u1, double u2, double& z0, double& z1) {
    constexpr double kTwoPi = 6.283185307179586;
    const double r = std::sqrt(-2.0 * std::log(u1));
    z0 = r * std::cos(kTwoPi * u2);
    z1 = r * std::sin(kTwoPi * u2);
  }

  double next() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double u1 = rng_.uniformOpenZero();
    const double u2 = rng_.uniformOpenZero();
    double z0 = 0.0;
    boxMuller(u1, u2, z0, spare_);
    have_spare_ = true;
    return z0;
  }

 private:
  SplitMix64 rng_;
  double spare_ = 0.0;
  bool have_spare_ = false;
};

}  // namespace hydroarc
