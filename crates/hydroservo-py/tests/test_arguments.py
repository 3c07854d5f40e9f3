"""Arguments: a wrong type names the argument, the command line's limits
hold, one line of TOML is TOML, and a sweep none of whose samples ran says
so as a warning."""

from __future__ import annotations

import warnings

import pytest

import hydroservo


@pytest.mark.parametrize(
    "call, named",
    [
        (lambda: hydroservo.run(preset=5), "preset: expected a str"),
        (lambda: hydroservo.sweep(preset="fig7-robustness", shard=3), 'shard: expected a str "I/N"'),
        (lambda: hydroservo.sweep(preset="fig7-robustness", jobs="2"), "jobs: expected an int, not str '2'"),
        (lambda: hydroservo.sweep(preset="fig7-robustness", jobs=True), "jobs: expected an int, not bool"),
        (lambda: hydroservo.analyze(preset="fig7-flsc-sim", positions="3"), "positions: expected an int"),
        (lambda: hydroservo.analyze(preset="fig7-flsc-sim", at=[0.1, "a"]), "at[1]: expected a number [m], not str"),
        (lambda: hydroservo.reproduce(out=5), "out: expected a path"),
        (lambda: hydroservo.show(5), "name: expected a str"),
        (lambda: hydroservo.sweep(preset="fig7-robustness", keep_trajectories=1), "keep_trajectories: expected"),
        (lambda: hydroservo.run(preset="open-loop-sine", seed=3), "run(): got an unexpected keyword argument 'seed'"),
    ],
)
def test_a_wrong_type_names_the_argument(call, named):
    with pytest.raises(TypeError) as e:
        call()
    assert named in str(e.value)


def test_the_command_lines_limits_hold():
    with pytest.raises(hydroservo.ScenarioError, match=r"positions = 2000: must be in \[1, 1000\]"):
        hydroservo.analyze(preset="fig7-flsc-sim", positions=2000)
    for call in (
        lambda: hydroservo.sweep(preset="fig7-robustness", jobs=2000),
        lambda: hydroservo.reproduce(jobs=2000),
    ):
        with pytest.raises(hydroservo.ScenarioError, match=r"jobs = 2000: must be in \[1, 1024\]"):
            call()


def test_one_line_of_toml_is_toml_not_a_path():
    r = hydroservo.run('name = "one-line"')
    assert r.name == "one-line"
    with pytest.raises(hydroservo.ScenarioError, match="duration = -1"):
        hydroservo.run("duration = -1.0")
    # A file name is still a file name.
    with pytest.raises(hydroservo.ScenarioError, match="no-such.toml"):
        hydroservo.run("no-such.toml")


def test_a_sweep_in_which_no_sample_ran_warns(tmp_path):
    base = hydroservo.show("fig7-aflsc-lab").replace("duration = 12.0", "duration = 0.3")
    base = base.replace("start = 1.0\nend = 12.0", "start = 0.1\nend = 0.3").replace(
        "start = 9.0\nend = 12.0", "start = 0.2\nend = 0.3"
    )
    (tmp_path / "base.toml").write_text(base)
    sweep = (
        f'[sweep]\nbase = "{tmp_path / "base.toml"}"\nsamples = 3\nseed = 1\n'
        # Oil this stiff is a mode too fast for the integrator's step: every sample is invalid.
        '[[sweep.vary]]\nkey = "hss1.cylinder.bulk_modulus"\ndistribution = "grid"\nvalues = [5e12]\n'
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        r = hydroservo.sweep(sweep)
    assert r.warnings[-1] == (
        "warning: no sample of the 3 ran to the end (0 diverged, 3 invalid): the detail column of the samples says why"
    )
    assert [str(w.message) for w in caught if issubclass(w.category, hydroservo.HydroservoWarning)] == r.warnings


def test_a_sweep_warns_of_a_key_without_effect(tmp_path):
    base = hydroservo.show("fig7-aflsc-lab").replace("duration = 12.0", "duration = 0.2")
    base = base.replace("start = 1.0\nend = 12.0", "start = 0.1\nend = 0.2").replace(
        "start = 9.0\nend = 12.0", "start = 0.1\nend = 0.2"
    )
    base = base.replace("spool_dynamics = true", "spool_dynamics = false")
    assert "spool_dynamics = false" in base
    (tmp_path / "base.toml").write_text(base)
    sweep = (
        f'[sweep]\nbase = "{tmp_path / "base.toml"}"\nsamples = 2\nseed = 1\n'
        '[[sweep.vary]]\nkey = "hss1.valve.spool_frequency_hz"\ndistribution = "uniform"\nlow = 50.0\nhigh = 150.0\n'
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        r = hydroservo.sweep(sweep)
    assert any("hss1.valve.spool_frequency_hz has no effect on this scenario" in w for w in r.warnings), r.warnings
    assert [str(w.message) for w in caught if issubclass(w.category, hydroservo.HydroservoWarning)] == r.warnings
