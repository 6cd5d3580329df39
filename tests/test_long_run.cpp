// One hour of simulated time on the paper scenario (3.6e7 plant steps, 3.6e6
// controller steps), streamed, not stored: the weights stay inside their
// projection bounds throughout and the tracking error does not grow.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "hydroarc/control/nnarc.hpp"
#include "hydroarc/io/config.hpp"
#include "hydroarc/sim/closed_loop.hpp"

using namespace hydroarc;

namespace {
template <class Net>
bool inBounds(const Net& net) {
  for (int j = 0; j < net.neurons(); ++j) {
    const double w = net.weight(j);
    if (!std::isfinite(w) || w < net.params().w_min || w > net.params().w_max) return false;
  }
  return true;
}
}  // namespace

TEST(LongRun, OneHourBoundedWeightsAndNoErrorGrowth) {
  Scenario sc = loadScenarioFile(HYDROARC_SOURCE_DIR "/configs/paper.toml");
  sc.simulation.duration_s = 3600.0;
  NnarcController c(sc.controller.nominal, sc.controller.nnarc);

  constexpr double kWindow = 100.0;  // s
  std::vector<double> sq(36, 0.0), worst(36, 0.0);
  std::vector<long> n(36, 0);
  long non_finite = 0, out_of_bounds = 0, saturated = 0;
  long k = 0;
  simulate(sc, c, [&](const Row& r) {
    const double e = r[kColTheta] - r[kColThetaRef];
    if (!std::isfinite(e) || !std::isfinite(r[kColU])) ++non_finite;
    if (static_cast<unsigned>(r[kColStatus]) & kStatusSaturated) ++saturated;
    const auto w = static_cast<std::size_t>(std::min(35.0, r[kColT] / kWindow));
    if (r[kColT] >= 5.0) {
      sq[w] += e * e;
      worst[w] = std::max(worst[w], std::fabs(e));
      ++n[w];
    }
    // Every 10 s: the weights as the controller holds them right now.
    if (++k % 100000 == 0 && !(inBounds(c.f2Net()) && inBounds(c.b2Net()) && inBounds(c.f3Net()) &&
                               inBounds(c.b3Net()))) {
      ++out_of_bounds;
    }
  });
  EXPECT_EQ(non_finite, 0);
  EXPECT_EQ(out_of_bounds, 0);
  EXPECT_EQ(saturated, 0);
  const double first = std::sqrt(sq[0] / static_cast<double>(n[0]));
  double last = 0.0, peak = 0.0;
  for (std::size_t w = 0; w < 36; ++w) {
    const double rms = std::sqrt(sq[w] / static_cast<double>(n[w]));
    last = rms;
    peak = std::max(peak, worst[w]);
    EXPECT_LE(rms, 3e-5) << "window " << w;
  }
  EXPECT_LE(last, 1.5 * first) << "first " << first << " last " << last;
  EXPECT_LE(peak, 1e-4);
  RecordProperty("first_window_rms_rad", std::to_string(first));
  RecordProperty("last_window_rms_rad", std::to_string(last));
  RecordProperty("peak_error_rad", std::to_string(peak));
  std::printf("one hour: RMS first 100 s %.3e rad, last 100 s %.3e rad, peak %.3e rad\n", first,
              last, peak);
}
