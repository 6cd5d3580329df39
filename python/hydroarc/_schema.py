"""The results schema of the compiled core (src/sim/include/hydroarc/sim/run_summary.hpp),
mirrored for pure-Python use (figures and reports from the source tree, without the core).

tests/python/test_schema.py checks that this file equals hydroarc._core.summary_fields()
and RUN_STATUSES: a field added in C++ and not here fails the suite.
"""

from __future__ import annotations

#: Every field of a run's summary, in runs.csv's column order: (name, type, unit, label,
#: in_comparison, in_summary_json, description).
SUMMARY_FIELDS: tuple[dict, ...] = tuple(
    dict(name=n, type=t, unit=u, label=lab, in_comparison=c, in_summary_json=j, description=d)
    for n, t, u, lab, c, j, d in (
        ("rms_error_rad", "real", "rad", "RMS tracking error", True, True,
         "RMS of theta - theta_ref over the window"),
        ("max_error_rad", "real", "rad", "max tracking error", True, True,
         "max |theta - theta_ref| over the window"),
        ("max_abs_u_V", "real", "V", "max |u|", True, True, "largest |u| over the whole run"),
        ("u_total_variation_V_per_s", "real", "V/s", "u total variation", True, True,
         "sum |u_k - u_{k-1}| over the window divided by its length (chattering above 20 V/s)"),
        ("saturated_fraction", "real", "", "saturated fraction", True, True,
         "fraction of the run's samples with a clipped command"),
        ("samples", "integer", "", "samples", False, True, "control samples of the run"),
        ("non_finite_values", "integer", "", "non-finite values", True, True,
         "non-finite entries in the reference, plant and command columns"),
        ("first_non_finite_t_s", "real", "s", "first non-finite value", False, False,
         "time of the first sample with a non-finite entry; NaN if none"),
        ("window_start_s", "real", "s", "window start", False, False,
         "start of the steady-state window [window_start_s, window_end_s]"),
        ("window_end_s", "real", "s", "window end", False, False,
         "end of the window: the last sample's time"),
        ("safe_state_samples", "integer", "", "safe-state samples", True, True,
         "samples of the window in which the controller was in its safe state (status value 8: "
         "valve centred, no adaptation)"),
        ("fault_samples", "integer", "", "fault samples", True, True,
         "samples of the window with a measurement or reference fault (status values 16, 32, 64, "
         "128, 2048)"),
        ("saturated_window_fraction", "real", "", "saturated fraction of the window", True, True,
         "fraction of the window's samples with a clipped command"),
    )
)

#: The one status vocabulary of a run (RunStatus), best first.
RUN_STATUSES: tuple[str, ...] = ("ok", "chattering", "saturated", "safe_state", "unstable",
                                 "diverged", "failed")
