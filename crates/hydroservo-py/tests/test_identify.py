"""`identify` against the command line's identify.json: a run's own
trajectory.csv is the log, the base has HSS 1's rated flow 25 % high."""

from __future__ import annotations

import json

import pytest

import hydroservo
from conftest import run_cli

TRUTH = """
duration = 0.5
sample_rate = 1000.0
[integrator]
method = "rk4"
substeps = 4
[plant]
kind = "robot"
[hss1]
initial_position = 0.125
[hss1.reference]
kind = "none"
[hss1.control]
kind = "open-loop"
signal = "chirp"
amplitude = 0.3
f0 = 1.0
f1 = 8.0
[hss2]
initial_position = 0.06
[hss2.reference]
kind = "none"
[hss2.control]
kind = "open-loop"
signal = "sine"
amplitude = 0.2
frequency = 2.0
"""


def test_identify_recovers_the_truth_as_the_cli_does(cli, tmp_path):
    (tmp_path / "truth.toml").write_text(TRUTH)
    (tmp_path / "base.toml").write_text(TRUTH + "[hss1.valve]\nrated_flow_lpm = 50.0\n")
    done = run_cli(cli, "run", "truth.toml", "--out", "run", "--quiet", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    log = tmp_path / "run" / "trajectory.csv"
    r = hydroservo.identify(tmp_path / "base.toml", [log], ["hss1.valve.rated_flow_lpm"], out=tmp_path / "id")
    assert any("ignored: spool1" in w for w in r["warnings"]), r["warnings"]
    p = r["parameters"][0]
    assert p["key"] == "hss1.valve.rated_flow_lpm" and p["initial"] == 50.0
    assert p["estimate"] == pytest.approx(40.0, rel=1e-8)
    written = json.loads((tmp_path / "id" / "identify.json").read_text())
    assert written["parameters"] == r["parameters"]
    assert {f.name for f in (tmp_path / "id").iterdir()} >= {"identify.json", "fitted.toml", "identify.html"}


def test_identify_refuses_an_unknown_key(tmp_path):
    (tmp_path / "base.toml").write_text(TRUTH)
    (tmp_path / "log.csv").write_text("t,u1,x1,u2,x2\n0,0,0.1,0,0.06\n0.001,0,0.1,0,0.06\n")
    with pytest.raises(hydroservo.ScenarioError, match="no such key"):
        hydroservo.identify(tmp_path / "base.toml", [tmp_path / "log.csv"], ["hss1.valve.nope"])
