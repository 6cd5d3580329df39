#include "hydroarc/control/controller.hpp"

#include <cmath>

namespace hydroarc {

Controller::Controller(const NominalModel& nominal, bool adaptive)
    : nominal_(nominal), adaptive_(adaptive) {
  checkParams(nominal_, kNominalKeys);  // the loader's checks, the same message
  guard_ = MeasurementGuard(nominal_.guard, nominal_.period_s);
}

void Controller::reset(const Measurement& m0) noexcept {
  guard_.reset();
  doReset(m0);
  started_ = true;
}

bool Controller::doAdapt(double /*dt_s*/) noexcept {
  return false;
}

ValveCommand Controller::step(const Measurement& m, const ReferenceSample& r) noexcept {
  if (!started_) reset(m);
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
