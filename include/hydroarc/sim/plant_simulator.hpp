#pragma once
// The plant side of a scenario as a stepping object: the swing cylinder, its
// disturbance and its reference, integrated with RK4 over one control period
// at a time with the command held. Used by the C API and the Python bindings
// to run a controller against the plant in a user's own loop.

#include <Eigen/Core>

#include "hydroarc/control/types.hpp"
#include "hydroarc/model/swing_cylinder.hpp"
#include "hydroarc/sim/scenario.hpp"

namespace hydroarc {

class PlantSimulator {
 public:
  explicit PlantSimulator(const Scenario& sc);

  /// Current time and the (ideal) sensors' reading.
  double time() const { return static_cast<double>(k_) * sc_.simulation.control_period_s; }
  Measurement measure() const;
  ReferenceSample reference() const { return sc_.reference.sample(time()); }
  PlantState state() const;
  SemiStrictTerms truth() const;

  /// Holds u_V for one control period.
  void advance(double u_V);
  void reset();

 private:
  using Vec4 = Eigen::Matrix<double, 4, 1>;
  Scenario sc_;
  SwingCylinder plant_;
  Vec4 x_;
  long k_ = 0;
  long substeps_ = 1;
};

}  // namespace hydroarc
