#include "hydroarc/control/controller.hpp"

#include <cmath>

namespace hydroarc {
namespace {

// What the estimators and the law see: with chamber transducers present
// (either reading not NaN), p_L = p_A - p_B formed from them (a NaN from one
// of them then gives a NaN p_L, which the guard faults); without them the
// measurement as it came, bit for bit.
Measurement withChamberLoad(const Measurement& m) noexcept {
  if (std::isnan(m.p_A_Pa) && std::isnan(m.p_B_Pa)) return m;
  Measurement f = m;
  f.p_load_Pa = m.p_A_Pa - m.p_B_Pa;
  return f;
}

}  // namespace

Controller::Controller(const NominalModel& nominal, bool adaptive)
    : nominal_(nominal), adaptive_(adaptive) {
  checkParams(nominal_, kNominalKeys);  // the loader's checks, the same message
  guard_ = MeasurementGuard(nominal_.guard, nominal_.period_s);
}

void Controller::reset(const Measurement& m0_in) noexcept {
  const Measurement m0 = withChamberLoad(m0_in);
  guard_.reset();
  doReset(m0);
  started_ = true;
}

bool Controller::doAdapt(double /*dt_s*/) noexcept {
  return false;
}

ValveCommand Controller::step(const Measurement& m_in, const ReferenceSample& r) noexcept {
  if (!started_) reset(m_in);
  const Measurement m = withChamberLoad(m_in);
  // Run-time checks first: a bad input never reaches the estimators or the law.
  const GuardVerdict g = guard_.check(m, r);
  if (g.reinit) doReinit(m);
  if (!g.control) {
    doSafeSample(m, g.dt_s, (g.status & kStatusRecovering) != 0u);
    ValveCommand safe;  // 0 V: valve centred
    safe.status = g.status;
    return safe;
  }
  const double u_raw = doStep(m, r, g.dt_s);
  ValveCommand cmd = limitCommand(u_raw, nominal_.u_max_V);
  cmd.status |= g.status;
  if (adaptive_) {
    const bool allowed = g.adapt && (cmd.status & kStatusSaturated) == 0u && std::isfinite(u_raw);
    if (!(allowed && doAdapt(g.dt_s))) cmd.status |= kStatusAdaptationFrozen;
  }
  return cmd;
}

}  // namespace hydroarc
