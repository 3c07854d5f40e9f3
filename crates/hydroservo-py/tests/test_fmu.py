"""The FMUs of `hydroservo fmu` in real importers: FMPy validates each part
for FMI 2 and 3 and simulates them against `hydroservo run`; libcosim (DNV's
FMI 2 co-simulation master) runs the plant and the controller FMUs of
fig3-flsc-sim connected output to input.

A master that exchanges values at communication points hands the plant the
command the controller computed one step earlier: the co-simulation is the
closed loop with every command delayed by one sample. The closed-loop FMU
runs exactly that loop (`command_delay_samples = 1`), so the bound on the
co-simulation's distance from `run` is that delayed loop's distance from
`run`, and the co-simulation must equal the delayed loop itself."""

from __future__ import annotations

import csv
import os
import shutil
import subprocess
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest

import hydroservo
from conftest import run_cli, shortened

fmpy = pytest.importorskip("fmpy")
from fmpy.fmi2 import FMU2Slave  # noqa: E402
from fmpy.model_description import read_model_description  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

PARTS = ["closed-loop", "plant", "controller"]
LIBRARY = "libhydroservo_fmu.so"


@pytest.fixture(scope="session")
def library(cli: Path) -> Path:
    """The FMU library: $HYDROSERVO_FMU_LIBRARY, else where `hydroservo fmu`
    looks for it: beside the binary, or in deps/ there (the release build
    of the command line leaves it there), the newer of the two."""
    if "HYDROSERVO_FMU_LIBRARY" in os.environ:
        candidates = [Path(os.environ["HYDROSERVO_FMU_LIBRARY"])]
    else:
        candidates = [cli.parent / LIBRARY, cli.parent / "deps" / LIBRARY]
    found = sorted((p for p in candidates if p.is_file()), key=lambda p: p.stat().st_mtime)
    assert found, f"{candidates}: build it with `cargo build --release -p hydroservo-fmu`"
    return found[-1]


@pytest.fixture(scope="session")
def export(cli: Path, library: Path, tmp_path_factory):
    """`hydroservo fmu` of (preset, part, fmi), each made once."""
    out = tmp_path_factory.mktemp("fmus")
    made: dict[tuple[str, str, int], Path] = {}

    def make(preset: str, part: str, fmi: int = 2) -> Path:
        key = (preset, part, fmi)
        if key not in made:
            path = out / f"{preset}-{part}-fmi{fmi}.fmu"
            env = {**os.environ, "HYDROSERVO_FMU_LIBRARY": str(library)}
            r = subprocess.run(
                [str(cli), "fmu", "--preset", preset, "--part", part, "--fmi", str(fmi), "--out", str(path), "--quiet"],
                capture_output=True,
                text=True,
                env=env,
            )
            assert r.returncode == 0, r.stderr
            made[key] = path
        return made[key]

    return make


@pytest.fixture(scope="session")
def trajectory(cli: Path, tmp_path_factory):
    """`hydroservo run --preset NAME`'s trajectory.csv as named columns."""
    cache: dict[str, dict[str, np.ndarray]] = {}

    def get(preset: str) -> dict[str, np.ndarray]:
        if preset not in cache:
            out = tmp_path_factory.mktemp(preset)
            r = run_cli(cli, "run", "--preset", preset, "--out", str(out), "--quiet")
            assert r.returncode == 0, r.stderr
            with open(out / "trajectory.csv") as f:
                rows = list(csv.reader(f))
            values = np.array(rows[1:], dtype=float)
            cache[preset] = {name: values[:, j] for j, name in enumerate(rows[0])}
        return cache[preset]

    return get


def slave(path: Path, name: str = "instance") -> tuple[FMU2Slave, dict[str, int], str]:
    md = read_model_description(str(path))
    unzipped = fmpy.extract(str(path))
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipped,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=name,
    )
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    return fmu, {v.name: v.valueReference for v in md.modelVariables}, unzipped


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("part", PARTS)
def test_fmpy_finds_no_problem(export, part: str, fmi: int) -> None:
    path = export("fig7-aflsc-lab", part, fmi)
    problems = validate_fmu(str(path))
    assert problems == [], problems
    md = read_model_description(str(path))
    assert md.fmiVersion == f"{fmi}.0"
    names = [v.name for v in md.modelVariables]
    assert "integrator.substeps" in names and "sample_rate" in names
    units = {u.name for u in md.unitDefinitions}
    assert {"m", "Pa", "bar"} <= units, units


@pytest.mark.parametrize("fmi", [2, 3])
def test_closed_loop_fmu_gives_the_trajectory(export, trajectory, fmi: int) -> None:
    run = trajectory("fig7-aflsc-lab")
    dt = run["t"][1] - run["t"][0]
    start = time.perf_counter()
    result = fmpy.simulate_fmu(str(export("fig7-aflsc-lab", "closed-loop", fmi)), output_interval=dt, stop_time=12.0)
    fmpy_s = time.perf_counter() - start
    assert len(result) == len(run["t"])
    worst = max(float(np.max(np.abs(result[name] - run[name]))) for name in run)
    assert worst <= 1e-9, worst
    start = time.perf_counter()
    hydroservo.run(preset="fig7-aflsc-lab")
    print(f"FMI {fmi}: max |FMU - run| = {worst:.3g}; 12 s of fig7 in FMPy {fmpy_s:.2f} s, run in process {time.perf_counter() - start:.2f} s")


