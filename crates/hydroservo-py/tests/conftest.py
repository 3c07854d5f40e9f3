"""Shared fixtures: the real `hydroservo` binary, and scenario texts."""

from __future__ import annotations

import os
import shutil
import subprocess
import tomllib
from pathlib import Path

import pytest

import hydroservo

REPO = Path(__file__).resolve().parents[3]


def _target_dir() -> Path:
    return Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))


@pytest.fixture(scope="session")
def cli() -> Path:
    """The command line binary: $HYDROSERVO_BIN, else the release build
    (built here if missing), so the tests compare against the real CLI."""
    if "HYDROSERVO_BIN" in os.environ:
        path = Path(os.environ["HYDROSERVO_BIN"])
        assert path.is_file(), f"HYDROSERVO_BIN={path} is not a file"
        return path
    path = _target_dir() / "release" / "hydroservo"
    if not path.is_file():
        cargo = shutil.which("cargo")
        assert cargo, "the tests need the hydroservo binary: set HYDROSERVO_BIN or install cargo"
        subprocess.run([cargo, "build", "--release", "-p", "hydroservo-cli", "--bin", "hydroservo"], cwd=REPO, check=True)
    return path


def run_cli(cli: Path, *args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(cli), *args], capture_output=True, text=True, cwd=cwd)


def shortened(name: str, duration: float) -> dict:
    """Preset `name` as a dict, cut to `duration` seconds (windows clipped)."""
    s = tomllib.loads(hydroservo.show(name))
    s["duration"] = duration
    for w in s.get("metrics", {}).get("windows", []):
        w["start"] = min(w["start"], duration / 2)
        w["end"] = min(w["end"], duration)
    return s


def assert_same_run(a: hydroservo.RunResult, b: hydroservo.RunResult) -> None:
    """Bit-identical trajectories (NaN where NaN), metrics and resolved scenarios."""
    import numpy as np

    assert list(a.trajectory) == list(b.trajectory)
    for name in a.trajectory:
        assert np.array_equal(a.trajectory[name], b.trajectory[name], equal_nan=True), name
    assert a.metrics == b.metrics
    assert a.scenario == b.scenario
