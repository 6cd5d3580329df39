// PID baseline: exact outputs for given errors (hand-computed), the nominal
// velocity feed-forward, and conditional-integration anti-windup.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hydroarc/control/pid.hpp"

using namespace hydroarc;

namespace {
PidParams handParams() {
  PidParams p;
  p.nominal.period_s = 1e-3;
  p.nominal.u_max_V = 1.5;
  p.kp = 2.0;
  p.ki = 10.0;
  p.kd = 0.5;
  p.derivative_filter_s = 0.01;
  p.feedforward = false;
  return p;
}
// Steps with error e = theta_d - theta = ref (theta = 0) at the next sample
// time; the pressure reading moves a little, as a real transducer's does (the
// run-time guard takes a bit-identical reading for a frozen sensor).
struct Feeder {
  PidController& c;
  long k = 0;
  ValveCommand operator()(double e, double theta = 0.0) {
    const double t = static_cast<double>(k) * c.nominal().period_s;
    ++k;
    return c.step(Measurement{t, theta, 1e5 + static_cast<double>(k % 7)},
                  ReferenceSample{e, 0.0, 0.0, 0.0});
  }
};
}  // namespace

TEST(Pid, HandComputedOutputs) {
  PidController c(handParams());
  c.reset(Measurement{});
  Feeder stepError{c};
  // k = 1: e = 0.1, no previous error -> d = 0; i = ki T e = 0.001; u = 0.2 + 0.001.
  ValveCommand u = stepError(0.1);
  EXPECT_NEAR(u.u_V, 0.201, 1e-15);
  EXPECT_EQ(u.status, kStatusOk);
  // k = 2: e = 0.2, d = (tau*0 + kd*0.1)/(tau + T) = 0.05/0.011; i = 0.003.
  u = stepError(0.2);
  EXPECT_NEAR(c.signals().derivative, 0.05 / 0.011, 1e-12);
  EXPECT_NEAR(c.signals().integral, 0.003, 1e-15);
  EXPECT_NEAR(u.u_unsat_V, 0.4 + 0.003 + 0.05 / 0.011, 1e-12);
  EXPECT_DOUBLE_EQ(u.u_V, 1.5);
  EXPECT_TRUE(u.status & kStatusSaturated);
  // k = 3: e = 0.2 again: d decays, tau d / (tau + T); the last command was at
  // +limit and e > 0, so the integrator holds at 0.003.
  u = stepError(0.2);
  const double d3 = 0.01 * (0.05 / 0.011) / 0.011;
  EXPECT_TRUE(c.signals().integration_held);
  EXPECT_NEAR(u.u_unsat_V, 0.4 + 0.003 + d3, 1e-12);
  // k = 4: e = -0.05 pulls out of the limit: integrate again.
  u = stepError(-0.05);
  const double d4 = (0.01 * d3 + 0.5 * (-0.25)) / 0.011;
  EXPECT_FALSE(c.signals().integration_held);
  EXPECT_NEAR(c.signals().integral, 0.0025, 1e-15);
  EXPECT_NEAR(u.u_unsat_V, -0.1 + 0.0025 + d4, 1e-12);
  EXPECT_DOUBLE_EQ(u.u_V, -1.5);
}

TEST(Pid, FeedForwardIsNominalFlowThroughTheOrificeLaw) {
  PidParams p;
  p.kp = p.ki = p.kd = 0.0;
  PidController c(p);
  c.reset(Measurement{});
  const double q = p.nominal.displacement_m3_per_rad * 0.5;
  ValveCommand u = c.step(Measurement{0.0, 0.0, 2e6}, ReferenceSample{0.0, 0.5, 0.0, 0.0});
  EXPECT_NEAR(u.u_V, q / (p.nominal.valve_gain * std::sqrt(10e6 - 2e6)), 1e-14);
  // Retracting, the drop is P_s + p_L.
  u = c.step(Measurement{1e-4, 0.0, 2e6}, ReferenceSample{0.0, -0.5, 0.0, 0.0});
  EXPECT_NEAR(u.u_V, -q / (p.nominal.valve_gain * std::sqrt(10e6 + 2e6)), 1e-14);
}

TEST(Pid, AntiWindupHoldsTheIntegratorWhileSaturated) {
  PidParams p = handParams();
  p.kp = 10.0;
  p.ki = 100.0;
  p.kd = 0.0;
  PidController c(p);
  c.reset(Measurement{});
  Feeder stepError{c};
  // A large error saturates from the first step: the integrator takes one step
  // (0.1 V) and then holds, here for 150 samples (the angle does not move: the
  // guard would call the encoder frozen after 200).
  for (int k = 0; k < 150; ++k) EXPECT_DOUBLE_EQ(stepError(1.0).u_V, 1.5);
  EXPECT_NEAR(c.signals().integral, 0.1, 1e-15);
  // A small opposite error leaves the limit at once; a wound-up integrator
  // (100 V, or 1.5 V clamped) would keep the valve open.
  const ValveCommand u = stepError(-0.01);
  EXPECT_FALSE(u.status & kStatusSaturated);
  EXPECT_NEAR(u.u_V, -0.1 + 0.1 - 0.001, 1e-12);
}

TEST(Pid, IntegratorNeverExceedsTheCommandRange) {
  PidParams p = handParams();
  p.kp = 0.0;
  p.kd = 0.0;
  p.ki = 1000.0;  // 1 V per sample at e = 1
  PidController c(p);
  c.reset(Measurement{});
  Feeder stepError{c};
  EXPECT_NEAR(stepError(1.0).u_V, 1.0, 1e-15);
  EXPECT_NEAR(stepError(1.0).u_V, 1.5, 1e-15);  // 2 V clamped to u_max
  EXPECT_NEAR(c.signals().integral, 1.5, 1e-15);
  stepError(1.0);
  EXPECT_TRUE(c.signals().integration_held);
}

TEST(Pid, BadMeasurementCentresTheValveUntilTheGuardRecovers) {
  // The same run-time guard as NNARC: a NaN angle is a fault, the valve is
  // centred, the integrator keeps its value, and control resumes after the
  // guard's recover_samples good samples.
  PidController c(handParams());
  c.reset(Measurement{});
  Feeder stepError{c};
  stepError(0.1);
  const double i = c.signals().integral;
  ValveCommand u = stepError(0.1, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(u.u_V, 0.0);
  EXPECT_TRUE(u.status & kStatusSafeState);
  EXPECT_TRUE(u.status & kFaultNonFinite);
  EXPECT_EQ(c.signals().integral, i);
  const int recover = GuardParams{}.recover_samples;
  for (int k = 1; k < recover; ++k) {
    u = stepError(0.1);
    EXPECT_EQ(u.u_V, 0.0);
    EXPECT_TRUE(u.status & kStatusRecovering);
  }
  u = stepError(0.1);
  EXPECT_FALSE(u.status & kStatusSafeState);
  EXPECT_NEAR(u.u_V, 0.2 + i + 10.0 * 1e-3 * 0.1, 1e-12);  // kp e + i + ki T e, no kick
}

TEST(Pid, RejectsNegativeGains) {
  PidParams p;
  p.kp = -1.0;
  EXPECT_THROW(PidController{p}, std::invalid_argument);
  p = PidParams{};
  p.derivative_filter_s = std::numeric_limits<double>::infinity();
  EXPECT_THROW(PidController{p}, std::invalid_argument);
}
