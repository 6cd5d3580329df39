"""The two-chamber servo plant against an independent solver.

The equations of docs/plant.md are written here again, in Python, from the
document (not from the C++), and integrated with SciPy's solve_ivp (Radau,
rtol 1e-10) period by period with the command held, as the plant's driver
holds it. One trajectory with every feature on (air, hose, floor, leakages,
four overlapped edges, bias, null leakage, 2nd-order spool, LuGre with its
pressure-dependent Coulomb part, end stops with contact) is compared with the
library's (hydroarc.Plant, RK4) at every control sample.
"""

import math

import numpy as np
import pytest

hydroarc = pytest.importorskip("hydroarc._core") and __import__("hydroarc")
integrate = pytest.importorskip("scipy.integrate")

# The paper's swing cylinder (plant.* defaults).
I, A, BETA, KT, KTH, B = 0.022, 0.00481, 7e8, 0.0078, 0.01042, 20.0
KQKV, UMAX, RISE = 5.27e-8, 1.5, 10e6

CASE = {
    "plant.model": "two_chamber",
    "plant.return_pressure_Pa": 3e5,
    "plant.chambers.dead_volume_a_m3": 6e-5,
    "plant.chambers.dead_volume_b_m3": 7e-5,
    "plant.chambers.internal_leakage_m3_per_sPa": 1e-12,
    "plant.chambers.external_leakage_m3_per_sPa": 2e-13,
    "plant.valve.critical_drop_Pa": 2e5,
    "plant.valve.overlap_pa_V": 0.02,
    "plant.valve.overlap_at_V": -0.01,
    "plant.valve.overlap_pb_V": 0.03,
    "plant.valve.overlap_bt_V": 0.0,
    "plant.valve.null_bias_V": 0.01,
    "plant.valve.null_leakage_m3_s": 2e-6,
    "plant.valve.natural_frequency_rad_s": 900.0,
    "plant.valve.damping": 0.6,
    "plant.friction.bristle_stiffness_N_per_m": 1e6,
    "plant.friction.bristle_damping_Ns_per_m": 300.0,
    "plant.friction.viscous_Ns_per_m": 200.0,
    "plant.friction.coulomb_N": 60.0,
    "plant.friction.pressure_coefficient_N_per_Pa": 1e-6,
    "plant.friction.stiction_excess_N": 25.0,
    "plant.friction.stribeck_velocity_m_s": 0.005,
    "plant.stops.lower_rad": -0.03,
    "plant.stops.upper_rad": 0.03,
    "plant.stops.stiffness_Nm_per_rad": 3e3,
    "plant.stops.damping_Nms_per_rad": 5.0,
    "plant.oil.air_fraction": 0.004,
    "plant.oil.air_reference_pressure_Pa": 1e5,
    "plant.oil.air_polytropic_index": 1.2,
    "plant.oil.vapour_pressure_Pa": 2e3,
    "plant.oil.floor_width_Pa": 5e4,
    "plant.oil.hose_volume_m3": 2e-5,
    "plant.oil.hose_bulk_modulus_Pa": 8e8,
    "sensors.chamber_a.enabled": True,
    "sensors.chamber_b.enabled": True,
    "disturbance.offset_Nm": 2.0,
    "disturbance.amplitude_Nm": 3.0,
    "disturbance.frequency_rad_s": 40.0,
    "simulation.plant_step_s": 1e-6,
}
C = {k.split(".", 1)[1]: v for k, v in CASE.items()}
PR = C["return_pressure_Pa"]
PS = PR + RISE
T = 1e-4  # control period (default)
N = 1500  # samples: 0.15 s


def command(t):
    return 0.5 * math.sin(2 * math.pi * 6 * t) + 0.15 * math.sin(2 * math.pi * 31 * t)


def root(dp, pcr):
    """Orifice law h(dp): sqrt above p_cr, the C1 cubic below."""
    if abs(dp) >= pcr:
        return math.copysign(math.sqrt(abs(dp)), dp)
    r = dp / pcr
    return math.sqrt(pcr) * (1.25 * r - 0.25 * r ** 3)


def beta_eff(p, v):
    eps, p0, n = C["oil.air_fraction"], C["oil.air_reference_pressure_Pa"], C["oil.air_polytropic_index"]
    pp = max(p, 1.0)
    # V(p) = (1 - eps) exp(-(p - p0)/beta) + eps (p0/p)^(1/n); beta = -V / (dV/dp).
    vl = (1 - eps) * math.exp(-(pp - p0) / BETA)
    vg = eps * (p0 / pp) ** (1 / n)
    b_air = (vl + vg) / (vl / BETA + vg / (n * pp))
    b = 1.0 / (1.0 / b_air + (C["oil.hose_volume_m3"] / v) / C["oil.hose_bulk_modulus_Pa"])
    u = (p - C["oil.vapour_pressure_Pa"]) / C["oil.floor_width_Pa"]
    s = 0.0 if u <= 0 else 1.0 if u >= 1 else u * u * (3 - 2 * u)
    return s * b


