// Exogenous signals against mathematics: the seeded generators against their
// reference outputs, every reference derivative against central differences of
// the one below it and against hand values, the disturbance terms by hand, and
// the band-limited noise against its analytic covariance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "hydroarc/model/random.hpp"
#include "hydroarc/model/sensors.hpp"
#include "hydroarc/model/signals.hpp"

using namespace hydroarc;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Central differences of theta, dtheta, ddtheta at t must match dtheta,
// ddtheta, d3theta; `scale` is the size of the k-th derivative (tolerance basis).
template <class R>
void expectDerivativesMatch(const R& ref, double t, double h, const double (&scale)[3],
                            double rel = 1e-6) {
  const ReferenceSample m = ref(t - h);
  const ReferenceSample c = ref(t);
  const ReferenceSample p = ref(t + h);
  EXPECT_NEAR((p.theta_rad - m.theta_rad) / (2 * h), c.dtheta_rad_s, rel * scale[0]) << "t = " << t;
  EXPECT_NEAR((p.dtheta_rad_s - m.dtheta_rad_s) / (2 * h), c.ddtheta_rad_s2, rel * scale[1])
      << "t = " << t;
  EXPECT_NEAR((p.ddtheta_rad_s2 - m.ddtheta_rad_s2) / (2 * h), c.d3theta_rad_s3, rel * scale[2])
      << "t = " << t;
}

}  // namespace

TEST(Random, SplitMix64MatchesReferenceOutput) {
  // First outputs of Vigna's splitmix64.c seeded with 1234567.
  SplitMix64 g(1234567);
  EXPECT_EQ(g.next(), 6457827717110365317ULL);
  EXPECT_EQ(g.next(), 3203168211198807973ULL);
  EXPECT_EQ(g.next(), 9817491932198370423ULL);
  EXPECT_EQ(g.next(), 4593380528125082431ULL);
  EXPECT_EQ(g.next(), 16408922859458223821ULL);
}

