#pragma once
// The scenario's keys: the plant-side values (simulation, reference,
// disturbance, plant, sensors) entry by entry, then the controller's blocks,
// each declared with its own struct (NominalModel, NnarcGains, PidGains,
// ArcGains). The config layer turns this into TOML parsing, --set, the
// resolved config.toml, `hydroarc keys` and docs/parameters.md.

#include <array>
#include <numbers>
#include <string>
#include <string_view>
#include <utility>

#include "hydroarc/params/param.hpp"
#include "hydroarc/sim/scenario.hpp"

namespace hydroarc {

// The choices of controller.type: every kAllControllerTypes entry, by its name.
template <>
struct ChoiceNames<ControllerType> {
  static constexpr auto values = [] {
    std::array<std::pair<ControllerType, std::string_view>, kAllControllerTypes.size()> v{};
    for (std::size_t i = 0; i < v.size(); ++i) {
      v[i] = {kAllControllerTypes[i], controllerName(kAllControllerTypes[i])};
    }
    return v;
  }();
};

template <>
struct ChoiceNames<ReferenceType> {
  static constexpr std::array<std::pair<ReferenceType, std::string_view>, 4> values = {{
      {ReferenceType::kSine, "sine"},
      {ReferenceType::kMultiSine, "multisine"},
      {ReferenceType::kPointToPoint, "point_to_point"},
      {ReferenceType::kChirp, "chirp"},
  }};
};

template <class V>
void Scenario::visitParams(V& v) {
  using P = ParamInfo;
  constexpr double kPi = std::numbers::pi;
  v.field(
      P{"scenario.name", anyValue(), "", "ours", "name of the scenario, copied to the outputs"},
      [](auto& s) -> auto& { return s.name; });
  v.field(
      P{"scenario.profile", anyValue(), "", "ours",
        "name of the tuned profile (a folder of the tuned root, e.g. \"real_10khz\" for "
        "configs/tuned/real_10khz) whose gains compare and campaign give this scenario; its "
        "control period and declared model must still be the scenario's. Empty = the one "
        "profile whose control period and declared model match. Not read by run (--with)"},
      [](auto& s) -> auto& { return s.profile; });
  // simulation (the control period is the controller's: NominalModel)
  v.field(
      P{"simulation.duration_s", above(0.0, 86400.0), "s", "notes", "simulated time"},
      [](auto& s) -> auto& { return s.simulation.duration_s; });
  v.field(
      P{"simulation.plant_step_s", above(0.0, 1e-3), "s", "notes",
        "RK4 step of the plant; T must be a whole multiple of it"},
      [](auto& s) -> auto& { return s.simulation.plant_step_s; });
  v.field(
      P{"simulation.window_start_s", atLeast(0.0), "s", "notes",
        "start of the steady-state window [window_start_s, duration_s] for the metrics"},
      [](auto& s) -> auto& { return s.simulation.window_start_s; });
  v.field(
      P{"simulation.computation_delay_samples", within(0, 100), "", "ours",
        "computation delay N [samples]: the command computed at sample k is applied from "
        "sample k + N, 0 V before (0 = at once, as in the paper)"},
      [](auto& s) -> auto& { return s.simulation.computation_delay_samples; });
  v.field(
      P{"simulation.saturation_limit", within(0.0, 1.0), "", "ours",
        "a run whose command is clipped on more than this fraction of the window's samples "
        "has status saturated (0.1 = 10 %; 1 = never)"},
      [](auto& s) -> auto& { return s.simulation.saturation_limit; });
  // reference
  v.field(
      P{"reference.amplitude_rad", within(0.0, kPi), "rad", "notes",
        "theta_d = offset + amplitude sin(frequency t)"},
      [](auto& s) -> auto& { return s.reference.amplitude_rad; });
  v.field(
      P{"reference.frequency_rad_s", atLeast(0.0, 1000.0), "rad/s", "notes", "reference frequency"},
      [](auto& s) -> auto& { return s.reference.frequency_rad_s; });
  v.field(
      P{"reference.offset_rad", within(-kPi, kPi), "rad", "ours", "reference offset"},
      [](auto& s) -> auto& { return s.reference.offset_rad; });
  v.field(
      P{"reference.type", anyValue(), "", "ours",
        "shape of theta_d: sine (the keys above), multisine, point_to_point (septic moves "
        "with dwell), chirp (linear); all with analytic derivatives up to the third"},
      [](auto& s) -> auto& { return s.reference.type; });
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string p = "reference.multisine.";
    const std::string n = std::to_string(k + 1);
    v.field(
        P{p + "amplitude" + n + "_rad", within(0.0, kPi), "rad", "ours",
          k == 0 ? "multisine: theta_d = offset + sum_i amplitude_i sin(frequency_i t + phase_i)"
                 : "amplitude of multisine component " + n + " (0 = off)"},
        [k](auto& s) -> auto& { return s.reference.multisine.components[k].amplitude; });
    v.field(
        P{p + "frequency" + n + "_rad_s", atLeast(0.0, 1000.0), "rad/s", "ours",
          "frequency of multisine component " + n},
        [k](auto& s) -> auto& { return s.reference.multisine.components[k].frequency_rad_s; });
    v.field(
        P{p + "phase" + n + "_rad", anyValue(), "rad", "ours", "phase of multisine component " + n},
        [k](auto& s) -> auto& { return s.reference.multisine.components[k].phase_rad; });
  }
  v.field(
      P{"reference.point_to_point.angle_a_rad", within(-kPi, kPi), "rad", "ours",
        "point_to_point: first end; theta_d dwells here from t = 0"},
      [](auto& s) -> auto& { return s.reference.point_to_point.angle_a_rad; });
  v.field(
      P{"reference.point_to_point.angle_b_rad", within(-kPi, kPi), "rad", "ours",
        "point_to_point: second end"},
      [](auto& s) -> auto& { return s.reference.point_to_point.angle_b_rad; });
  v.field(
      P{"reference.point_to_point.move_time_s", above(0.0, 1e4), "s", "ours",
        "duration of each move, s(tau) = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7 (jerk "
        "continuous)"},
      [](auto& s) -> auto& { return s.reference.point_to_point.move_time_s; });
  v.field(
      P{"reference.point_to_point.dwell_s", atLeast(0.0, 1e4), "s", "ours",
        "hold at each end; the sequence repeats every 2 (dwell + move)"},
      [](auto& s) -> auto& { return s.reference.point_to_point.dwell_s; });
  v.field(
      P{"reference.chirp.amplitude_rad", within(0.0, kPi), "rad", "ours",
        "chirp: theta_d = offset + amplitude sin(w0 t + (w1 - w0) t^2 / (2 sweep))"},
      [](auto& s) -> auto& { return s.reference.chirp.amplitude_rad; });
  v.field(
      P{"reference.chirp.start_frequency_rad_s", atLeast(0.0, 1000.0), "rad/s", "ours",
        "chirp start frequency w0"},
      [](auto& s) -> auto& { return s.reference.chirp.start_frequency_rad_s; });
  v.field(
      P{"reference.chirp.end_frequency_rad_s", atLeast(0.0, 1000.0), "rad/s", "ours",
        "chirp end frequency w1, reached at sweep_time_s and held afterwards"},
      [](auto& s) -> auto& { return s.reference.chirp.end_frequency_rad_s; });
  v.field(
      P{"reference.chirp.sweep_time_s", above(0.0, 86400.0), "s", "ours",
        "duration of the linear sweep (theta_d'' jumps where it ends: put it at or past the "
        "run's end)"},
      [](auto& s) -> auto& { return s.reference.chirp.sweep_time_s; });
  // disturbance
  v.field(
      P{"disturbance.offset_Nm", within(-1e6, 1e6), "N m", "paper",
        "tau_d = offset + amplitude sin(frequency t)"},
      [](auto& s) -> auto& { return s.disturbance.offset_Nm; });
  v.field(
      P{"disturbance.amplitude_Nm", within(0.0, 1e6), "N m", "paper", "disturbance amplitude"},
      [](auto& s) -> auto& { return s.disturbance.amplitude_Nm; });
  v.field(
      P{"disturbance.frequency_rad_s", atLeast(0.0, 1e4), "rad/s", "paper",
        "disturbance frequency"},
      [](auto& s) -> auto& { return s.disturbance.frequency_rad_s; });
  for (int i = 2; i <= 3; ++i) {
    const std::string p = "disturbance.sine" + std::to_string(i) + "_";
    const auto get = [i](auto& s) -> auto& {
      return i == 2 ? s.disturbance.sine2 : s.disturbance.sine3;
    };
    v.field(
        P{p + "amplitude_Nm", within(0.0, 1e6), "N m", "ours",
          "extra sine: + amplitude sin(frequency t + phase) (0 = off)"},
        [get](auto& s) -> auto& { return get(s).amplitude; });
    v.field(
        P{p + "frequency_rad_s", atLeast(0.0, 1e4), "rad/s", "ours", "frequency of the extra sine"},
        [get](auto& s) -> auto& { return get(s).frequency_rad_s; });
    v.field(
        P{p + "phase_rad", anyValue(), "rad", "ours", "phase of the extra sine"},
        [get](auto& s) -> auto& { return get(s).phase_rad; });
  }
  v.field(
      P{"disturbance.step_time_s", atLeast(0.0), "s", "ours", "time from which the step load acts"},
      [](auto& s) -> auto& { return s.disturbance.step_time_s; });
  v.field(
      P{"disturbance.step_Nm", within(-1e6, 1e6), "N m", "ours",
        "step load added from step_time_s on (0 = off)"},
      [](auto& s) -> auto& { return s.disturbance.step_Nm; });
  v.field(
      P{"disturbance.noise_std_Nm", atLeast(0.0, 1e6), "N m", "ours",
        "band-limited noise: stationary std of white noise through a 2nd-order Butterworth "
        "low-pass (0 = off)"},
      [](auto& s) -> auto& { return s.disturbance.noise_std_Nm; });
  v.field(
      P{"disturbance.noise_cutoff_rad_s", above(0.0, 1e4), "rad/s", "ours",
        "cutoff w_c of the noise's low-pass"},
      [](auto& s) -> auto& { return s.disturbance.noise_cutoff_rad_s; });
  v.field(
      P{"disturbance.noise_step_s", above(0.0, 1.0), "s", "ours",
        "sample interval of the noise's exact discretisation, linear in between; "
        "noise_cutoff_rad_s * noise_step_s <= 0.5"},
      [](auto& s) -> auto& { return s.disturbance.noise_step_s; });
  v.field(
      P{"disturbance.noise_seed", within(0, 2147483647.0), "", "ours",
        "seed of the disturbance-noise stream (SplitMix64, Box-Muller)"},
      [](auto& s) -> auto& { return s.disturbance.noise_seed; });
  // plant
  v.block(
      "plant.", [](auto& s) -> auto& { return s.plant; });
  v.block(
      "plant.", [](auto& s) -> auto& { return s.servo; });
  v.field(
      P{"plant.initial_angle_rad", anyValue(), "rad", "notes", "initial joint angle"},
      [](auto& s) -> auto& { return s.initial.theta_rad; });
  v.field(
      P{"plant.initial_rate_rad_s", anyValue(), "rad/s", "notes", "initial joint rate"},
      [](auto& s) -> auto& { return s.initial.omega_rad_s; });
  v.field(
      P{"plant.initial_pressure_Pa", anyValue(), "Pa", "notes", "initial load pressure"},
      [](auto& s) -> auto& { return s.initial.p_load_Pa; });
  v.block(
      "sensors.", [](auto& s) -> auto& { return s.sensors; });
  // controller: which one, the declared nominal model, each controller's gains
  v.field(
      P{"controller.type", anyValue(), "", "ours",
        "controller to run: nnarc; drc (nnarc, adaptation off); nnarc_state (UPPER BOUND: "
        "nnarc fed the true rate, a sensor the paper lacks); pid; arc (parametric ARC); "
        "nnarc_dc (desired-compensation NNARC with integral action)"},
      [](auto& s) -> auto& { return s.controller.type; });
  v.field(
      P{"controller.adapt", anyValue(), "", "ours",
        "the adaptation switch of every adaptive controller (nnarc, nnarc_state, arc, "
        "nnarc_dc): false freezes every network and parameter estimate at its start and "
        "changes nothing else (nnarc_dc's integral still runs); drc is nnarc with it off"},
      [](auto& s) -> auto& { return s.controller.adapt; });
  v.block(
      "controller.", [](auto& s) -> auto& { return s.controller.nominal; });
  v.block(
      "nnarc.", [](auto& s) -> auto& { return s.controller.nnarc; });
  v.block(
      "pid.", [](auto& s) -> auto& { return s.controller.pid; });
  v.block(
      "arc.", [](auto& s) -> auto& { return s.controller.arc; });
  v.rootBlock(
      "nnarc_dc.", [](auto& s) -> auto& { return s.controller.nnarc_dc; });
  // output: what `hydroarc run` writes
  v.block(
      "output.", [](auto& s) -> auto& { return s.output; });
}

}  // namespace hydroarc
