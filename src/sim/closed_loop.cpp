#include "hydroarc/sim/closed_loop.hpp"

#include <cmath>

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

void simulate(const Scenario& sc, Controller& controller, const RowSink& sink,
              TrueRateInput* true_rate) {
  // Sensors, disturbance noise and command delay live in the plant simulator,
  // between plant and controller; with their defaults they pass the paper's
  // values through.
  PlantSimulator plant(sc);
  const long n = sampleCount(sc);
  for (long k = 0; k < n; ++k) {
    // Time from the sample index, not accumulated: no drift, same bits every run.
    const double t = plant.time();
    const PlantState xs = plant.state();
    const Measurement meas = plant.measure();
    if (k == 0) controller.reset(meas);
    const ReferenceSample ref = sc.reference.sample(t);
    // Upper-bound path only (nnarc_state): the true rate, never in Measurement.
    if (true_rate != nullptr) true_rate->setTrueRate(t, xs.omega_rad_s);
    const ValveCommand cmd = controller.step(meas, ref);
    const ControllerEstimates est = controller.estimates();
    const double tau = plant.disturbanceTorque();
    const SemiStrictTerms truth = plant.truth();
    const double u = plant.advance(cmd.u_V);  // the command the valve held over [t, t + T)

    Row row{};
    row[kColT] = t;
    row[kColThetaRef] = ref.theta_rad;
    row[kColTheta] = xs.theta_rad;
    row[kColOmega] = xs.omega_rad_s;
    row[kColOmegaHat] = est.omega_hat;
    row[kColPLoad] = xs.p_load_Pa;
    row[kColU] = cmd.u_V;
    row[kColUUnsat] = cmd.u_unsat_V;
    row[kColF2] = truth.f2;
    row[kColD2] = truth.d2;
    row[kColF2Hat] = est.f2_hat;
    row[kColB2] = truth.b2;
    row[kColB2Hat] = est.b2_hat;
    row[kColF3] = truth.f3;
    row[kColF3Hat] = est.f3_hat;
    row[kColB3] = truth.b3;
    row[kColB3Hat] = est.b3_hat;
    row[kColStatus] = static_cast<double>(cmd.status);
    row[kColThetaMeas] = meas.theta_rad;
    row[kColPLoadMeas] = meas.p_load_Pa;
    row[kColUApplied] = u;
    row[kColTauD] = tau;
    sink(row);
  }
}

}  // namespace hydroarc
