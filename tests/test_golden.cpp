// The paper run's summary against the reference values of
// ../shared/ref/paper-summary.json (copied here), so that a dropped term
// anywhere on its path (plant, RK4, observer, networks, law, metrics) fails in
// seconds: bit for bit where the reference was made (GCC 12, glibc 2.36 with
// its FMA/AVX2 variants of exp and sin, x86-64), and within kRelTol elsewhere.
//
// kRelTol is measured, not guessed: the same binary with glibc's non-FMA
// variants (GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA, the CTest
// golden.paper_without_fma) moves the RMS by 3e-13 and the max error by 3.9e-12
// relative; the smallest fault the mutation bench found on this path (a dropped
// term of d(alpha2)/dt) moves it by 5e-10 (docs/tests.md).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hydroarc/sim/controller_factory.hpp"
#include "hydroarc/sim/metrics.hpp"
#include "hydroarc/sim/scenario.hpp"

#if defined(__x86_64__) && defined(__GLIBC__)
#include <gnu/libc-version.h>
#include <sys/platform/x86.h>
#endif

using namespace hydroarc;

namespace {

// ../shared/ref/paper-summary.json
constexpr double kRms = 1.0535615364282854e-05;
constexpr double kMaxError = 1.4304852988755723e-05;
constexpr double kWindowStart = 5.0, kWindowEnd = 9.9999;
constexpr double kMaxAbsU = 0.5531630555164428;
constexpr double kTotalVariation = 0.24398358686053262;
constexpr long kSamples = 100000;
constexpr double kRelTol = 1e-10;

// Whether this build and C library are those the reference was made with (a
// Release build; the sanitizer build, compiled otherwise, takes the tolerance).
bool referencePlatform() {
#if defined(__x86_64__) && defined(__GLIBC__) && defined(__GNUC__) && !defined(__clang__) && \
    __GNUC__ == 12 && defined(NDEBUG) && !defined(__SANITIZE_ADDRESS__)
  return std::string(gnu_get_libc_version()) == "2.36" && CPU_FEATURE_ACTIVE(FMA) &&
         CPU_FEATURE_ACTIVE(AVX2);
#else
  return false;
#endif
}

}  // namespace

TEST(Golden, PaperRunHasTheReferenceSummary) {
  const Scenario sc{};  // the built-in paper scenario, as `hydroarc run` without a file
  const RunSummary s = simulateSummary(sc);
  ASSERT_EQ(s.samples, kSamples);
  ASSERT_EQ(s.non_finite_values, 0);
  EXPECT_EQ(s.window_start_s, kWindowStart);
  EXPECT_DOUBLE_EQ(s.window_end_s, kWindowEnd);
  EXPECT_EQ(s.saturated_fraction, 0.0);
  if (referencePlatform()) {
    // The reference's build: the same bits (EXPECT_EQ on doubles).
    EXPECT_EQ(s.rms_error_rad, kRms);
    EXPECT_EQ(s.max_error_rad, kMaxError);
    EXPECT_EQ(s.max_abs_u_V, kMaxAbsU);
    EXPECT_EQ(s.u_total_variation_V_per_s, kTotalVariation);
  } else {
    RecordProperty("golden", "tolerance");
    EXPECT_NEAR(s.rms_error_rad, kRms, kRelTol * kRms);
    EXPECT_NEAR(s.max_error_rad, kMaxError, kRelTol * kMaxError);
    EXPECT_NEAR(s.max_abs_u_V, kMaxAbsU, kRelTol * kMaxAbsU);
    EXPECT_NEAR(s.u_total_variation_V_per_s, kTotalVariation, kRelTol * kTotalVariation);
  }
}