def test_plant_fmu_driven_by_the_recorded_commands(export, trajectory) -> None:
    run = trajectory("open-loop-sine")
    fmu, vr, unzipped = slave(export("open-loop-sine", "plant"))
    dt = run["t"][1] - run["t"][0]
    names = ["x1", "x2", "pA1", "pB1", "pA2", "pB2"]
    got = np.zeros((len(run["t"]), len(names)))
    got[0] = fmu.getReal([vr[n] for n in names])
    for k in range(len(run["t"]) - 1):
        fmu.setReal([vr["u1"], vr["u2"]], [run["u1"][k], run["u2"][k]])
        fmu.doStep(currentCommunicationPoint=k * dt, communicationStepSize=dt)
        got[k + 1] = fmu.getReal([vr[n] for n in names])
    fmu.terminate()
    fmu.freeInstance()
    shutil.rmtree(unzipped, ignore_errors=True)
    for j, name in enumerate(names):
        assert np.max(np.abs(got[:, j] - run[name])) <= 1e-9 * max(1.0, np.max(np.abs(run[name]))), name


def test_rollback_reset_and_two_instances(export) -> None:
    path = export("fig3-flsc-sim", "closed-loop")
    a, vr, dir_a = slave(path, "a")
    b, _, dir_b = slave(path, "b")
    outputs = [vr[n] for n in ["x1", "v2", "pA1", "u2", "nu1"]]
    dt = 1 / 5000
    start = a.getReal(outputs)
    a.doStep(0.0, 100 * dt)
    assert b.getReal(outputs) == start, "a step of one instance leaves the other as it was"
    state = a.getFMUstate()
    a.doStep(100 * dt, 50 * dt)
    first = a.getReal(outputs)
    a.setFMUstate(state)
    a.doStep(100 * dt, 50 * dt)
    assert a.getReal(outputs) == first, "a rolled-back step repeats bit for bit"
    a.freeFMUstate(state)
    b.doStep(0.0, 150 * dt)
    assert b.getReal(outputs) == first, "one step of 150 samples is 100 then 50"
    a.reset()
    a.setupExperiment(startTime=0.0)
    a.enterInitializationMode()
    a.exitInitializationMode()
    assert a.getReal(outputs) == start, "reset starts over"
    for fmu, d in [(a, dir_a), (b, dir_b)]:
        fmu.terminate()
        fmu.freeInstance()
        shutil.rmtree(d, ignore_errors=True)


def test_a_step_that_is_not_a_multiple_of_the_sample_period_is_refused(export, capsys) -> None:
    fmu, _, unzipped = slave(export("fig3-flsc-sim", "plant"))
    with pytest.raises(Exception, match="fmi2DoStep"):
        fmu.doStep(0.0, 1.5 / 5000)
    assert "not a whole multiple of the internal step" in capsys.readouterr().out
    fmu.freeInstance()
    shutil.rmtree(unzipped, ignore_errors=True)


def test_a_parameter_changes_the_scenario_as_the_file_would(export) -> None:
    """integrator.substeps = 4 set in the FMU gives what the file with
    that key gives to `run`."""
    s = shortened("fig3-flsc-sim", 0.5)
    s["integrator"]["substeps"] = 4
    r = hydroservo.run(s)
    result = fmpy.simulate_fmu(
        str(export("fig3-flsc-sim", "closed-loop")),
        output_interval=1 / 5000,
        stop_time=0.5,
        start_values={"integrator.substeps": 4},
    )
    for name in ["x1", "pA2", "u1"]:
        assert np.max(np.abs(result[name] - r.trajectory[name])) <= 1e-9, name


def test_an_ab3_fmu_steps_as_run_does(library: Path, tmp_path) -> None:
    """A closed loop integrated by AB3 (two SSPRK3 steps, then one
    evaluation a step, started afresh in each communication step) gives
    `run`'s trajectory under FMPy: the history never spans a doStep."""
    s = shortened("pump-servo-step", 0.5)
    s["integrator"] = {"method": "ab3", "substeps": 10}
    r = hydroservo.run(s)
    assert r.metrics["rhs_evaluations"] == 14 * 500
    fmu = hydroservo.export_fmu(tmp_path / "ab3.fmu", s, library=library)
    result = fmpy.simulate_fmu(str(fmu), output_interval=1 / 1000, stop_time=0.5)
    for name in ["x1", "pA1", "pS", "u1"]:
        assert np.max(np.abs(result[name] - r.trajectory[name])) <= 1e-9, name


