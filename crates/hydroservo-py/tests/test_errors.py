"""Each error class, its attributes, and the command line's messages."""

from __future__ import annotations

import threading

import pytest

import hydroservo
from conftest import run_cli

# An end stop of 1e15 N/m rings far beyond RK4's reach at h = 0.1 ms: the run
# blows up when the piston hits it, at 0.3 s. (A step too long for the
# hydraulic mode itself is refused before running.)
DIVERGING = (
    "duration = 2.0\n[plant]\nkind = \"actuator\"\n[hss1.cylinder]\nend_stop_stiffness = 1e15\n"
    "[hss1.reference]\nkind = \"none\"\n[hss1.control]\nkind = \"open-loop\"\nsignal = \"step\"\nfinal = 1.0\n"
)


def test_a_value_out_of_range_names_key_value_and_range(cli, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('duration = 2.0\n[hss1.valve]\nrated_flow_lpm = -40.0\n')
    with pytest.raises(hydroservo.ScenarioError) as caught:
        hydroservo.run(path)
    e = caught.value
    assert isinstance(e, ValueError) and isinstance(e, hydroservo.HydroservoError)
    assert e.key == "hss1.valve.rated_flow_lpm"
    assert e.value == "-40"
    assert e.allowed.startswith("finite and > 0")
    # the message is the one the command line prints, after "error: "
    done = run_cli(cli, "run", str(path), "--out", str(tmp_path / "out"))
    assert done.returncode == 2
    assert done.stderr.strip() == f"error: {e}".strip()


def test_a_dict_with_a_bad_value():
    with pytest.raises(hydroservo.ScenarioError) as caught:
        hydroservo.run({"duration": -1.0})
    assert (caught.value.key, caught.value.value) == ("duration", "-1")
    assert "scenario dict" in str(caught.value)


def test_syntax_and_unknown_keys_have_no_parameter(cli, tmp_path):
    path = tmp_path / "typo.toml"
    path.write_text("duration = 2.0\n[plant]\nsupply_presure_bar = 100.0\n")
    with pytest.raises(hydroservo.ScenarioError) as caught:
        hydroservo.run(path)
    e = caught.value
    assert (e.key, e.value, e.allowed) == (None, None, None)
    assert "supply_presure_bar" in str(e)
    done = run_cli(cli, "run", str(path), "--out", str(tmp_path / "out"))
    assert done.returncode == 2 and done.stderr.strip() == f"error: {e}".strip()
    with pytest.raises(hydroservo.ScenarioError, match="line 1"):
        hydroservo.run("duration = = 2\n")


def test_missing_files_and_presets(tmp_path):
    with pytest.raises(hydroservo.ScenarioError, match="cannot read scenario file"):
        hydroservo.run(tmp_path / "absent.toml")
    with pytest.raises(hydroservo.ScenarioError, match="no preset named"):
        hydroservo.run(preset="fig99")
    with pytest.raises(hydroservo.ScenarioError, match="no preset named"):
        hydroservo.show("fig99")
    with pytest.raises(hydroservo.ScenarioError):
        hydroservo.run()
    with pytest.raises(hydroservo.ScenarioError, match="not both"):
        hydroservo.run({}, preset="open-loop-sine")


def test_values_without_a_toml_form():
    with pytest.raises(TypeError):
        hydroservo.run(42)
    with pytest.raises(hydroservo.ScenarioError, match="hss1.reference.centre: a NoneType"):
        hydroservo.run({"hss1": {"reference": {"centre": None}}})
    with pytest.raises(hydroservo.ScenarioError, match="keys must be strings"):
        hydroservo.run({1: 2})


def test_a_diverged_run_gives_time_and_variable(cli, tmp_path):
    with pytest.raises(hydroservo.SimulationDiverged) as caught:
        hydroservo.run(DIVERGING)
    e = caught.value
    assert isinstance(e, RuntimeError) and isinstance(e, hydroservo.HydroservoError)
    assert 0.0 < e.time <= 2.0
    assert isinstance(e.variable, str) and e.variable
    assert f"non-finite at t = {e.time:g}" in str(e) or f"t = {e.time}" in str(e)
    assert e.variable in str(e)
    path = tmp_path / "diverging.toml"
    path.write_text(DIVERGING)
    done = run_cli(cli, "run", str(path), "--out", str(tmp_path / "out"))
    assert done.returncode == 1
    # the same stop, in the command line's words (it names the file's stem)
    assert done.stderr.strip() == "error: " + str(e).replace("scenario scenario:", "scenario diverging:")


def test_a_panic_is_an_internal_error_and_the_interpreter_goes_on():
    with pytest.raises(hydroservo.InternalError, match="hydroservo panicked: boom"):
        hydroservo._hydroservo._panic("boom")
    errors = []

    def in_thread():
        try:
            hydroservo._hydroservo._panic("in a thread")
        except hydroservo.InternalError as e:
            errors.append(e)

    t = threading.Thread(target=in_thread)
    t.start()
    t.join()
    assert len(errors) == 1
    assert hydroservo.run(preset="open-loop-sine").name == "open-loop-sine"


def test_claims_failed_carries_the_claims():
    claims = [{"id": "a", "pass": True}, {"id": "b", "pass": False}]
    e = hydroservo.ClaimsFailed("1 claim(s) failed", claims)
    assert e.failed == [claims[1]] and e.claims == claims


def test_an_out_path_that_is_a_file(tmp_path):
    taken = tmp_path / "taken"
    taken.write_text("x")
    with pytest.raises(hydroservo.ScenarioError, match="exists and is not a directory"):
        hydroservo.reproduce(out=taken)
    with pytest.raises(hydroservo.ScenarioError, match="exists and is not a directory"):
        hydroservo.sweep(preset="fig7-robustness", out=taken)
    assert taken.read_text() == "x"
