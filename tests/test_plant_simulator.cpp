// The plant simulator's stepping (PlantSimulator::advance: RK4 written out on
// the state's scalars, the disturbance computed once per distinct stage time,
// the plant's constant products formed once) has the bits of the textbook
// form it replaced: rk4Step on a 4-vector over eqs. 3-7 as printed, the
// disturbance evaluated at every stage. Any reordering of a floating-point
// operation would show here as a differing bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "hydroarc/io/config.hpp"
#include "hydroarc/model/sensors.hpp"
#include "hydroarc/model/signals.hpp"
#include "hydroarc/model/swing_cylinder.hpp"
#include "hydroarc/sim/closed_loop.hpp"
#include "hydroarc/sim/plant_simulator.hpp"
#include "hydroarc/sim/rk4.hpp"

using namespace hydroarc;

namespace {

bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// SwingCylinder::derivative as it was written before its products were
// hoisted (commit 10e0166), for the reference below.
PlantState textbookDerivative(const SwingCylinder& plant, const PlantState& x, double u_V,
                              double tau_d_Nm) {
  const SwingCylinderParams& p = plant.params();
  const double u = std::isnan(u_V) ? 0.0 : std::clamp(u_V, -p.u_max_V, p.u_max_V);
  const bool has_lag = p.valve_time_constant_s > 0.0;
  const double spool = has_lag ? x.spool_V : u;
  PlantState dx;
  dx.theta_rad = x.omega_rad_s;
  const double torque = p.torque_arm_m * p.ram_area_m2 * x.p_load_Pa -
                        p.viscous_Nms_per_rad * x.omega_rad_s + tau_d_Nm;
  if (!plant.hasArmEffects()) {
    dx.omega_rad_s = torque / p.inertia_kgm2;
  } else {
    const double w = x.omega_rad_s;
    dx.omega_rad_s = (torque + plant.gravityTorque(x.theta_rad) + plant.dragTorque(w) -
                      0.5 * plant.inertiaSlope(x.theta_rad) * w * w) /
                     plant.inertiaAt(x.theta_rad);
  }
  const double sgn = (spool > 0.0) ? 1.0 : ((spool < 0.0) ? -1.0 : 0.0);
  const double drop = std::max(p.supply_pressure_Pa - sgn * x.p_load_Pa, 0.0);
  const double q = p.valve_gain * spool * std::sqrt(drop);
  dx.p_load_Pa = 4.0 * p.bulk_modulus_Pa / p.total_volume_m3 *
                 (-p.ram_area_m2 * p.displacement_per_rad_m * x.omega_rad_s -
                  p.leakage_m3_per_sPa * x.p_load_Pa + q);
  dx.spool_V = has_lag ? (u - x.spool_V) / p.valve_time_constant_s : 0.0;
  return dx;
}

// The plant side of a scenario stepped the textbook way.
class TextbookPlant {
 public:
  explicit TextbookPlant(const Scenario& sc)
      : sc_(sc),
        plant_(sc.plant),
        sensors_(sc.sensors),
        noise_(sc.disturbance.noise_std_Nm, sc.disturbance.noise_cutoff_rad_s,
               sc.disturbance.noise_step_s, static_cast<std::uint64_t>(sc.disturbance.noise_seed)),
        delay_(sc.simulation.computation_delay_samples),
        substeps_(substepsPerSample(sc)) {
    x_ = toVector(sc.initial);
    if (sc.plant.valve_time_constant_s <= 0.0) x_(3) = 0.0;
    meas_ = sensors_.measure(0.0, fromVector(x_));
  }
  double torque(double t) {
    const double tau = sc_.disturbance.torque(t);
    return sc_.disturbance.noise_std_Nm > 0.0 ? tau + noise_.at(t) : tau;
  }
  double advance(double u_V) {
    const double u = delay_.push(u_V);
    const double t0 = static_cast<double>(k_) * sc_.controlPeriod();
    const double h = sc_.controlPeriod() / static_cast<double>(substeps_);
    const auto f = [&](double t, const PlantVector& v) {
      return toVector(textbookDerivative(plant_, fromVector(v), u, torque(t)));
    };
    for (long i = 0; i < substeps_; ++i) x_ = rk4Step(f, t0 + static_cast<double>(i) * h, x_, h);
    ++k_;
    meas_ = sensors_.measure(static_cast<double>(k_) * sc_.controlPeriod(), fromVector(x_));
    return u;
  }
  PlantState state() const { return fromVector(x_); }
  const Measurement& measure() const { return meas_; }
  double sampleTorque() { return torque(static_cast<double>(k_) * sc_.controlPeriod()); }