def rhs(t, x, u):
    th, w, pa, pb, xv, vv, z = x
    wv, zeta = C["valve.natural_frequency_rad_s"], C["valve.damping"]
    dxv, dvv = vv, wv * wv * (u - xv) - 2 * zeta * wv * vv
    xm = min(max(xv + C["valve.null_bias_V"], -UMAX), UMAX)
    k, pcr = math.sqrt(2) * KQKV, C["valve.critical_drop_Pa"]
    g = C["valve.null_leakage_m3_s"] / RISE

    def edge(opening, dp):
        return k * max(0.0, opening) * root(dp, pcr) + g * dp

    q_pa = edge(xm - C["valve.overlap_pa_V"], PS - pa)
    q_at = edge(-xm - C["valve.overlap_at_V"], pa - PR)
    q_pb = edge(-xm - C["valve.overlap_pb_V"], PS - pb)
    q_bt = edge(xm - C["valve.overlap_bt_V"], pb - PR)
    vh = C["oil.hose_volume_m3"]
    va = C["chambers.dead_volume_a_m3"] + vh + A * KTH * th
    vb = C["chambers.dead_volume_b_m3"] + vh - A * KTH * th
    ci, ce = C["chambers.internal_leakage_m3_per_sPa"], C["chambers.external_leakage_m3_per_sPa"]
    qi = ci * (pa - pb)
    dpa = beta_eff(pa, va) / va * (q_pa - q_at - A * KTH * w - qi - ce * (pa - PR))
    dpb = beta_eff(pb, vb) / vb * (q_pb - q_bt + A * KTH * w + qi - ce * (pb - PR))
    # LuGre at the piston speed.
    v = KTH * w
    s0, s1, s2 = (C["friction.bristle_stiffness_N_per_m"], C["friction.bristle_damping_Ns_per_m"],
                  C["friction.viscous_Ns_per_m"])
    fc = C["friction.coulomb_N"] + C["friction.pressure_coefficient_N_per_Pa"] * max(pa + pb, 0.0)
    gv = fc + C["friction.stiction_excess_N"] * math.exp(-(v / C["friction.stribeck_velocity_m_s"]) ** 2)
    dz = v - s0 * abs(v) * z / gv
    ff = s0 * z + s1 * dz + s2 * v
    # End stops: push, never pull.
    kst, cst = C["stops.stiffness_Nm_per_rad"], C["stops.damping_Nms_per_rad"]
    stop = 0.0
    if th < C["stops.lower_rad"]:
        stop = max(0.0, kst * (C["stops.lower_rad"] - th) - cst * w)
    elif th > C["stops.upper_rad"]:
        stop = -max(0.0, kst * (th - C["stops.upper_rad"]) + cst * w)
    tau = C["offset_Nm"] + C["amplitude_Nm"] * math.sin(C["frequency_rad_s"] * t)
    dw = (KT * A * (pa - pb) - B * w - KT * ff + stop + tau) / I
    return [w, dw, dpa, dpb, dxv, dvv, dz]


def test_two_chamber_plant_matches_radau():
    plant = hydroarc.Plant(hydroarc.Scenario.from_dict(CASE))
    mid = 0.5 * (PS + PR)
    x = np.array([0.0, 0.0, mid, mid, 0.0, 0.0, 0.0])
    scale = np.array([1e-3, 1.0, 1e6, 1e6, 1.0, 1e3, 1e-5])
    worst = np.zeros(3)
    peak_theta, hit_stop = 0.0, False
    for k in range(N):
        m = plant.measure()
        assert m["t_s"] == pytest.approx(k * T, abs=1e-12)
        ours = np.array([m["theta_rad"], m["p_A_Pa"], m["p_B_Pa"]])
        assert m["p_load_Pa"] == pytest.approx(m["p_A_Pa"] - m["p_B_Pa"], abs=1e-6)
        worst = np.maximum(worst, np.abs(ours - x[[0, 2, 3]]))
        peak_theta = max(peak_theta, abs(x[0]))
        hit_stop = hit_stop or abs(x[0]) > 0.03
        u = min(max(command(k * T), -UMAX), UMAX)
        sol = integrate.solve_ivp(rhs, (k * T, (k + 1) * T), x, method="Radau", args=(u,),
                                  rtol=1e-10, atol=1e-12 * scale)
        assert sol.success, sol.message
        x = sol.y[:, -1]
        plant.advance(u)
    print("worst |ours - Radau|: theta %.3g rad, p_A %.3g Pa, p_B %.3g Pa; peak theta %.3g" % (*worst, peak_theta))
    # The run did something: the arm swung into a stop.
    assert peak_theta > 0.02 and hit_stop
    # theta to 1e-7 rad (0.2 % of one 17-bit count), pressures to 100 Pa (1e-5 of P_s).
    assert worst[0] < 1e-7, worst
    assert worst[1] < 100.0 and worst[2] < 100.0, worst
