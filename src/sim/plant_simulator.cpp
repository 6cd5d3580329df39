#include "hydroarc/sim/plant_simulator.hpp"

#include "hydroarc/sim/closed_loop.hpp"
#include "hydroarc/sim/rk4.hpp"

namespace hydroarc {

PlantSimulator::PlantSimulator(const Scenario& sc)
    : sc_(sc),
      plant_(sc.plant),
      sensors_(sc.sensors),
      disturbance_(sc.disturbance),
      delay_(sc.simulation.computation_delay_samples),
      substeps_(substepsPerSample(sc)) {
  reset();
}

void PlantSimulator::reset() {
  k_ = 0;
  x_ = toVector(sc_.initial);
  if (sc_.plant.valve_time_constant_s <= 0.0) x_(3) = 0.0;  // no spool state without a lag
  sensors_ = SensorModel(sc_.sensors);
  disturbance_ = DisturbanceGenerator(sc_.disturbance);
  delay_ = CommandDelay(sc_.simulation.computation_delay_samples);
  sample();
}

void PlantSimulator::sample() {
  meas_ = sensors_.measure(time(), state());
  tau_ = disturbance_.torque(time());
}

SemiStrictTerms PlantSimulator::truth() const {
  return plant_.semiStrictTerms(state(), tau_, sc_.controller.nominal.pressure_scale_Pa);
}

double PlantSimulator::advance(double u_V) {
  const double u = delay_.push(u_V);  // held by the valve over [t, t + T)
  const double t0 = time();
  const double h = sc_.controlPeriod() / static_cast<double>(substeps_);
  const auto f = [&](double t, const PlantVector& v) {
    return toVector(plant_.derivative(fromVector(v), u, disturbance_.torque(t)));
  };
  // Zero-order hold of the applied command, RK4 at the plant step.
  for (long i = 0; i < substeps_; ++i) x_ = rk4Step(f, t0 + static_cast<double>(i) * h, x_, h);
  ++k_;
  sample();
  return u;
}

}  // namespace hydroarc