TEST(Random, BoxMullerByHand) {
  // u1 = e^-1/2 gives r = sqrt(-2 ln u1) = 1; u2 = 1/8 gives the angle pi/4.
  double z0 = 0.0, z1 = 0.0;
  NormalSource::boxMuller(std::exp(-0.5), 0.125, z0, z1);
  EXPECT_NEAR(z0, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(z1, std::sqrt(0.5), 1e-15);
  // The first draw of seed 42: uniforms of the first two SplitMix64 outputs.
  NormalSource n(42);
  EXPECT_NEAR(n.next(), 0.41471975043153003, 1e-15);
}

TEST(Random, NormalMomentsAndUniformRange) {
  NormalSource n(7);
  double s1 = 0.0, s2 = 0.0, s4 = 0.0;
  const int count = 200000;
  for (int i = 0; i < count; ++i) {
    const double z = n.next();
    s1 += z;
    s2 += z * z;
    s4 += z * z * z * z;
  }
  // Standard errors: mean 1/sqrt(N) = 0.0022, variance sqrt(2/N) = 0.0032, kurtosis ~0.02.
  EXPECT_NEAR(s1 / count, 0.0, 0.01);
  EXPECT_NEAR(s2 / count, 1.0, 0.015);
  EXPECT_NEAR(s4 / count, 3.0, 0.1);
  SplitMix64 g(0);
  for (int i = 0; i < 10000; ++i) {
    const double u = g.uniformOpenZero();
    ASSERT_GT(u, 0.0);
    ASSERT_LE(u, 1.0);
  }
}

TEST(Reference, DefaultIsThePaperSineBitForBit) {
  const Reference r{};
  const SineReference s{};
  for (double t : {0.0, 0.3, 1.7, 9.9999}) {
    const ReferenceSample a = r.sample(t), b = s.sample(t);
    EXPECT_EQ(a.theta_rad, b.theta_rad);
    EXPECT_EQ(a.dtheta_rad_s, b.dtheta_rad_s);
    EXPECT_EQ(a.ddtheta_rad_s2, b.ddtheta_rad_s2);
    EXPECT_EQ(a.d3theta_rad_s3, b.d3theta_rad_s3);
  }
}

TEST(Reference, SineDerivativesMatchFiniteDifferences) {
  Reference r{};
  r.offset_rad = 0.1;
  const double a = r.amplitude_rad, w = r.frequency_rad_s;
  const double scale[3] = {a * w * w, a * w * w * w, a * w * w * w * w};
  for (double t : {0.0, 0.4, 1.3, 7.7}) {
    expectDerivativesMatch([&](double tt) { return r.sample(tt); }, t, 1e-4, scale);
  }
}

TEST(Reference, MultiSineDerivativesAndHandValue) {
  Reference r{};
  r.type = ReferenceType::kMultiSine;
  r.offset_rad = -0.05;
  r.multisine.components = {{{0.3, 0.7, 0.0}, {0.15, 2.3, 0.5}, {0.05, 5.1, 1.0}}};
  const double scale[3] = {1.0, 10.0, 10.0};
  for (double t : {0.0, 0.9, 3.3, 12.5}) {
    expectDerivativesMatch([&](double tt) { return r.sample(tt); }, t, 1e-4, scale);
  }
  // By hand at t = 0: theta = -0.05 + 0.15 sin 0.5 + 0.05 sin 1,
  // dtheta = 0.3*0.7 + 0.15*2.3 cos 0.5 + 0.05*5.1 cos 1.
  const ReferenceSample s0 = r.sample(0.0);
  EXPECT_NEAR(s0.theta_rad, -0.05 + 0.15 * std::sin(0.5) + 0.05 * std::sin(1.0), 1e-15);
  EXPECT_NEAR(s0.dtheta_rad_s, 0.21 + 0.345 * std::cos(0.5) + 0.255 * std::cos(1.0), 1e-15);
  EXPECT_NEAR(s0.d3theta_rad_s3,
              -(0.3 * std::pow(0.7, 3) + 0.15 * std::pow(2.3, 3) * std::cos(0.5) +
                0.05 * std::pow(5.1, 3) * std::cos(1.0)),
              1e-13);
}

TEST(Reference, MultiSineWithOneComponentIsTheSine) {
  Reference ms{};
  ms.type = ReferenceType::kMultiSine;  // default component 1: 0.5 sin(pi/2 t)
  const SineReference s{};
  for (double t : {0.0, 0.3, 4.2}) {
    EXPECT_EQ(ms.sample(t).theta_rad, s.sample(t).theta_rad);
    EXPECT_EQ(ms.sample(t).dtheta_rad_s, s.sample(t).dtheta_rad_s);
  }
}

TEST(Reference, SepticProfileBoundaryConditions) {
  const auto s0 = PointToPointReference::septic(0.0);
  const auto s1 = PointToPointReference::septic(1.0);
  EXPECT_EQ(s0[0], 0.0);
  EXPECT_NEAR(s1[0], 1.0, 1e-14);
  for (int k = 1; k < 4; ++k) {
    EXPECT_EQ(s0[static_cast<std::size_t>(k)], 0.0) << k;
    EXPECT_NEAR(s1[static_cast<std::size_t>(k)], 0.0, 1e-12) << k;
  }
  // Midpoint by hand: s = 1/2, s' = 140/64 = 2.1875, s'' = 0,
  // s''' = 840/2 - 5040/4 + 8400/8 - 4200/16 = -52.5.
  const auto sm = PointToPointReference::septic(0.5);
  EXPECT_NEAR(sm[0], 0.5, 1e-15);
  EXPECT_NEAR(sm[1], 2.1875, 1e-14);
  EXPECT_NEAR(sm[2], 0.0, 1e-13);
  EXPECT_NEAR(sm[3], -52.5, 1e-12);
}

TEST(Reference, PointToPointHandValuesAndDerivatives) {
  Reference r{};
  r.type = ReferenceType::kPointToPoint;
  r.point_to_point = {-0.5, 0.5, 1.5, 0.5};  // a, b, move, dwell: period 4 s
  const double d = 1.0, tm = 1.5;
  // Dwell at a, then mid-move a -> b at t = 0.5 + 0.75.
  EXPECT_EQ(r.sample(0.2).theta_rad, -0.5);
  EXPECT_EQ(r.sample(0.2).dtheta_rad_s, 0.0);
  const ReferenceSample mid = r.sample(1.25);
  EXPECT_NEAR(mid.theta_rad, 0.0, 1e-15);
  EXPECT_NEAR(mid.dtheta_rad_s, d * 2.1875 / tm, 1e-14);
  EXPECT_NEAR(mid.ddtheta_rad_s2, 0.0, 1e-12);
  EXPECT_NEAR(mid.d3theta_rad_s3, d * -52.5 / (tm * tm * tm), 1e-12);
  // Dwell at b, then the way back (mirror image), then the next period.
  EXPECT_NEAR(r.sample(2.25).theta_rad, 0.5, 1e-14);
  EXPECT_NEAR(r.sample(3.25).theta_rad, 0.0, 1e-15);
  EXPECT_NEAR(r.sample(3.25).dtheta_rad_s, -d * 2.1875 / tm, 1e-14);
  EXPECT_NEAR(r.sample(5.25).dtheta_rad_s, mid.dtheta_rad_s, 1e-12);
  // Central differences inside moves and dwells (away from the joins).
  const double scale[3] = {2.0, 10.0, 40.0};
  for (double t : {0.3, 0.6, 0.9, 1.25, 1.7, 1.95, 2.2, 2.7, 3.1, 3.8, 4.75}) {
    expectDerivativesMatch([&](double tt) { return r.sample(tt); }, t, 1e-5, scale);
  }
  // theta_d .. jerk continuous across every join of the sequence.
  for (double tj : {0.5, 2.0, 2.5, 4.0, 4.5}) {
    const ReferenceSample l = r.sample(tj - 1e-9), rr = r.sample(tj + 1e-9);
    EXPECT_NEAR(l.theta_rad, rr.theta_rad, 1e-12) << tj;
    EXPECT_NEAR(l.dtheta_rad_s, rr.dtheta_rad_s, 1e-12) << tj;
    EXPECT_NEAR(l.ddtheta_rad_s2, rr.ddtheta_rad_s2, 1e-8) << tj;
    EXPECT_NEAR(l.d3theta_rad_s3, rr.d3theta_rad_s3, 1e-5) << tj;
  }
}

TEST(Reference, ChirpHandValuesAndDerivatives) {
  Reference r{};
  r.type = ReferenceType::kChirp;
  r.offset_rad = 0.05;
  r.chirp = {0.2, 0.5, 12.0, 20.0};  // k = 11.5 / 20 = 0.575 rad/s^2
  const double a = 0.2, w0 = 0.5, k = 0.575;
  const ReferenceSample s0 = r.sample(0.0);
  EXPECT_NEAR(s0.theta_rad, 0.05, 1e-15);
  EXPECT_NEAR(s0.dtheta_rad_s, a * w0, 1e-15);
  EXPECT_NEAR(s0.ddtheta_rad_s2, a * k, 1e-15);
  EXPECT_NEAR(s0.d3theta_rad_s3, -a * w0 * w0 * w0, 1e-15);
  // At t = 10 s: phi = 0.5*10 + 0.575*100/2 = 33.75 rad, w = 6.25 rad/s.
  const ReferenceSample s10 = r.sample(10.0);
  EXPECT_NEAR(s10.theta_rad, 0.05 + a * std::sin(33.75), 1e-13);
  EXPECT_NEAR(s10.dtheta_rad_s, a * 6.25 * std::cos(33.75), 1e-12);
  for (double t : {0.0, 1.0, 7.3, 15.0, 19.9, 20.5, 25.0}) {
    const double w = t < 20.0 ? w0 + k * t : 12.0;
    const double scale[3] = {a * w * w + 1.0, a * w * w * w + 1.0, a * w * w * w * w + 1.0};
    expectDerivativesMatch([&](double tt) { return r.sample(tt); }, t, 1e-5, scale);
  }
  // Phase and rate continuous where the sweep ends.
  EXPECT_NEAR(r.sample(20.0 - 1e-9).theta_rad, r.sample(20.0 + 1e-9).theta_rad, 1e-8);
  EXPECT_NEAR(r.sample(20.0 - 1e-9).dtheta_rad_s, r.sample(20.0 + 1e-9).dtheta_rad_s, 1e-7);
}

TEST(Disturbance, DefaultIsThePaperTorqueBitForBit) {
  const SeaDisturbance d{};
  DisturbanceGenerator g(d);
  for (double t : {0.0, 0.7, 5.5}) {
    EXPECT_EQ(d.torque(t), 30.0 + 10.0 * std::sin(1.5707963267948966 * t));
    EXPECT_EQ(g.torque(t), d.torque(t));
  }
}

TEST(Disturbance, SinesAndStepByHand) {
  SeaDisturbance d{};
  d.sine2 = {3.0, 2.0, 0.5};
  d.sine3 = {1.0, 5.0, -1.0};
  d.step_time_s = 2.0;
  d.step_Nm = 7.0;
  // t = 1: 30 + 10 sin(pi/2) + 3 sin(2.5) + sin(4); no step yet.
  EXPECT_NEAR(d.torque(1.0), 40.0 + 3.0 * std::sin(2.5) + std::sin(4.0), 1e-13);
  // t = 2: 30 + 10 sin(pi) + 3 sin(4.5) + sin(9) + 7.
  EXPECT_NEAR(d.torque(2.0), 37.0 + 3.0 * std::sin(4.5) + std::sin(9.0), 1e-13);
  EXPECT_NEAR(d.torque(2.0) - d.torque(2.0 - 1e-12), 7.0, 1e-9);
}

TEST(BandLimitedNoise, TransitionIsTheMatrixExponential) {
  const double wc = 2.0;
  // Semigroup: Phi(0.1) Phi(0.2) = Phi(0.3); Phi(0) = I.
  const auto a = BandLimitedNoise::transition(wc, 0.1);
  const auto b = BandLimitedNoise::transition(wc, 0.2);
  const auto c = BandLimitedNoise::transition(wc, 0.3);
  EXPECT_NEAR(a[0] * b[0] + a[1] * b[2], c[0], 1e-15);
  EXPECT_NEAR(a[0] * b[1] + a[1] * b[3], c[1], 1e-15);
  EXPECT_NEAR(a[2] * b[0] + a[3] * b[2], c[2], 1e-15);
  EXPECT_NEAR(a[2] * b[1] + a[3] * b[3], c[3], 1e-15);
  const auto z = BandLimitedNoise::transition(wc, 0.0);
  EXPECT_EQ(z[0], 1.0);
  EXPECT_EQ(z[1], 0.0);
  // dPhi/dt at 0 = A = [0 1; -wc^2 -sqrt(2) wc] (central difference on exp(A t)).
  const double h = 1e-6;
  const auto p = BandLimitedNoise::transition(wc, h);
  const auto m = BandLimitedNoise::transition(wc, -h);
  EXPECT_NEAR((p[0] - m[0]) / (2 * h), 0.0, 1e-8);
  EXPECT_NEAR((p[1] - m[1]) / (2 * h), 1.0, 1e-8);
  EXPECT_NEAR((p[2] - m[2]) / (2 * h), -wc * wc, 1e-8);
  EXPECT_NEAR((p[3] - m[3]) / (2 * h), -std::sqrt(2.0) * wc, 1e-8);
}

TEST(BandLimitedNoise, StationaryVarianceAndAutocorrelation) {
  // E[y^2] = sigma^2 and E[y_{j+k} y_j] = (Phi^k)_11 sigma^2 = Phi(k dt)_11 sigma^2.
  const double sigma = 5.0, wc = 1.0;
  for (double dt : {0.1, 0.5}) {
    BandLimitedNoise n(sigma, wc, dt, 3);
    const long count = static_cast<long>(40000.0 / dt);  // ~6000 correlation times
    const long lag = static_cast<long>(std::lround(1.5 / dt));
    std::vector<double> y(static_cast<std::size_t>(count));
    for (long j = 0; j < count; ++j) y[static_cast<std::size_t>(j)] = n.sample(j);
    double mean = 0.0, var = 0.0, cov = 0.0;
    for (long j = 0; j < count; ++j) mean += y[static_cast<std::size_t>(j)];
    mean /= static_cast<double>(count);
    for (long j = 0; j < count; ++j) var += std::pow(y[static_cast<std::size_t>(j)], 2);
    var /= static_cast<double>(count);
    for (long j = 0; j + lag < count; ++j)
      cov += y[static_cast<std::size_t>(j)] * y[static_cast<std::size_t>(j + lag)];
    cov /= static_cast<double>(count - lag);
    EXPECT_NEAR(mean, 0.0, 0.1 * sigma) << dt;
    EXPECT_NEAR(var / (sigma * sigma), 1.0, 0.06) << dt;
    const double rho = BandLimitedNoise::transition(wc, static_cast<double>(lag) * dt)[0];
    EXPECT_NEAR(cov / var, rho, 0.04) << dt;  // rho(1.5 s) = 0.47 for wc = 1
  }
}

TEST(BandLimitedNoise, InterpolatesSeedsAndRegenerates) {
  BandLimitedNoise n(2.0, 3.0, 1e-3, 11);
  const double y5 = n.sample(5), y6 = n.sample(6);
  EXPECT_EQ(n.at(5e-3), y5);
  EXPECT_NEAR(n.at(5.5e-3), 0.5 * (y5 + y6), 1e-12);
  // Far ahead, then back to the start: regenerated, same bits.
  const double y3 = n.sample(3);
  n.sample(100000);
  EXPECT_EQ(n.sample(3), y3);
  BandLimitedNoise same(2.0, 3.0, 1e-3, 11), other(2.0, 3.0, 1e-3, 12);
  EXPECT_EQ(same.sample(1000), n.sample(1000));
  EXPECT_NE(other.sample(1000), n.sample(1000));
  // Through the generator: noise on top of the deterministic torque.
  SeaDisturbance d{};
  d.noise_std_Nm = 2.0;
  d.noise_cutoff_rad_s = 3.0;
  d.noise_seed = 11;
  DisturbanceGenerator g(d);
  EXPECT_NEAR(g.torque(5e-3) - d.torque(5e-3), y5, 1e-12);
}

// Random access behind the newest sample: less than the ring's length (8)
// back is read from the ring, more back regenerates the stream. Either way the
// value is the one a fresh generator gives, at every distance around the edge.
TEST(BandLimitedNoise, GoingBackAnyDistanceGivesTheForwardValues) {
  const long n = 40;
  BandLimitedNoise ref(2.0, 3.0, 1e-3, 11);
  std::vector<double> y;
  for (long j = 0; j <= n + 1; ++j) y.push_back(ref.sample(j));
  for (long back = 1; back <= 16; ++back) {
    BandLimitedNoise g(2.0, 3.0, 1e-3, 11);
    (void)g.sample(n);
    EXPECT_EQ(g.sample(n - back), y[static_cast<std::size_t>(n - back)]) << "back " << back;
    EXPECT_EQ(g.sample(n + 1), y[static_cast<std::size_t>(n + 1)]) << "back " << back;
  }
}

// The streams are fixed by their seeds: the disturbance's noise draws from
// SplitMix64(seed ^ 0x6a09e667f3bcc909), the pressure sensor's from
// SplitMix64(seed ^ 0xbb67ae8584caa73b) (the first 64 bits of the fractional
// parts of sqrt 2 and sqrt 3, as in SHA-512's initial values), so one seed
// number gives the two of them unrelated draws, and a published campaign's
// noise is reproducible from its seed alone.
TEST(BandLimitedNoise, StreamsAreTheSaltedSeedsOfTheirSources) {
  const double sigma = 2.0;
  BandLimitedNoise n(sigma, 3.0, 1e-3, 11);
  NormalSource z(11ULL ^ 0x6a09e667f3bcc909ULL);
  EXPECT_EQ(n.sample(0), sigma * z.next());  // y_0 = sigma N_0 (stationary start)
  SensorParams sp{};
  sp.pressure_noise_std_Pa = 1.0;
  sp.pressure_noise_seed = 11;
  SensorModel sensor(sp);
  NormalSource zs(11ULL ^ 0xbb67ae8584caa73bULL);
  const Measurement m = sensor.measure(0.0, PlantState{0.0, 0.0, 0.0, 0.0});
  EXPECT_EQ(m.p_load_Pa, zs.next());
}

// Outside [0, 1] the profile rests at its ends: s = 0 before a move, s = 1
// after it, every derivative 0 (the move never overshoots, whoever calls it).
TEST(Reference, SepticRestsAtItsEndsOutsideTheMove) {
  const auto start = PointToPointReference::septic(0.0);
  const auto end = PointToPointReference::septic(1.0);
  for (double tau : {1.0 + 1e-12, 1.5, 3.0, 20.0}) {
    EXPECT_EQ(PointToPointReference::septic(tau), end) << tau;
  }
  for (double tau : {-1e-12, -0.5, -7.0}) {
    EXPECT_EQ(PointToPointReference::septic(tau), start) << tau;
  }
  EXPECT_EQ(end[0], 1.0);
}