def cosimulation(plant: Path, controller: Path, steps: int, dt: float, names: list[str]) -> np.ndarray:
    """libcosim's fixed-step master: plant outputs `*_meas` to the
    controller's inputs, the controller's `u<i>` to the plant's."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_step_size(round(dt * 1e9))
    p = ex.add_local_slave(CosimLocalSlave(str(plant), "plant"))
    c = ex.add_local_slave(CosimLocalSlave(str(controller), "controller"))
    pv = {v.name.decode(): v.reference for v in ex.slave_variables(p)}
    cv = {v.name.decode(): v.reference for v in ex.slave_variables(c)}
    connected = [n for n in cv if n.endswith("_meas")]
    assert connected and all(n in pv for n in connected), connected
    for n in connected:
        ex.connect_real_variables(p, pv[n], c, cv[n])
    for n in [n for n in cv if n.startswith("u") and n[1:].isdigit()]:
        ex.connect_real_variables(c, cv[n], p, pv[n])
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    out = np.zeros((steps, len(names)))
    refs = [pv[n] for n in names]
    for k in range(steps):
        assert ex.step()
        out[k] = observer.last_real_values(p, refs)
    return out


def test_plant_and_controller_cosimulated_by_libcosim(export, trajectory) -> None:
    pytest.importorskip("libcosimpy")
    run = trajectory("fig3-flsc-sim")
    dt = run["t"][1] - run["t"][0]
    steps = len(run["t"]) - 1
    names = ["x1", "x2", "v1", "v2", "pA1", "pB1", "pA2", "pB2"]
    cosim = cosimulation(export("fig3-flsc-sim", "plant"), export("fig3-flsc-sim", "controller"), steps, dt, names)
    delayed = fmpy.simulate_fmu(
        str(export("fig3-flsc-sim", "closed-loop")),
        output_interval=dt,
        stop_time=run["t"][-1],
        start_values={"command_delay_samples": 1},
    )
    for j, name in enumerate(names):
        exact = run[name][1:]
        late = delayed[name][1:]
        bound = float(np.max(np.abs(late - exact)))
        error = float(np.max(np.abs(cosim[:, j] - exact)))
        scale = max(1.0, float(np.max(np.abs(exact))))
        assert np.max(np.abs(cosim[:, j] - late)) <= 1e-9 * scale, f"{name}: the co-simulation is the delayed loop"
        assert error <= bound + 1e-9 * scale, f"{name}: {error} beyond the delay's {bound}"
        assert bound > 0.0, f"{name}: a delay that changes nothing cannot bound anything"
        print(f"{name}: max |co-simulation - run| = {error:.4g}, one-sample delay bound {bound:.4g}")


def test_export_fmu_from_python(library: Path, export, tmp_path) -> None:
    out = hydroservo.export_fmu(tmp_path / "p.fmu", preset="fig3-flsc-sim", part="plant", library=library)
    assert Path(out) == tmp_path / "p.fmu"
    assert validate_fmu(str(out)) == []
    same = read_model_description(str(export("fig3-flsc-sim", "plant"))).guid
    assert read_model_description(str(out)).guid == same, "the GUID is a hash of the content, not of the date"
    with zipfile.ZipFile(out) as z:
        assert "binaries/linux64/fig3_flsc_sim_plant.so" in z.namelist()
    with pytest.raises(hydroservo.HydroservoError, match="allowed are closed-loop, plant, controller"):
        hydroservo.export_fmu(tmp_path / "q.fmu", preset="fig3-flsc-sim", part="valve", library=library)
    with pytest.raises(hydroservo.HydroservoError, match="open-loop"):
        hydroservo.export_fmu(tmp_path / "q.fmu", preset="open-loop-sine", part="controller", library=library)
    assert not (tmp_path / "q.fmu").exists()


def test_an_fmu_holds_the_csv_signals_its_scenario_reads(cli, library, tmp_path) -> None:
    """The open-loop command from a CSV file travels in resources/: the FMU
    gives `run`'s trajectory wherever it is unpacked."""
    import math

    src = tmp_path / "src"
    src.mkdir()
    (src / "u.csv").write_text("".join(f"{k * 1e-3},{0.3 * math.sin(0.05 * k)}\n" for k in range(201)))
    (src / "s.toml").write_text(
        'duration = 0.2\n[plant]\nkind = "actuator"\n[hss1.reference]\nkind = "none"\n'
        '[hss1.control]\nkind = "open-loop"\nsignal = "csv"\nfile = "u.csv"\n'
    )
    r = run_cli(cli, "run", "s.toml", "--out", str(tmp_path / "o"), "--quiet", cwd=src)
    assert r.returncode == 0, r.stderr
    with open(tmp_path / "o" / "trajectory.csv") as f:
        rows = list(csv.reader(f))
    run = np.array(rows[1:], dtype=float)
    env = {**os.environ, "HYDROSERVO_FMU_LIBRARY": str(library)}
    fmu = tmp_path / "s.fmu"
    r = subprocess.run([str(cli), "fmu", "s.toml", "--out", str(fmu)], cwd=src, capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    with zipfile.ZipFile(fmu) as z:
        assert "resources/signals/1-u.csv" in z.namelist()
    shutil.rmtree(src)
    result = fmpy.simulate_fmu(str(fmu), output_interval=run[1, 0] - run[0, 0], stop_time=0.2)
    for j, name in enumerate(rows[0]):
        assert np.max(np.abs(result[name] - run[:, j])) <= 1e-9, name
