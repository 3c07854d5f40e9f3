"""The exceptions hydroservo raises. The extension module raises these very
classes; they live here so that they have real constructors and attributes."""

from __future__ import annotations


class HydroservoError(Exception):
    """Base class of every hydroservo error. Raised as itself when a command
    fails for another reason than its input or a diverged run (for example
    when an output file cannot be written)."""


class ScenarioError(HydroservoError, ValueError):
    """Bad input: what the command line reports with exit code 2.

    ``str(error)`` is the message the command line prints. For a value out
    of its physical range, ``key``, ``value`` and ``allowed`` name the key,
    the offending value (in the key's unit) and the allowed range in words;
    they are ``None`` for other input errors (syntax, unknown keys, missing
    files).
    """

    def __init__(
        self,
        message: str,
        key: str | None = None,
        value: str | None = None,
        allowed: str | None = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.key = key
        self.value = value
        self.allowed = allowed


class SimulationDiverged(HydroservoError, RuntimeError):
    """A run that stopped: the state became non-finite (``variable`` names the
    first non-finite state variable) or the adaptive integrator gave up
    (``variable`` is ``None``). ``time`` is when, in seconds."""

    def __init__(self, message: str, time: float, variable: str | None) -> None:
        super().__init__(message)
        self.message = message
        self.time = time
        self.variable = variable


class ClaimsFailed(HydroservoError):
    """``reproduce(check=True)`` found claims that do not hold. ``claims`` holds
    every claim (as ``reproduce`` returns them), ``failed`` those that fail."""

    def __init__(self, message: str, claims: list[dict]) -> None:
        super().__init__(message)
        self.message = message
        self.claims = claims
        self.failed = [c for c in claims if not c["pass"]]


class InternalError(HydroservoError, RuntimeError):
    """A bug in hydroservo: Rust code panicked. The panic is caught at the
    boundary, so the interpreter goes on; the message is the panic's."""


class HydroservoWarning(UserWarning):
    """What ``hydroservo run`` prints on stderr: a legal but suspicious
    choice, a valve saturated for much of the run, or a finding of the loop
    checks (an unstable linear loop, a margin below its design, error poles
    above the coupled modes). The message is the command line's line,
    starting with ``warning:`` or ``error:``."""
