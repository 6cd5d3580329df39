#pragma once
// The plant side of a scenario as a stepping object: the swing cylinder, its
// disturbance (deterministic and seeded parts), its sensors and the command
// delay, integrated with RK4 over one control period at a time with the
// applied command held. The closed loop (simulate()) is built on it, and so
// are the C API and the Python bindings, so a user's own loop sees exactly the
// plant the CLI runs.

#include "hydroarc/interface/types.hpp"
#include "hydroarc/model/sensors.hpp"
#include "hydroarc/model/servo/servo_plant.hpp"
#include "hydroarc/model/signals.hpp"
#include "hydroarc/model/swing_cylinder.hpp"
#include "hydroarc/sim/scenario.hpp"

namespace hydroarc {

class PlantSimulator {
 public:
  explicit PlantSimulator(const Scenario& sc);

  double time() const { return static_cast<double>(k_) * sc_.controlPeriod(); }
  /// What the sensors report at the current sample (taken once per sample).
  const Measurement& measure() const { return meas_; }
  ReferenceSample reference() const { return sc_.reference.sample(time()); }
  /// With plant.model = two_chamber: theta, w, p_A - p_B and the spool.
  PlantState state() const { return x_; }
  /// The two-chamber plant's full state (zero with the load-pressure plant).
  const ServoVector& servoState() const { return xs_; }
  /// Disturbance torque at the current sample [N m] (logging only).
  double disturbanceTorque() const { return tau_; }
  /// True terms of eq. 10 at the current sample (logging only); on the two-chamber plant
  /// those of its load-pressure equivalent (ServoPlant::semiStrictTerms, docs/plant.md).
  SemiStrictTerms truth() const;

  /// Passes the controller's command through the computation delay and holds
  /// the delayed command over one period; returns the command applied [V].
  double advance(double u_V);
  void reset();

 private:
  void sample();                         // sensors and disturbance at the current time
  double advanceTwoChamber(double u_V);  // advance() for plant.model = two_chamber

  Scenario sc_;
  SwingCylinder plant_;
  ServoPlant servo_;
  bool two_chamber_ = false;
  ServoVector xs_ = ServoVector::Zero();
  SensorModel sensors_;
  ChamberPressureSensor sensor_a_;
  ChamberPressureSensor sensor_b_;
  DisturbanceGenerator disturbance_;
  CommandDelay delay_;
  PlantState x_;
  long k_ = 0;
  long substeps_ = 1;
  Measurement meas_{};
  double tau_ = 0.0;
};

}  // namespace hydroarc
