"""`analyze` against the command line's analysis.json."""

from __future__ import annotations

import json

import pytest

import hydroservo
from conftest import run_cli


def test_analyze_gives_the_cli_analysis(cli, tmp_path):
    done = run_cli(cli, "analyze", "--preset", "linear-sim", "--positions", "2", "--out", str(tmp_path), "--quiet")
    assert done.returncode == 0, done.stderr
    expected = json.loads((tmp_path / "analysis.json").read_text())
    a = hydroservo.analyze(preset="linear-sim", positions=2)
    assert a == expected
    mid = a["operating_points"][0]
    assert len(a["operating_points"]) == 3
    for axis in mid["axes"]:
        assert axis["gain_margin_continuous"] == pytest.approx(2.0, rel=1e-9)
    assert len(mid["modes"]) == 2


def test_analyze_refuses_positions_outside_the_stroke():
    with pytest.raises(hydroservo.ScenarioError) as e:
        hydroservo.analyze(preset="linear-sim", at=[0.3, 0.06])
    assert e.value.key == "--at (hss1)"
    with pytest.raises(hydroservo.ScenarioError):
        hydroservo.analyze(preset="linear-sim", positions=0)
