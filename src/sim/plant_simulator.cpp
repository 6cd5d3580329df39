#include "hydroarc/sim/plant_simulator.hpp"

#include "hydroarc/sim/closed_loop.hpp"
#include "hydroarc/sim/rk4.hpp"

namespace hydroarc {
namespace {

// x + a k, element by element.
PlantState axpy(const PlantState& x, double a, const PlantState& k) {
  return PlantState{x.theta_rad + a * k.theta_rad, x.omega_rad_s + a * k.omega_rad_s,
                    x.p_load_Pa + a * k.p_load_Pa, x.spool_V + a * k.spool_V};
}

// x + (h/6) (k1 + 2 k2 + 2 k3 + k4), element by element, summed in this order.
double rk4Sum(double x, double w, double k1, double k2, double k3, double k4) {
  return x + w * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// What the sensors, the logs and the metrics see of the two-chamber plant.
PlantState projectServo(const ServoVector& x) {
  using namespace servo_index;
  return PlantState{x(kTheta), x(kOmega), x(kPa) - x(kPb), x(kSpool)};
}

}  // namespace

PlantSimulator::PlantSimulator(const Scenario& sc)
    : sc_(sc),
      plant_(sc.plant),
      servo_(sc.plant, sc.servo),
      two_chamber_(sc.servo.twoChamber()),
      sensors_(sc.sensors),
      sensor_a_(sc.sensors.chamber_a, kChamberAStream),
      sensor_b_(sc.sensors.chamber_b, kChamberBStream),
      disturbance_(sc.disturbance),
      delay_(sc.simulation.computation_delay_samples),
      substeps_(substepsPerSample(sc)) {
  reset();
}

void PlantSimulator::reset() {
  k_ = 0;
  x_ = sc_.initial;
  if (sc_.plant.valve_time_constant_s <= 0.0) x_.spool_V = 0.0;  // no spool state without a lag
  if (two_chamber_) {
    xs_ = servo_.initialState(x_.theta_rad, x_.omega_rad_s, x_.p_load_Pa, sc_.initial.spool_V);
    x_ = projectServo(xs_);
  }
  sensors_ = SensorModel(sc_.sensors);
  sensor_a_ = ChamberPressureSensor(sc_.sensors.chamber_a, kChamberAStream);
  sensor_b_ = ChamberPressureSensor(sc_.sensors.chamber_b, kChamberBStream);
  disturbance_ = DisturbanceGenerator(sc_.disturbance);
  delay_ = CommandDelay(sc_.simulation.computation_delay_samples);
  sample();
}

void PlantSimulator::sample() {
  meas_ = sensors_.measure(time(), x_);
  if (two_chamber_) {
    using namespace servo_index;
    meas_.p_A_Pa = sensor_a_.read(xs_(kPa));
    meas_.p_B_Pa = sensor_b_.read(xs_(kPb));
  }
  tau_ = disturbance_.torque(time());
}

SemiStrictTerms PlantSimulator::truth() const {
  const double scale = sc_.controller.nominal.pressure_scale_Pa;
  if (two_chamber_) return servo_.semiStrictTerms(xs_, tau_, scale);
  return plant_.semiStrictTerms(x_, tau_, scale);
}

double PlantSimulator::advance(double u_V) {
  if (two_chamber_) return advanceTwoChamber(u_V);
  const double u = delay_.push(u_V);  // held by the valve over [t, t + T)
  const double t0 = time();
  const double h = sc_.controlPeriod() / static_cast<double>(substeps_);
  const auto f = [&](double t, const PlantState& x) {
    return plant_.derivative(x, u, disturbance_.torque(t));
  };
  // Zero-order hold of the applied command, RK4 at the plant step: rk4Step
  // (sim/rk4.hpp) written out on the state's four scalars, the same operations
  // in the same order (the same bits, tested), without packing a 4-vector
  // between the scalar stages. Stages 2 and 3 share their time, and stage 4
  // often has the bits of the next step's stage 1: the disturbance generator
  // computes a repeated time once.
  for (long i = 0; i < substeps_; ++i) {
    const double t = t0 + static_cast<double>(i) * h;
    const PlantState k1 = f(t, x_);
    const PlantState k2 = f(t + 0.5 * h, axpy(x_, 0.5 * h, k1));
    const PlantState k3 = f(t + 0.5 * h, axpy(x_, 0.5 * h, k2));
    const PlantState k4 = f(t + h, axpy(x_, h, k3));
    const double w = h / 6.0;
    x_ = PlantState{
        rk4Sum(x_.theta_rad, w, k1.theta_rad, k2.theta_rad, k3.theta_rad, k4.theta_rad),
        rk4Sum(x_.omega_rad_s, w, k1.omega_rad_s, k2.omega_rad_s, k3.omega_rad_s, k4.omega_rad_s),
        rk4Sum(x_.p_load_Pa, w, k1.p_load_Pa, k2.p_load_Pa, k3.p_load_Pa, k4.p_load_Pa),
        rk4Sum(x_.spool_V, w, k1.spool_V, k2.spool_V, k3.spool_V, k4.spool_V)};
  }
  ++k_;
  sample();
  return u;
}

// Out of line, so that the load-pressure loop above is compiled as before.
[[gnu::noinline]] double PlantSimulator::advanceTwoChamber(double u_V) {
  const double u = delay_.push(u_V);  // held by the valve over [t, t + T)
  const double t0 = time();
  const double h = sc_.controlPeriod() / static_cast<double>(substeps_);
  // rk4Step(f) of sim/rk4.hpp with f = servo_.derivative, bit for bit (tested): the stage
  // times are rk4Step's (t, t + h/2 twice, t + h) and the torque a function of time alone.
  for (long i = 0; i < substeps_; ++i) {
    const double t = t0 + static_cast<double>(i) * h;
    ServoPlant::StageTorques tau;
    tau.start = disturbance_.torque(t);
    tau.mid = disturbance_.torque(t + 0.5 * h);
    tau.end = disturbance_.torque(t + h);
    xs_ = servo_.rk4Step(xs_, u, h, tau);
  }
  x_ = projectServo(xs_);
  ++k_;
  sample();
  return u;
}

}  // namespace hydroarc
