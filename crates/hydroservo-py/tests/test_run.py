"""`hydroservo.run` against the command line, and its input forms."""

from __future__ import annotations

import csv
import json
import math
import tomllib
import warnings
from pathlib import Path

import numpy as np
import pytest

import hydroservo
from conftest import assert_same_run, run_cli, shortened


def read_csv(path: Path) -> dict[str, list[float]]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {name: [float(r[k]) for r in body] for k, name in enumerate(header)}


@pytest.mark.parametrize(
    "preset", ["fig7-aflsc-lab", "fig2-flpc-sim", "fig7-aflsc-lab-kalman", "pump-servo-flsc-lab", "three-link-flsc-sim"]
)
def test_a_preset_gives_the_cli_files(cli, tmp_path, preset):
    out = tmp_path / "out"
    done = run_cli(cli, "run", "--preset", preset, "--out", str(out), "--quiet")
    assert done.returncode == 0, done.stderr
    expected = read_csv(out / "trajectory.csv")
    r = hydroservo.run(preset=preset)
    assert list(r.trajectory) == list(expected)
    for name, column in expected.items():
        got = r.trajectory[name]
        assert got.dtype == np.float64 and got.ndim == 1 and len(got) == len(column), name
        want = np.array(column)
        assert np.allclose(got, want, rtol=1e-12, atol=0.0, equal_nan=True), name
        assert np.array_equal(np.isnan(got), np.isnan(want)), name
    assert r.metrics == json.loads((out / "metrics.json").read_text())
    assert r.scenario == (out / "scenario.toml").read_text()
    assert r.name == preset
    assert 0.0 < r.elapsed < 60.0


def test_a_dict_and_its_toml_text_are_one_scenario():
    text = hydroservo.show("fig2-flpc-sim")
    from_text = hydroservo.run(text)
    from_dict = hydroservo.run(tomllib.loads(text))
    assert_same_run(from_text, from_dict)
    assert len(from_text.trajectory["t"]) == 60001


def test_the_resolved_scenario_reruns_identically():
    first = hydroservo.run(shortened("fig7-aflsc-lab", 2.0))
    again = hydroservo.run(first.scenario)
    assert_same_run(first, again)
    # and it is what the command line writes: every default spelled out
    resolved = tomllib.loads(first.scenario)
    assert resolved["hss1"]["control"]["kind"] == "aflsc"
    assert "bulk_modulus" in resolved["hss1"]["cylinder"]


def test_paths_as_pathlib_and_as_str(tmp_path):
    text = hydroservo.show("open-loop-sine")
    path = tmp_path / "my-scenario.toml"
    path.write_text(text)
    by_text = hydroservo.run(text)
    assert_same_run(hydroservo.run(path), by_text)
    assert_same_run(hydroservo.run(str(path)), by_text)


def test_a_changed_key_changes_the_run():
    base = shortened("fig3-flsc-sim", 1.0)
    changed = shortened("fig3-flsc-sim", 1.0)
    changed["hss1"]["control"]["lambda"] = 3e-9
    a, b = hydroservo.run(base), hydroservo.run(changed)
    assert not np.array_equal(a.trajectory["e1"], b.trajectory["e1"])
    assert np.array_equal(a.trajectory["t"], b.trajectory["t"])


def test_numpy_scalars_in_a_dict():
    s = shortened("open-loop-sine", 1.0)
    plain = hydroservo.run(s)
    s["duration"] = np.float64(1.0)
    s["integrator"] = {**s.get("integrator", {}), "substeps": np.int64(plain_substeps(plain))}
    assert_same_run(hydroservo.run(s), plain)


def plain_substeps(r: hydroservo.RunResult) -> int:
    return tomllib.loads(r.scenario)["integrator"]["substeps"]


def test_metrics_are_shaped_like_metrics_json():
    r = hydroservo.run(preset="fig3-flsc-sim")
    m = r.metrics
    assert m["scenario"] == "fig3-flsc-sim"
    assert m["samples"] == len(r.trajectory["t"])
    names = [w["name"] for w in m["windows"]]
    assert names[0] == "whole run"
    settled = m["windows"][names.index("settled")]
    t, e = r.trajectory["t"], r.trajectory["e1"]
    inside = (t >= settled["start_s"]) & (t <= settled["end_s"])
    rms = math.sqrt(float(np.mean(e[inside] ** 2)))
    assert settled["axes"][0]["rms_m"] == pytest.approx(rms, rel=1e-9)
    assert settled["axes"][0]["samples"] == int(inside.sum())


def test_presets_and_show_match_the_cli(cli):
    listed = run_cli(cli, "list")
    assert listed.returncode == 0
    # the scenarios, up to the blank line before the built-in sweeps
    scenarios = listed.stdout.split("\n\n")[0].splitlines()
    names = [line.split()[0] for line in scenarios]
    p = hydroservo.presets()
    assert list(p) == names
    for line in scenarios:
        name = line.split()[0]
        assert line[len(name):].strip() == p[name]
    shown = run_cli(cli, "show", "fig7-aflsc-lab")
    assert hydroservo.show("fig7-aflsc-lab") == shown.stdout


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    r = hydroservo.run(shortened("open-loop-sine", 0.5))
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == list(r.trajectory)
    assert np.array_equal(df["x1"].to_numpy(), r.trajectory["x1"])


def test_a_pump_supply_gives_its_pressure_and_named_axes_their_names():
    r = hydroservo.run(preset="pump-servo-step")
    p_s = r.trajectory["pS"]
    assert p_s.min() < 0.9 * p_s[0] and abs(p_s[-1] - p_s[0]) < 0.05 * p_s[0]
    assert [a["axis"] for a in r.metrics["axes"]] == ["slide"]
    assert "cavA1" in r.trajectory and "[axis.slide.load]" in r.scenario


def test_the_loop_checks_reach_python_as_warnings():
    """A PI gain of 400 /m on the shipped single-rod axis: `run` issues the
    command line's error line as a HydroservoWarning and keeps it in
    `.warnings`; the shipped gains give none."""
    text = hydroservo.show("single-rod-pid-step").replace("k_p = 5.0", "k_p = 400.0")
    with pytest.warns(hydroservo.HydroservoWarning, match="the PID loop is unstable at x_p = 0.25 m") as caught:
        r = hydroservo.run(text)
    lines = [str(w.message) for w in caught]
    assert r.warnings == lines
    assert r.warnings[0].startswith("error: hss1.control: the PID loop is unstable")
    assert any(w.startswith("warning: hss1: the valve command was saturated") for w in r.warnings)
    with warnings.catch_warnings():
        warnings.simplefilter("error", hydroservo.HydroservoWarning)
        assert hydroservo.run(preset="single-rod-pid-step").warnings == []
