"""Type stubs of hydroservo: the command line's run, list, show, reproduce
and sweep as Python functions returning numpy arrays and dicts."""

import os
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

__version__: str

Scenario = dict[str, Any] | str | os.PathLike[str]
"""A scenario: a dict of a scenario file's keys (tables as nested dicts),
a path to a scenario file (``pathlib.Path`` or ``str``), or TOML text (a
``str`` with a newline)."""

class HydroservoError(Exception):
    """Base class of every hydroservo error."""

class ScenarioError(HydroservoError, ValueError):
    """Bad input (the command line's exit code 2); ``str(e)`` is its message."""

    message: str
    key: str | None
    """The key of a value out of range, as the file spells it."""
    value: str | None
    """The offending value, in the key's unit."""
    allowed: str | None
    """The allowed range, in words."""
    def __init__(
        self, message: str, key: str | None = None, value: str | None = None, allowed: str | None = None
    ) -> None: ...

class SimulationDiverged(HydroservoError, RuntimeError):
    """The run stopped: a non-finite state, or the adaptive integrator gave up."""

    message: str
    time: float
    """When [s]."""
    variable: str | None
    """The first non-finite state variable; ``None`` when the integrator gave up."""
    def __init__(self, message: str, time: float, variable: str | None) -> None: ...

class ClaimsFailed(HydroservoError):
    """``reproduce(check=True)``: claims that do not hold."""

    message: str
    claims: list[dict[str, Any]]
    failed: list[dict[str, Any]]
    def __init__(self, message: str, claims: list[dict[str, Any]]) -> None: ...

class InternalError(HydroservoError, RuntimeError):
    """A Rust panic, caught at the boundary: a bug in hydroservo."""

class HydroservoWarning(UserWarning):
    """What ``hydroservo run`` prints on stderr, issued by ``run``: the line as printed (``warning: ...``, ``error: ...``)."""

class RunResult:
    """One run: the command line's trajectory.csv, metrics.json and scenario.toml."""

    name: str
    """The scenario's name."""
    trajectory: dict[str, npt.NDArray[np.float64]]
    """trajectory.csv: column name (``t``, ``x1``, ``e1``, ...) to a 1-D array, in the CSV's order."""
    metrics: dict[str, Any]
    """metrics.json as dicts and lists."""
    scenario: str
    """The resolved scenario (every default written out) as TOML text; ``run`` accepts it as is."""
    elapsed: float
    """Time the simulation took [s], as ``hydroservo run`` reports it."""
    warnings: list[str]
    """What ``hydroservo run`` prints on stderr (``warning: ...``, ``error: ...``), each also issued as a ``HydroservoWarning``."""
    def to_pandas(self) -> Any:
        """The trajectory as a ``pandas.DataFrame`` (needs pandas)."""

class SweepResult:
    """A sweep: samples.csv, summary.json and sweep.json."""

    name: str
    samples: dict[str, npt.NDArray[np.float64] | npt.NDArray[np.int64] | npt.NDArray[np.bool_] | list[str]]
    """samples.csv by column: ``sample``, ``status``, the varied keys, the metrics, ``detail``,
    each axis's ``valve_saturated_fraction`` and ``cavitation_s``, ``diverged``."""
    summary: dict[str, Any]
    """summary.json."""
    meta: dict[str, Any]
    """sweep.json."""
    warnings: list[str]
    """What the command line prints on stderr of this sweep; each was also issued as a ``HydroservoWarning``."""
    def to_pandas(self) -> Any:
        """The samples as a ``pandas.DataFrame`` (needs pandas)."""

def run(scenario: Scenario | None = None, *, preset: str | None = None) -> RunResult:
    """Runs one scenario (``hydroservo run FILE`` or ``--preset NAME``); the GIL is released meanwhile.

    Raises ``ScenarioError`` for bad input and ``SimulationDiverged`` when the run stops.
    """

def presets() -> dict[str, str]:
    """The built-in scenarios (``hydroservo list``): name to description."""

def show(name: str) -> str:
    """A built-in scenario's TOML text (``hydroservo show NAME``)."""

def reproduce(
    out: str | os.PathLike[str] | None = None, check: bool = False, jobs: int | None = None
) -> list[dict[str, Any]]:
    """Reruns the paper's scenarios and evaluates its claims (``hydroservo reproduce``).

    With ``out`` it writes the whole reproduction there. Returns the claims as in
    claims.json; with ``check`` a failing claim raises ``ClaimsFailed``.
    """

def sweep(
    sweep: Scenario | None = None,
    *,
    preset: str | None = None,
    out: str | os.PathLike[str] | None = None,
    jobs: int | None = None,
    shard: str = "0/1",
    keep_trajectories: Literal["none", "failed", "all"] = "none",
) -> SweepResult:
    """A Monte-Carlo or grid study (``hydroservo sweep``); with ``out`` it writes the sweep's files there."""

def analyze(
    scenario: Scenario | None = None,
    *,
    preset: str | None = None,
    positions: int = 9,
    at: list[float] | None = None,
) -> dict[str, Any]:
    """The plant linearised at rest (``hydroservo analyze``): modes, margins, design checks, a sine-dwell; shaped like analysis.json."""

def export_fmu(
    out: str | os.PathLike[str],
    scenario: Scenario | None = None,
    *,
    preset: str | None = None,
    part: Literal["closed-loop", "plant", "controller"] = "closed-loop",
    fmi: int = 2,
    library: str | os.PathLike[str] | None = None,
) -> os.PathLike[str]:
    """An FMI co-simulation FMU of the scenario's part (``hydroservo fmu``), written to ``out`` all or none; returns ``out``.

    ``library`` is libhydroservo_fmu.so (``cargo build --release -p hydroservo-fmu``), by default ``$HYDROSERVO_FMU_LIBRARY``.
    """
def identify(
    base: str | os.PathLike[str],
    data: list[str | os.PathLike[str]],
    fit: list[str],
    *,
    out: str | os.PathLike[str] | None = None,
    jobs: int | None = None,
    validate: str | os.PathLike[str] | None = None,
    segment: float | None = None,
) -> dict[str, Any]:
    """Fits scenario keys to measured logs (``hydroservo identify``); shaped like identify.json, with ``out`` its three files written there."""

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
