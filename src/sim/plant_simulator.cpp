#include "hydroarc/sim/plant_simulator.hpp"

#include "hydroarc/sim/closed_loop.hpp"
#include "hydroarc/sim/rk4.hpp"

namespace hydroarc {

PlantSimulator::PlantSimulator(const Scenario& sc)
    : sc_(sc), plant_(sc.plant), substeps_(substepsPerSample(sc.simulation)) {
  reset();
}

void PlantSimulator::reset() {
  k_ = 0;
  x_ = Vec4(sc_.initial.theta_rad, sc_.initial.omega_rad_s, sc_.initial.p_load_Pa,
            sc_.plant.valve_time_constant_s > 0.0 ? sc_.initial.spool_V : 0.0);
}

PlantState PlantSimulator::state() const {
  return PlantState{x_(0), x_(1), x_(2), x_(3)};
}

Measurement PlantSimulator::measure() const {
  return Measurement{time(), x_(0), x_(2)};
}

SemiStrictTerms PlantSimulator::truth() const {
  return plant_.semiStrictTerms(state(), sc_.disturbance.torque(time()),
                                sc_.controller.pressure_scale_Pa);
}

void PlantSimulator::advance(double u_V) {
  const double t0 = time();
  const double h = sc_.simulation.control_period_s / static_cast<double>(substeps_);
  const auto f = [&](double t, const Vec4& v) {
    const PlantState d =
        plant_.derivative(PlantState{v(0), v(1), v(2), v(3)}, u_V, sc_.disturbance.torque(t));
    return Vec4(d.theta_rad, d.omega_rad_s, d.p_load_Pa, d.spool_V);
  };
  for (long i = 0; i < substeps_; ++i) x_ = rk4Step(f, t0 + static_cast<double>(i) * h, x_, h);
  ++k_;
}

}  // namespace hydroarc
