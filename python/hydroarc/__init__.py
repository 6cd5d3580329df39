"""hydroarc: observer-based NN adaptive robust control of a hydraulic swing cylinder.

After `make`, put `build/python` on PYTHONPATH:

    import hydroarc
    sc = hydroarc.Scenario.from_file("configs/paper.toml")
    sc.set("controller.adapt", False)
    result = hydroarc.run(sc)          # {'columns': {name: ndarray}, 'summary': {...}}

Campaigns (docs/campaigns.md) as pandas DataFrames with runs.csv's columns:

    runs = hydroarc.campaign("configs/campaigns/s4_box.toml",
                             set=["campaign.samples=20"])   # in memory, nothing written
    runs = hydroarc.read_campaign("results/s4_box")         # DIR/runs.csv or runs.h5

The figures and report (hydroarc.plot, hydroarc.report) need only numpy and
matplotlib, and read_campaign only pandas, so they also work from the source
tree (PYTHONPATH=python) without the compiled core.
"""

from ._campaign import campaign, read_campaign  # noqa: F401  (pandas imported when called)

try:
    from ._core import (  # noqa: F401
        ConfigError,
        Controller,
        Plant,
        Scenario,
        columns,
        keys,
        run,
        STATUS_SATURATED,
        STATUS_SAFE_STATE,
        __commit__,
        __version__,
    )
except ImportError as _err:  # pure-Python use (plotting) from the source tree
    _core_error = _err

    __version__ = None  # the version lives in the compiled core (CMakeLists.txt)

    def __getattr__(name):
        raise AttributeError(
            f"hydroarc.{name} needs the compiled core (build/python on PYTHONPATH after "
            f"`make`): {_core_error}"
        )

