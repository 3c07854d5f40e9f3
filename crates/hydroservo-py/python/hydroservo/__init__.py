"""hydroservo from Python: run electro-hydraulic servo scenarios, sweeps and
the reproduction of "Feedback linearisation applied on a hydraulic servo
system", and get numpy arrays and dicts instead of files.

>>> import hydroservo
>>> r = hydroservo.run(preset="fig7-aflsc-lab")
>>> r.trajectory["e1"]          # the tracking error of HSS 1 [m], float64
>>> r.metrics["windows"][0]     # as in metrics.json

The functions mirror the command line: ``run`` (``hydroservo run``),
``presets`` (``list``), ``show``, ``reproduce``, ``sweep``, ``analyze`` and
``identify``.
"""

# numpy first: the arrays need it, and importing it here keeps its one-off
# cost out of the first run.
import numpy as _numpy  # noqa: F401

from ._errors import (
    ClaimsFailed,
    HydroservoError,
    HydroservoWarning,
    InternalError,
    ScenarioError,
    SimulationDiverged,
)
from . import _hydroservo
from ._arguments import checked as _checked
from ._hydroservo import (
    RunResult,
    SweepResult,
    __version__,
    presets,
)

# The calls, their arguments' types checked so that a wrong one is named.
analyze = _checked(_hydroservo.analyze)
export_fmu = _checked(_hydroservo.export_fmu)
identify = _checked(_hydroservo.identify)
reproduce = _checked(_hydroservo.reproduce)
run = _checked(_hydroservo.run)
show = _checked(_hydroservo.show)
sweep = _checked(_hydroservo.sweep)

__all__ = [
    "ClaimsFailed",
    "HydroservoError",
    "HydroservoWarning",
    "InternalError",
    "RunResult",
    "ScenarioError",
    "SimulationDiverged",
    "SweepResult",
    "__version__",
    "analyze",
    "export_fmu",
    "identify",
    "presets",
    "reproduce",
    "run",
    "show",
    "sweep",
]
