"""Argument types checked before a call reaches the extension, so that a
wrong type names the argument (``jobs: expected an int, not str``) instead
of the bare ``'str' object cannot be interpreted as an integer``."""

from __future__ import annotations

import functools
import inspect
import os
from numbers import Real
from typing import Any, Callable

# Each keyword argument's accepted types and their name in the message.
_EXPECTED: dict[str, tuple[tuple[type, ...], str]] = {
    "preset": ((str,), "a str, a name from presets()"),
    "name": ((str,), "a str, a name from presets()"),
    "out": ((str, os.PathLike), "a path (str or pathlib.Path)"),
    "jobs": ((int,), "an int"),
    "positions": ((int,), "an int"),
    "shard": ((str,), 'a str "I/N", e.g. "0/4"'),
    "keep_trajectories": ((str,), '"none", "failed" or "all"'),
    "check": ((bool,), "a bool"),
    "at": ((list, tuple), "a list of positions [m], one per axis"),
}


def _type_name(value: Any) -> str:
    return type(value).__name__


def _check(name: str, value: Any) -> None:
    if value is None or name not in _EXPECTED:
        return
    types, what = _EXPECTED[name]
    # bool is an int to Python, never a count of threads or points.
    if not isinstance(value, types) or (isinstance(value, bool) and bool not in types):
        raise TypeError(f"{name}: expected {what}, not {_type_name(value)} {value!r:.60}")
    if name == "at":
        for i, x in enumerate(value):
            if not isinstance(x, Real) or isinstance(x, bool):
                raise TypeError(f"at[{i}]: expected a number [m], not {_type_name(x)} {x!r:.60}")


def checked(f: Callable[..., Any]) -> Callable[..., Any]:
    """`f` with its arguments' types checked first (see `_EXPECTED`)."""
    signature = inspect.signature(f)

    @functools.wraps(f)
    def call(*args: Any, **kwargs: Any) -> Any:
        try:
            bound = signature.bind(*args, **kwargs)
        except TypeError as e:
            raise TypeError(f"{f.__name__}(): {e}") from None
        for name, value in bound.arguments.items():
            _check(name, value)
        return f(*args, **kwargs)

    return call