 private:
  Scenario sc_;
  SwingCylinder plant_;
  SensorModel sensors_;
  BandLimitedNoise noise_;
  CommandDelay delay_;
  PlantVector x_;
  long k_ = 0;
  long substeps_ = 1;
  Measurement meas_{};
};

Scenario suiteScenario(const std::string& file) {
  return loadScenarioFile(std::string(HYDROARC_SOURCE_DIR "/configs/") + file);
}

// Steps both with the same commands (smooth, past the valve's limit, and one
// NaN) and compares every value the simulator gives out, bit for bit.
void expectSameBitsAsTextbook(const Scenario& sc, long samples) {
  PlantSimulator fast(sc);
  TextbookPlant ref(sc);
  long differing = 0;
  for (long k = 0; k < samples; ++k) {
    const double t = static_cast<double>(k) * sc.controlPeriod();
    const double cmd = (k == samples / 2) ? std::nan("") : 2.0 * std::sin(7.0 * t) + 0.1;
    const PlantState a = fast.state(), b = ref.state();
    const Measurement ma = fast.measure(), mb = ref.measure();
    const bool same =
        sameBits(a.theta_rad, b.theta_rad) && sameBits(a.omega_rad_s, b.omega_rad_s) &&
        sameBits(a.p_load_Pa, b.p_load_Pa) && sameBits(a.spool_V, b.spool_V) &&
        sameBits(ma.theta_rad, mb.theta_rad) && sameBits(ma.p_load_Pa, mb.p_load_Pa) &&
        sameBits(fast.disturbanceTorque(), ref.sampleTorque()) &&
        sameBits(fast.advance(cmd), ref.advance(cmd));
    if (!same && differing++ == 0) ADD_FAILURE() << sc.name << ": first difference at sample " << k;
  }
  EXPECT_EQ(differing, 0) << sc.name;
  EXPECT_TRUE(std::isfinite(fast.state().p_load_Pa)) << sc.name;
}

}  // namespace

TEST(PlantSimulator, SteppingHasTheBitsOfTheTextbookRk4) {
  std::vector<Scenario> runs;
  runs.push_back(Scenario{});                                     // the paper's plant
  runs.push_back(suiteScenario("suite/s2_sensors.toml"));         // encoder, noise, delay
  runs.push_back(suiteScenario("suite/s3_underwater_arm.toml"));  // arm effects
  runs.push_back(suiteScenario("suite/s5_disturbances.toml"));    // sines, step, noise
  Scenario lag = suiteScenario("suite/s4_mismatch.toml");         // mismatched plant
  lag.name = "s4 with a spool lag";
  lag.plant.valve_time_constant_s = 2e-3;
  runs.push_back(lag);
  Scenario coarse;  // a control period that is not a whole number of default steps
  coarse.name = "7 substeps";
  coarse.simulation.plant_step_s = 1e-4 / 7.0;
  runs.push_back(coarse);
  for (Scenario& sc : runs) {
    sc.disturbance.step_time_s = std::min(sc.disturbance.step_time_s, 0.05);
    expectSameBitsAsTextbook(sc, 1500);
  }
}

TEST(PlantSimulator, DisturbanceIsAFunctionOfTimeAlone) {
  // What the once-per-time evaluation relies on: asked again, in any order,
  // a time gives the same torque.
  SeaDisturbance d = suiteScenario("suite/s5_disturbances.toml").disturbance;
  DisturbanceGenerator a(d), b(d);
  std::vector<double> ts;
  for (int i = 0; i < 400; ++i) ts.push_back(1e-5 * i * 2.5);
  std::vector<double> first;
  for (double t : ts) first.push_back(a.torque(t));
  for (std::size_t i = 0; i < ts.size(); ++i) {
    EXPECT_TRUE(sameBits(a.torque(ts[i]), first[i]));  // the same generator, asked twice
    EXPECT_TRUE(sameBits(b.torque(ts[i]), first[i]));
    EXPECT_TRUE(sameBits(b.torque(ts[i]), first[i]));
  }
  EXPECT_TRUE(sameBits(a.torque(0.0), first[0]));  // after going back in time
}
