"""`reproduce` and `sweep` against the command line's files."""

from __future__ import annotations

import csv
import json
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

import hydroservo
from conftest import run_cli, shortened


def test_reproduce_gives_the_cli_claims(cli, tmp_path):
    done = run_cli(cli, "reproduce", "--out", str(tmp_path / "cli"), "--quiet")
    assert done.returncode == 0, done.stderr
    expected = json.loads((tmp_path / "cli" / "claims.json").read_text())["claims"]
    claims = hydroservo.reproduce()
    assert claims == expected
    assert {c["id"] for c in claims} >= {"1a-hss1", "4a-hss2"}
    assert all(set(c) >= {"id", "measured", "threshold", "pass"} for c in claims)
    # with out: the whole reproduction is written, and the same claims come back
    written = hydroservo.reproduce(out=tmp_path / "py", check=True, jobs=2)
    assert written == expected
    assert (tmp_path / "py" / "report.html").is_file()
    assert json.loads((tmp_path / "py" / "claims.json").read_text())["claims"] == expected


def sweep_text(base: Path) -> str:
    return f"""[sweep]
name = "tiny"
base = "{base}"
samples = 4
seed = 5

[[sweep.vary]]
key = "hss1.cylinder.bulk_modulus"
distribution = "uniform"
low = 0.6e9
high = 1.0e9

[[sweep.limit]]
name = "half a millimetre"
metrics = ["hss1/whole run/max_abs_mm"]
max = 0.5
"""


def read_samples(path: Path) -> dict[str, list[str]]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: [r[k] for r in rows[1:]] for k, name in enumerate(rows[0])}


def test_sweep_gives_the_cli_samples_and_summary(cli, tmp_path):
    base = tmp_path / "base.toml"
    # the resolved text of a short laboratory run: a scenario file as any other
    base.write_text(hydroservo.run(shortened("fig7-aflsc-lab", 0.5)).scenario)
    sweep_file = tmp_path / "tiny.toml"
    sweep_file.write_text(sweep_text(base))
    done = run_cli(cli, "sweep", str(sweep_file), "--out", str(tmp_path / "cli"), "--quiet")
    assert done.returncode == 0, done.stderr
    expected = read_samples(tmp_path / "cli" / "samples.csv")
    summary = json.loads((tmp_path / "cli" / "summary.json").read_text())

    r = hydroservo.sweep(sweep_file)
    assert r.name == "tiny"
    assert list(r.samples) == list(expected)
    assert r.samples["sample"].tolist() == [int(x) for x in expected["sample"]]
    assert r.samples["status"] == expected["status"] == ["ok"] * 4
    columns = list(expected)
    detail = columns.index("detail")
    assert columns[detail + 1 :] == [
        "hss1/valve_saturated_fraction",
        "hss1/cavitation_s",
        "hss2/valve_saturated_fraction",
        "hss2/cavitation_s",
        "diverged",
    ]
    for name in columns[2:detail] + columns[detail + 1 : -1]:
        got, want = r.samples[name], np.array([float(x) for x in expected[name]])
        assert np.array_equal(got, want, equal_nan=True), name
    assert r.samples["detail"] == expected["detail"]
    assert r.samples["diverged"].tolist() == [x == "true" for x in expected["diverged"]]
    assert r.summary["warnings"]["diverged"] == sum(r.samples["diverged"])
    assert r.summary == summary
    assert r.meta == json.loads((tmp_path / "cli" / "sweep.json").read_text())

    # the same sweep as text and as a dict, and written with out
    assert hydroservo.sweep(sweep_text(base)).summary == summary
    assert hydroservo.sweep(tomllib.loads(sweep_text(base))).summary == summary
    written = hydroservo.sweep(sweep_file, out=tmp_path / "py", jobs=1)
    assert written.summary == summary
    assert (tmp_path / "py" / "samples.csv").read_bytes() == (tmp_path / "cli" / "samples.csv").read_bytes()
    # a shard is its part of the samples
    half = hydroservo.sweep(sweep_file, shard="1/2")
    assert half.samples["sample"].tolist() == [2, 3]
    metric = columns[detail - 1]
    assert math.isclose(half.samples[metric][0], r.samples[metric][2])


def test_sweep_arguments_are_checked(tmp_path):
    with pytest.raises(hydroservo.ScenarioError, match="shard"):
        hydroservo.sweep(preset="fig7-robustness", shard="2/2")
    with pytest.raises(hydroservo.ScenarioError, match="keep_trajectories"):
        hydroservo.sweep(preset="fig7-robustness", keep_trajectories="some")
    with pytest.raises(hydroservo.ScenarioError, match="needs out"):
        hydroservo.sweep(preset="fig7-robustness", keep_trajectories="all")
    with pytest.raises(hydroservo.ScenarioError, match="no built-in sweep"):
        hydroservo.sweep(preset="nope")


def test_show_gives_built_in_sweeps_too():
    assert "[sweep]" in hydroservo.show("fig7-robustness")
    with pytest.raises(hydroservo.ScenarioError, match="sweeps: fig7-robustness"):
        hydroservo.show("nope")


def test_analyze_issues_its_findings_as_warnings():
    """linear-sim's margins below design: in `findings`, and each issued as
    a HydroservoWarning with the command line's line."""
    with pytest.warns(hydroservo.HydroservoWarning) as caught:
        a = hydroservo.analyze(preset="linear-sim", positions=3)
    lines = [str(w.message) for w in caught]
    assert lines == [f"{f['level']}: {f['message']}" for f in a["findings"]]
    assert lines and all("below the design's 6.02 dB" in line for line in lines)
