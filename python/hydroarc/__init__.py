"""hydroarc: observer-based NN adaptive robust control of a hydraulic swing cylinder.

After `make`, put `build/python` on PYTHONPATH:

    import hydroarc
    sc = hydroarc.Scenario.from_file("configs/paper.toml")
    sc.set("controller.adapt", False)
    result = hydroarc.run(sc)          # {'columns': {name: ndarray}, 'summary': {...}}

The figures and report (hydroarc.plot, hydroarc.report) need only numpy and
matplotlib, so they also work from the source tree (PYTHONPATH=python) without
the compiled core.
"""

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

