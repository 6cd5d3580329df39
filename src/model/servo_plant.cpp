#include "hydroarc/model/servo/servo_plant.hpp"

#include <cmath>

namespace hydroarc {

using namespace servo_index;

namespace {

constexpr signed char kAsk = ServoTermSet::kAsk;

// The term sets with a specialised RK4 step; any other plant takes the generic one, which asks
// the plant for every flag. Both: the 2nd-order spool, the pressure floor, seals and stops, the
// arm's effects either way; with isothermal air (n = 1) and hoses (configs/plant/two_chamber.toml,
// the cost bench's "every feature", suite r3) or with neither (suite r1 and r2).
constexpr ServoTermSet kEveryTerm{2, 1, 1, 1, 1, 1, 1, kAsk};
constexpr ServoTermSet kNoAirNorHose{2, 0, kAsk, 0, 1, 1, 1, kAsk};

// F's term, or the plant's own when F asks (a constant once F is: the test and the load go).
constexpr bool on(signed char fixed, bool plant) {
  return fixed == kAsk ? plant : fixed != 0;
}

// Whether the plant's terms t are those of F wherever F fixes one.
constexpr bool fits(const ServoTermSet& f, const ServoTermSet& t) {
  const auto same = [](signed char fixed, signed char actual) {
    return fixed == kAsk || fixed == actual;
  };
  return same(f.spool_order, t.spool_order) && same(f.air, t.air) &&
         same(f.isothermal, t.isothermal) && same(f.hose, t.hose) && same(f.floor, t.floor) &&
         same(f.friction, t.friction) && same(f.stops, t.stops) &&
         same(f.arm_effects, t.arm_effects);
}

}  // namespace

ServoPlant::ServoPlant(const SwingCylinderParams& cylinder, const ServoPlantParams& servo)
    : mech_(cylinder),
      s_(servo),
      ps_(servo.return_pressure_Pa + cylinder.supply_pressure_Pa),
      akt_(cylinder.ram_area_m2 * cylinder.displacement_per_rad_m),
      kta_(cylinder.torque_arm_m * cylinder.ram_area_m2),
      oil_(servo.oil, cylinder.bulk_modulus_Pa),
      va0_(servo.chambers.dead_volume_a_m3 + servo.oil.hose_volume_m3),
      vb0_(servo.chambers.dead_volume_b_m3 + servo.oil.hose_volume_m3) {
  const servo::ServoValveParams& v = servo.valve;
  edges_.k = std::sqrt(2.0) * cylinder.valve_gain;
  edges_.p_cr = v.critical_drop_Pa;
  // Q_n = 2 paths (P->A->T, P->B->T) x g (P_s - P_r)/2 at null between blocked ports.
  edges_.leak_g =
      v.null_leakage_m3_s > 0.0 ? v.null_leakage_m3_s / cylinder.supply_pressure_Pa : 0.0;
  edges_.stroke = v.stroke_V > 0.0 ? v.stroke_V : cylinder.u_max_V;
  edges_.bias = v.null_bias_V;
  edges_.o_pa = v.overlap_pa_V;
  edges_.o_at = v.overlap_at_V;
  edges_.o_pb = v.overlap_pb_V;
  edges_.o_bt = v.overlap_bt_V;
  spool_order_ = v.natural_frequency_rad_s > 0.0 ? 2 : cylinder.valve_time_constant_s > 0.0 ? 1 : 0;
  // w_v^2 and 2 zeta w_v, formed as the spool's equation writes them: the same bits.
  const double wv = v.natural_frequency_rad_s;
  spool_wv2_ = wv * wv;
  spool_2zwv_ = 2.0 * v.damping * wv;
  const ServoTermSet t = termSet();
  step_ = fits(kEveryTerm, t)      ? &stepWith<kEveryTerm>
          : fits(kNoAirNorHose, t) ? &stepWith<kNoAirNorHose>
                                   : &stepWith<ServoTermSet{}>;
}

ServoTermSet ServoPlant::termSet() const {
  const servo::OilModel::Terms o = oil_.terms();
  const auto flag = [](bool b) { return static_cast<signed char>(b ? 1 : 0); };
  return ServoTermSet{static_cast<signed char>(spool_order_),
                      flag(o.air),
                      flag(o.isothermal),
                      flag(o.hose),
                      flag(o.floor),
                      flag(s_.friction.on()),
                      flag(s_.stops.on()),
                      flag(mech_.hasArmEffects())};
}

bool ServoPlant::hasSpecialisedStep() const {
  return step_ != &stepWith<ServoTermSet{}>;
}

ServoVector ServoPlant::initialState(double theta_rad, double omega_rad_s, double p_load_Pa,
                                     double spool_V) const {
  const double mid = 0.5 * (ps_ + s_.return_pressure_Pa);
  ServoVector x = ServoVector::Zero();
  x(kTheta) = theta_rad;
  x(kOmega) = omega_rad_s;
  x(kPa) = mid + 0.5 * p_load_Pa;
  x(kPb) = mid - 0.5 * p_load_Pa;
  x(kSpool) = spool_order_ > 0 ? spool_V : 0.0;
  return x;
}

// The right-hand side, inlined into rk4Step (the hot path: 4 stages x 10 per control sample),
// for the command u saturated by the caller. Without kValve (the true terms, which read
// neither) the spool and the valve's flows are not formed: dx then holds no flow.
template <ServoTermSet F, bool kValve>
[[gnu::always_inline]] inline ServoVector ServoPlant::rate(const ServoVector& x, double u,
                                                           double tau_d_Nm,
                                                           ServoTerms* terms) const {
  const SwingCylinderParams& c = mech_.params();
  const int spool_order = F.spool_order == kAsk ? spool_order_ : F.spool_order;
  const servo::OilModel::Terms plant_oil = oil_.terms();
  const servo::OilModel::Terms oil{on(F.air, plant_oil.air), on(F.isothermal, plant_oil.isothermal),
                                   on(F.hose, plant_oil.hose), on(F.floor, plant_oil.floor)};
  const double theta = x(kTheta), w = x(kOmega), pa = x(kPa), pb = x(kPb);
  const double pr = s_.return_pressure_Pa;
  ServoVector dx = ServoVector::Zero();

  // Spool and valve (servo_valve.hpp).
  servo::ValveFlows q{};
  if constexpr (kValve) {
    double spool = u;
    if (spool_order == 1) {
      spool = x(kSpool);
      dx(kSpool) = (u - spool) / c.valve_time_constant_s;
    } else if (spool_order == 2) {
      spool = x(kSpool);
      dx(kSpool) = x(kSpoolRate);
      dx(kSpoolRate) = spool_wv2_ * (u - spool) - spool_2zwv_ * x(kSpoolRate);
    }
    q = edges_.flows(spool, ps_, pr, pa, pb);
  }

  // Chambers (chamber.hpp, oil.hpp).
  const double va = va0_ + akt_ * theta;
  const double vb = vb0_ - akt_ * theta;
  const double beta_a = oil_.modulus(pa, va, oil);
  const double beta_b = oil_.modulus(pb, vb, oil);
  const double qi = s_.chambers.internal_leakage_m3_per_sPa * (pa - pb);
  const double qea = s_.chambers.external_leakage_m3_per_sPa * (pa - pr);
  const double qeb = s_.chambers.external_leakage_m3_per_sPa * (pb - pr);
  const double kinematic = akt_ * w;  // A dx/dt [m^3/s]
  dx(kPa) = servo::chamberPressureRate(beta_a, va, q.into_a - kinematic - qi - qea);
  dx(kPb) = servo::chamberPressureRate(beta_b, vb, q.into_b + kinematic + qi - qeb);

  // Seal friction (lugre_friction.hpp) at the piston speed K_theta w.
  double friction = 0.0;
  if (on(F.friction, s_.friction.on())) {
    const servo::LugreOutput f =
        servo::lugre(s_.friction, x(kBristle), c.displacement_per_rad_m * w, pa + pb);
    dx(kBristle) = f.dz;
    friction = f.force;
  }
  const double stop = on(F.stops, s_.stops.on()) ? servo::endStopTorque(s_.stops, theta, w) : 0.0;

  // Mechanics (swing_cylinder.hpp's eq. 3 with the arm's effects).
  dx(kTheta) = w;
  double torque =
      kta_ * (pa - pb) - c.viscous_Nms_per_rad * w + tau_d_Nm - c.torque_arm_m * friction + stop;
  if (!on(F.arm_effects, mech_.hasArmEffects())) {
    dx(kOmega) = torque / c.inertia_kgm2;  // I(theta) = I: no cos to take
  } else {
    torque +=
        mech_.gravityTorque(theta) + mech_.dragTorque(w) - 0.5 * mech_.inertiaSlope(theta) * w * w;
    dx(kOmega) = torque / mech_.inertiaAt(theta);
  }

  if (terms != nullptr) {
    terms->volume_a_m3 = va;
    terms->volume_b_m3 = vb;
    terms->beta_a_Pa = beta_a;
    terms->beta_b_Pa = beta_b;
    terms->valve = q;
    terms->internal_leak_m3_s = qi;
    terms->external_leak_a_m3_s = qea;
    terms->external_leak_b_m3_s = qeb;
    terms->friction_N = friction;
    terms->stop_torque_Nm = stop;
  }
  return dx;
}

ServoVector ServoPlant::derivative(const ServoVector& x, double u_V, double tau_d_Nm,
                                   ServoTerms* terms) const {
  return rate<ServoTermSet{}>(x, saturate(u_V, mech_.params().u_max_V), tau_d_Nm, terms);
}

template <ServoTermSet F>
ServoVector ServoPlant::stepWith(const ServoPlant& p, const ServoVector& x, double u_V, double h_s,
                                 const StageTorques& tau_d_Nm) {
  // sim/rk4.hpp's rk4Step with rate() inlined into its four stages: the same operations in
  // the same order, element by element (the same bits, tested), without a call per stage; the
  // command saturated once (the same value at every stage).
  const double u = saturate(u_V, p.mech_.params().u_max_V);
  const ServoVector k1 = p.rate<F>(x, u, tau_d_Nm.start, nullptr);
  const ServoVector k2 = p.rate<F>(ServoVector(x + (0.5 * h_s) * k1), u, tau_d_Nm.mid, nullptr);
  const ServoVector k3 = p.rate<F>(ServoVector(x + (0.5 * h_s) * k2), u, tau_d_Nm.mid, nullptr);
  const ServoVector k4 = p.rate<F>(ServoVector(x + h_s * k3), u, tau_d_Nm.end, nullptr);
  return x + (h_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// The load-pressure form of the two chambers (docs/plant.md, "True terms"): each chamber's
// continuity equation (Merritt 1967) with its own volume and effective modulus, a = beta_A/V_A
// and b = beta_B/V_B [Pa/m^3], subtracted for p_L = p_A - p_B (Jelali & Kroll 2003, the
// asymmetric cylinder):
//   dp_L/dt = a Q_A - b Q_B - (a + b)(A K_theta w + C_i p_L) - C_e (a (p_A - P_r) - b (p_B - P_r))
//           = (a + b) q + S_c f3,   q = (a Q_A - b Q_B)/(a + b).
// f3 and b3 do not depend on the spool or the command: rate() is asked without the valve, and
// only its state-only parts are read.
SemiStrictTerms ServoPlant::semiStrictTerms(const ServoVector& x, double tau_d_Nm,
                                            double pressure_scale_Pa) const {
  const SwingCylinderParams& c = mech_.params();
  ServoTerms t;
  rate<ServoTermSet{}, false>(x, 0.0, tau_d_Nm, &t);
  const double a = t.beta_a_Pa / t.volume_a_m3, b = t.beta_b_Pa / t.volume_b_m3;
  const double theta = x(kTheta), w = x(kOmega);
  SemiStrictTerms s;
  s.b3 = (a + b) / pressure_scale_Pa;
  s.f3 = -s.b3 * (akt_ * w + t.internal_leak_m3_s) -
         (a * t.external_leak_a_m3_s - b * t.external_leak_b_m3_s) / pressure_scale_Pa;
  // I(theta) dw/dt = K_T A p_L + (everything but the oil and tau_d) + tau_d.
  double rest = -c.viscous_Nms_per_rad * w - c.torque_arm_m * t.friction_N + t.stop_torque_Nm;
  double inertia = c.inertia_kgm2;
  if (mech_.hasArmEffects()) {
    rest +=
        mech_.gravityTorque(theta) + mech_.dragTorque(w) - 0.5 * mech_.inertiaSlope(theta) * w * w;
    inertia = mech_.inertiaAt(theta);
  }
  s.b2 = kta_ * pressure_scale_Pa / inertia;
  s.f2 = rest / inertia;
  s.d2 = tau_d_Nm / inertia;
  return s;
}

double ServoPlant::loadFlow(const ServoVector& x, double u_V) const {
  ServoTerms t;
  rate<ServoTermSet{}>(x, saturate(u_V, mech_.params().u_max_V), 0.0, &t);
  const double a = t.beta_a_Pa / t.volume_a_m3, b = t.beta_b_Pa / t.volume_b_m3;
  return (a * t.valve.into_a - b * t.valve.into_b) / (a + b);
}

}  // namespace hydroarc
