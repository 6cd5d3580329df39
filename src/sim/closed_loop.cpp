#include "hydroarc/sim/closed_loop.hpp"

#include <cmath>
#include <csignal>
#include <string>

#include "hydroarc/sim/metrics.hpp"
#include "hydroarc/sim/plant_simulator.hpp"

namespace hydroarc {

long sampleCount(const Scenario& sc) {
  return std::lround(sc.simulation.duration_s / sc.controlPeriod());
}

long substepsPerSample(const Scenario& sc) {
  return std::lround(sc.controlPeriod() / sc.simulation.plant_step_s);
}

Recording simulate(const Scenario& sc, Controller& controller, TrueRateInput* true_rate) {
  Recording rec;
  rec.rows.reserve(static_cast<std::size_t>(sampleCount(sc)));
  simulate(
      sc, controller, [&rec](const Row& row) { rec.rows.push_back(row); }, true_rate);
  return rec;
}

namespace {

// The one closed loop behind simulate() and simulateSummary(). Per sample: the
// sensors' reading, the reference, the controller's step, then the plant over
// one period. `out.beforeAdvance` sees the plant and the controller at the
// sample (what a full row logs besides the loop's own values) and
// `out.sample` the sample's values once the command is applied; both are
// inlined, so a summary-only run computes nothing it does not keep.
template <class Out>
void closedLoop(const Scenario& sc, Controller& controller, TrueRateInput* true_rate, Out& out,
                const StopToken& stop) {
  // Sensors, disturbance noise and command delay live in the plant simulator,
  // between plant and controller; with their defaults they pass the paper's
  // values through.
  PlantSimulator plant(sc);
  const long n = sampleCount(sc);
  for (long k = 0; k < n; ++k) {
    // Outside the controller's step (which never throws): a stop asked for
    // from outside ends the run here, within kStopCheckSamples samples.
    if (k % kStopCheckSamples == 0) stop.throwIfRequested();
    // Time from the sample index, not accumulated: no drift, same bits every run.
    const double t = plant.time();
    const PlantState xs = plant.state();
    const Measurement meas = plant.measure();
    if (k == 0) controller.reset(meas);
    const ReferenceSample ref = sc.reference.sample(t);
    // Upper-bound path only (nnarc_state): the true rate, never in Measurement.
    if (true_rate != nullptr) true_rate->setTrueRate(t, xs.omega_rad_s);
    const ValveCommand cmd = controller.step(meas, ref);
    out.beforeAdvance(plant, controller);
    const double u = plant.advance(cmd.u_V);  // the command the valve held over [t, t + T)
    out.sample(t, xs, meas, ref, cmd, u);
  }
}

// Builds the full row of every sample and hands it to a RowSink.
class RowOut {
 public:
  explicit RowOut(const RowSink& sink) : sink_(sink) {}
  void beforeAdvance(const PlantSimulator& plant, const Controller& controller) {
    est_ = controller.estimates();
    tau_ = plant.disturbanceTorque();
    truth_ = plant.truth();
  }
  void sample(double t, const PlantState& xs, const Measurement& meas, const ReferenceSample& ref,
              const ValveCommand& cmd, double u) {
    Row row{};
    row[kColT] = t;
    row[kColThetaRef] = ref.theta_rad;
    row[kColTheta] = xs.theta_rad;
    row[kColOmega] = xs.omega_rad_s;
    row[kColOmegaHat] = est_.omega_hat;
    row[kColPLoad] = xs.p_load_Pa;
    row[kColU] = cmd.u_V;
    row[kColUUnsat] = cmd.u_unsat_V;
    row[kColF2] = truth_.f2;
    row[kColD2] = truth_.d2;
    row[kColF2Hat] = est_.f2_hat;
    row[kColB2] = truth_.b2;
    row[kColB2Hat] = est_.b2_hat;
    row[kColF3] = truth_.f3;
    row[kColF3Hat] = est_.f3_hat;
    row[kColB3] = truth_.b3;
    row[kColB3Hat] = est_.b3_hat;
    row[kColStatus] = static_cast<double>(cmd.status);
    row[kColThetaMeas] = meas.theta_rad;
    row[kColPLoadMeas] = meas.p_load_Pa;
    row[kColUApplied] = u;
    row[kColTauD] = tau_;
    sink_(row);
  }

 private:
  const RowSink& sink_;
  ControllerEstimates est_{};
  double tau_ = 0.0;
  SemiStrictTerms truth_{};
};

// Streams the columns the summary reads into a SummaryAccumulator; no row.
class SummaryOut {
 public:
  explicit SummaryOut(double window_start_s) : acc_(window_start_s) {}
  void beforeAdvance(const PlantSimulator& /*plant*/, const Controller& /*controller*/) {}
  void sample(double t, const PlantState& xs, const Measurement& /*meas*/,
              const ReferenceSample& ref, const ValveCommand& cmd, double /*u*/) {
    acc_.add(SummarySample{.t = t,
                           .theta_ref = ref.theta_rad,
                           .theta = xs.theta_rad,
                           .omega = xs.omega_rad_s,
                           .p_load = xs.p_load_Pa,
                           .u = cmd.u_V,
                           .status = cmd.status});
  }
  RunSummary finish() const { return acc_.finish(); }

 private:
  SummaryAccumulator acc_;
};

}  // namespace

void simulate(const Scenario& sc, Controller& controller, const RowSink& sink,
              TrueRateInput* true_rate) {
  RowOut out(sink);
  closedLoop(sc, controller, true_rate, out, StopToken{});
}

RunSummary simulateSummary(const Scenario& sc, Controller& controller, TrueRateInput* true_rate,
                           const StopToken& stop) {
  SummaryOut out(sc.simulation.window_start_s);
  closedLoop(sc, controller, true_rate, out, stop);
  return out.finish();
}

Interrupted::Interrupted(int signo)
    : std::runtime_error(std::string("interrupted by ") +
                         (signo == SIGINT    ? "SIGINT"
                          : signo == SIGTERM ? "SIGTERM"
                                             : "signal " + std::to_string(signo))),
      signo_(signo) {}

}  // namespace hydroarc
