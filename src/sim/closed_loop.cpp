#include "hydroarc/sim/closed_loop.hpp"

#include <Eigen/Core>
#include <cmath>

#include "hydroarc/model/sensors.hpp"
#include "hydroarc/model/signals.hpp"
#include "hydroarc/model/swing_cylinder.hpp"
#include "hydroarc/sim/rk4.hpp"

namespace hydroarc {
namespace {

using Vec4 = Eigen::Matrix<double, 4, 1>;

Vec4 toVec(const PlantState& x) {
  return Vec4(x.theta_rad, x.omega_rad_s, x.p_load_Pa, x.spool_V);
}
PlantState fromVec(const Vec4& v) {
  return PlantState{v(0), v(1), v(2), v(3)};
}

}  // namespace

long sampleCount(const SimulationParams& sim) {
  return std::lround(sim.duration_s / sim.control_period_s);
}

long substepsPerSample(const SimulationParams& sim) {
  return std::lround(sim.control_period_s / sim.plant_step_s);
}

Recording simulate(const Scenario& sc, Controller& controller, TrueRateInput* true_rate) {
  Recording rec;
  rec.rows.reserve(static_cast<std::size_t>(sampleCount(sc.simulation)));
  simulate(
      sc, controller, [&rec](const Row& row) { rec.rows.push_back(row); }, true_rate);
  return rec;
}

void simulate(const Scenario& sc, Controller& controller, const RowSink& sink,
              TrueRateInput* true_rate) {
  const SwingCylinder plant(sc.plant);
  const long n = sampleCount(sc.simulation);
  const long m = substepsPerSample(sc.simulation);
  const double T = sc.simulation.control_period_s;
  const double h = T / static_cast<double>(m);
  const double scale = sc.controller.pressure_scale_Pa;

  Vec4 x = toVec(sc.initial);
  if (sc.plant.valve_time_constant_s <= 0.0) x(3) = 0.0;

  // Sensors, disturbance noise and command delay sit between plant and
  // controller; with their defaults they pass the paper's values through.
  SensorModel sensors(sc.sensors);
  DisturbanceGenerator disturbance(sc.disturbance);
  CommandDelay delay(sc.simulation.computation_delay_samples);

  const auto rhs = [&](double t, const Vec4& v, double u) {
    return toVec(plant.derivative(fromVec(v), u, disturbance.torque(t)));
  };

  for (long k = 0; k < n; ++k) {
    // Time from the sample index, not accumulated: no drift, same bits every run.
    const double t = static_cast<double>(k) * T;
    const PlantState xs = fromVec(x);
    const Measurement meas = sensors.measure(t, xs);
    if (k == 0) controller.reset(meas);
    const ReferenceSample ref = sc.reference.sample(t);
    // Upper-bound path only (nnarc_state): the true rate, never in Measurement.
    if (true_rate != nullptr) true_rate->setTrueRate(t, xs.omega_rad_s);
    const ValveCommand cmd = controller.step(meas, ref);
    const ControllerEstimates est = controller.estimates();
    const double tau = disturbance.torque(t);
    const double u = delay.push(cmd.u_V);  // held by the valve over [t, t + T)
    const SemiStrictTerms truth = plant.semiStrictTerms(xs, tau, scale);

    std::array<double, kColumnCount> row{};
    row[kColT] = t;
    row[kColThetaRef] = ref.theta;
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

    // Zero-order hold of the applied command over [t, t + T).
    for (long i = 0; i < m; ++i) {
      const double ti = t + static_cast<double>(i) * h;
      x = rk4Step([&](double tt, const Vec4& v) { return rhs(tt, v, u); }, ti, x, h);
    }
  }
}

}  // namespace hydroarc
