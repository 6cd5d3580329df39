#pragma once
// What the two-chamber servo plant's tests (tests/test_servo_*.cpp) share: the
// two-chamber parameters and a scenario with them, RK4 of the plant under a
// command and a torque, a zero input, and the key of a scenario validate() refuses.
#include <functional>
#include <string>

#include "hydroarc/model/servo/servo_plant.hpp"
#include "hydroarc/params/param.hpp"
#include "hydroarc/sim/rk4.hpp"
#include "hydroarc/sim/scenario.hpp"

namespace hydroarc::servo_test {

// The servo plant with plant.model = two_chamber, every other key at its default.
inline ServoPlantParams twoChamber() {
  ServoPlantParams s;
  s.model = PlantModelType::kTwoChamber;
  return s;
}

// RK4 of the plant over n steps of h with command u(t) and torque tau(t).
inline ServoVector run(const ServoPlant& plant, ServoVector x, double h, long n,
                       const std::function<double(double)>& u,
                       const std::function<double(double)>& tau,
                       const std::function<void(double, const ServoVector&)>& each = {}) {
  const auto f = [&](double t, const ServoVector& y) { return plant.derivative(y, u(t), tau(t)); };
  for (long k = 0; k < n; ++k) {
    x = rk4Step(f, static_cast<double>(k) * h, x, h);
    if (each) each(static_cast<double>(k + 1) * h, x);
  }
  return x;
}

inline double zero(double) {
  return 0.0;
}

// The default scenario on the two-chamber plant.
inline Scenario twoChamberScenario() {
  Scenario sc;
  sc.servo = twoChamber();
  return sc;
}

// The key validate() refuses sc for, "" if it accepts it (its message to *message).
inline std::string refusedKey(const Scenario& sc, std::string* message = nullptr) {
  try {
    validate(sc);
  } catch (const ConfigError& e) {
    if (message != nullptr) *message = e.what();
    return e.key();
  }
  return "";
}

}  // namespace hydroarc::servo_test
