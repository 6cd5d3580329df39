// The guarded step written once (control/controller.hpp), tested on a probe
// controller whose law is a given raw command: the guard, the safe state, the
// limit, the status bits and the conditional-integration rule of adaptation
// are the base's, whatever the law.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "hydroarc/control/arc.hpp"
#include "hydroarc/control/controller.hpp"
#include "hydroarc/control/nnarc.hpp"
#include "hydroarc/control/pid.hpp"
#include "hydroarc/io/config.hpp"

using namespace hydroarc;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class ProbeController final : public Controller {
 public:
  ProbeController(const NominalModel& n, bool adaptive) : Controller(n, adaptive) {}
  ControllerEstimates estimates() const override { return {}; }

  double raw_V = 0.0;  ///< what the law answers
  bool learning = true;
  int resets = 0, reinits = 0, safe = 0, safe_recovering = 0, laws = 0, adapts = 0;
  double last_dt = 0.0;

 private:
  void doReset(const Measurement&) noexcept override { ++resets; }
  void doReinit(const Measurement&) noexcept override { ++reinits; }
  void doSafeSample(const Measurement&, double, bool recovering) noexcept override {
    ++safe;
    if (recovering) ++safe_recovering;
  }
  double doStep(const Measurement&, const ReferenceSample&, double dt_s) noexcept override {
    ++laws;
    last_dt = dt_s;
    return raw_V;
  }
  bool doAdapt(double) noexcept override {
    ++adapts;
    return learning;
  }
};

Measurement at(int k, double theta = 0.1) {
  return Measurement{.t_s = k * 1e-4, .theta_rad = theta, .p_load_Pa = 1e6 + k};
}

}  // namespace

TEST(GuardedStep, ResetsOnceFromTheFirstMeasurementThenRunsTheLaw) {
  ProbeController c(NominalModel{}, true);
  c.raw_V = 0.2;
  const ValveCommand cmd = c.step(at(0), ReferenceSample{});
  EXPECT_EQ(c.resets, 1);
  EXPECT_EQ(c.laws, 1);
  EXPECT_EQ(c.adapts, 1);
  EXPECT_DOUBLE_EQ(c.last_dt, 1e-4);  // the period on the first sample
  EXPECT_EQ(cmd.u_V, 0.2);
  EXPECT_EQ(cmd.u_unsat_V, 0.2);
  EXPECT_EQ(cmd.status, 0u);
  c.step(at(1), ReferenceSample{});
  EXPECT_EQ(c.resets, 1);
}

TEST(GuardedStep, SaturationLimitsTheCommandAndFreezesAdaptation) {
  ProbeController c(NominalModel{}, true);
  c.raw_V = 7.0;
  const ValveCommand cmd = c.step(at(0), ReferenceSample{});
  EXPECT_EQ(cmd.u_V, 1.5);
  EXPECT_EQ(cmd.u_unsat_V, 7.0);
  EXPECT_TRUE(cmd.status & kStatusSaturated);
  EXPECT_TRUE(cmd.status & kStatusAdaptationFrozen);
  EXPECT_EQ(c.adapts, 0);  // the loop is open at the limit: nothing learns
}

TEST(GuardedStep, NonFiniteCommandGivesZeroVoltsAndNoLearning) {
  ProbeController c(NominalModel{}, true);
  c.raw_V = kNaN;
  const ValveCommand cmd = c.step(at(0), ReferenceSample{});
  EXPECT_EQ(cmd.u_V, 0.0);
  EXPECT_TRUE(cmd.status & kStatusNonFiniteCommand);
  EXPECT_TRUE(cmd.status & kStatusAdaptationFrozen);
  EXPECT_EQ(c.adapts, 0);
}

TEST(GuardedStep, AdaptationSwitchedOffIsReportedAsFrozen) {
  ProbeController c(NominalModel{}, true);
  c.learning = false;  // doAdapt: nothing moved
  EXPECT_TRUE(c.step(at(0), ReferenceSample{}).status & kStatusAdaptationFrozen);
  ProbeController fixed(NominalModel{}, false);  // a controller that never adapts
  EXPECT_EQ(fixed.step(at(0), ReferenceSample{}).status, 0u);
  EXPECT_EQ(fixed.adapts, 0);
}

TEST(GuardedStep, AFaultCentresTheValveAndRecoveryReinitialisesOnce) {
  NominalModel n;
  n.guard.recover_samples = 5;
  ProbeController c(n, true);
  c.raw_V = 0.3;
  c.step(at(0), ReferenceSample{});
  const ValveCommand fault = c.step(at(1, kNaN), ReferenceSample{});
  EXPECT_EQ(fault.u_V, 0.0);
  EXPECT_TRUE(fault.status & kFaultNonFinite);
  EXPECT_TRUE(fault.status & kStatusSafeState);
  EXPECT_EQ(c.laws, 1);  // the law never saw the bad sample
  int k = 2;
  for (; k < 2 + 4; ++k) {
    const ValveCommand r = c.step(at(k), ReferenceSample{});
    EXPECT_EQ(r.u_V, 0.0);
    EXPECT_TRUE(r.status & kStatusRecovering);
  }
  EXPECT_EQ(c.reinits, 1);
  EXPECT_EQ(c.safe_recovering, 4);
  EXPECT_EQ(c.laws, 1);
  const ValveCommand back = c.step(at(k), ReferenceSample{});  // the 5th good sample
  EXPECT_EQ(back.u_V, 0.3);
  EXPECT_EQ(c.laws, 2);
  EXPECT_EQ(c.reinits, 1);
}

// One validation path: a library user's constructor and the loader reject the
// same value with the same error (key, value, allowed).
TEST(OneValidationPath, ConstructorsAndTheLoaderGiveTheSameMessage) {
  const auto loaderError = [](const std::string& set) {
    Scenario sc;
    try {
      applyOverride(sc, set);
      validate(sc);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const auto ctorError = [](auto make) {
    try {
      make();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  PidParams pid;
  pid.kd = -1.0;
  EXPECT_EQ(ctorError([&] { PidController c(pid); }), loaderError("pid.kd=-1"));
  NnarcParams nn;
  nn.lambda = 0.0;
  EXPECT_EQ(ctorError([&] { NnarcController c(nn); }), loaderError("nnarc.lambda=0"));
  NominalModel n;
  n.observer.epsilon_s = 2.0;
  EXPECT_EQ(ctorError([&] { ArcController c(n); }), loaderError("observer.epsilon_s=2"));
  n = NominalModel{};
  n.guard.recover_samples = 0;
  EXPECT_EQ(ctorError([&] { PidController c(n); }),
            loaderError("controller.guard.recover_samples=0"));
  ArcParams arc;
  arc.damping.initial = -1.0;  // a relation: below arc.damping.min
  Scenario sc;
  sc.controller.arc.damping.initial = -1.0;
  std::string loader;
  try {
    validate(sc);
  } catch (const ConfigError& e) {
    loader = e.what();
  }
  EXPECT_EQ(ctorError([&] { ArcController c(arc); }), loader);
  EXPECT_NE(loader.find("arc.damping.initial"), std::string::npos) << loader;
}
