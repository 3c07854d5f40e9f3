"""Ctrl-C and SIGTERM during a call, in a child interpreter that the test
signals: the call stops within 0.2 s with KeyboardInterrupt (or the
process ends by SIGTERM), and an output directory holds what it held
before, with no partial file."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import hydroservo

# A 24,000 s single-axis run: many seconds to the end even at the preset's
# one RK4 step per sample, so an interruption after a second is one in the
# middle.
LONG_RUN = """
import time, hydroservo
s = hydroservo.show("single-rod-pid-step").replace("duration = 6.0", "duration = 24000.0")
s = s.replace('name = "single-rod-pid-step"', 'name = "long"\\nrecord_every = 10000')
print("start", flush=True)
try:
    hydroservo.run(s)
    print("finished", flush=True)
except KeyboardInterrupt:
    print(f"caught {time.monotonic()!r}", flush=True)
"""

# 400 samples of a base (argv[2]) that keep their trajectories: a sweep
# of many seconds on two cores.
SWEEP = """
import sys, time, hydroservo
sweep = f'''[sweep]
base = "{sys.argv[2]}"
samples = 400
seed = 1
[[sweep.vary]]
key = "plant.arm.payload"
distribution = "uniform"
low = 10.0
high = 30.0
'''
print("start", flush=True)
try:
    hydroservo.sweep(sweep, out=sys.argv[1], keep_trajectories="all")
    print("finished", flush=True)
except KeyboardInterrupt:
    print(f"caught {time.monotonic()!r}", flush=True)
"""


def fig7_cut(path: Path, duration: float) -> Path:
    """fig7-aflsc-lab cut to `duration` s, its windows inside, at `path`."""
    base = hydroservo.show("fig7-aflsc-lab").replace("duration = 12.0", f"duration = {duration}")
    base = base.replace("start = 1.0\nend = 12.0", f"start = 0.1\nend = {duration}")
    base = base.replace("start = 9.0\nend = 12.0", f"start = 0.2\nend = {duration}")
    path.write_text(base)
    return path


def child(code: str, *args: str) -> subprocess.Popen[str]:
    p = subprocess.Popen([sys.executable, "-c", textwrap.dedent(code), *args], stdout=subprocess.PIPE, text=True)
    assert p.stdout is not None
    assert p.stdout.readline().strip() == "start"
    return p


def files(out: Path) -> dict[str, bytes]:
    """Every file under `out` with its bytes, but the directory's lock file."""
    return {
        str(p.relative_to(out)): p.read_bytes()
        for p in sorted(out.rglob("*"))
        if p.is_file() and p.name != ".hydroservo.lock"
    }


def interrupted_after(p: subprocess.Popen[str], seconds: float, sig: int) -> tuple[str, float, int]:
    """Sends `sig` after `seconds`; the child's next line, the time it was
    sent (time.monotonic, one clock for both processes) and its exit code."""
    time.sleep(seconds)
    sent = time.monotonic()
    p.send_signal(sig)
    assert p.stdout is not None
    line = p.stdout.readline().strip()
    return line, sent, p.wait(timeout=60)


def test_ctrl_c_stops_a_long_run_within_0_2_s():
    p = child(LONG_RUN)
    line, sent, code = interrupted_after(p, 1.0, signal.SIGINT)
    assert line.startswith("caught"), line
    latency = float(line.split()[1]) - sent
    print(f"Ctrl-C to KeyboardInterrupt: {latency * 1e3:.1f} ms")
    assert latency < 0.2, latency
    assert code == 0


def earlier_sweep(out: Path) -> dict[str, bytes]:
    """A small finished sweep in `out`: the set an interrupted one must leave."""
    base = fig7_cut(out.parent / "small.toml", 0.3)
    sweep = (
        f'[sweep]\nbase = "{base}"\nsamples = 3\nseed = 5\n'
        '[[sweep.vary]]\nkey = "hss1.cylinder.coulomb_friction"\ndistribution = "uniform"\nlow = 100.0\nhigh = 300.0\n'
    )
    hydroservo.sweep(sweep, out=out, keep_trajectories="all")
    before = files(out)
    assert any(f.startswith("samples/000002/") for f in before)
    return before


def test_ctrl_c_during_a_sweep_leaves_the_old_files_and_no_partial_one(tmp_path):
    out = tmp_path / "o"
    before = earlier_sweep(out)
    p = child(SWEEP, str(out), str(fig7_cut(tmp_path / "long.toml", 2.0)))
    line, sent, code = interrupted_after(p, 1.5, signal.SIGINT)
    assert line.startswith("caught"), line
    latency = float(line.split()[1]) - sent
    print(f"Ctrl-C to KeyboardInterrupt in a sweep: {latency * 1e3:.1f} ms")
    assert latency < 0.2, latency
    assert code == 0
    assert files(out) == before
    assert [n for n in os.listdir(out) if ".partial-" in n or ".old-" in n] == []


def test_sigterm_during_a_sweep_ends_the_process_and_leaves_no_partial_file(tmp_path):
    out = tmp_path / "o"
    before = earlier_sweep(out)
    p = child(SWEEP, str(out), str(fig7_cut(tmp_path / "long.toml", 2.0)))
    line, _, code = interrupted_after(p, 1.5, signal.SIGTERM)
    assert line == "", line
    assert code == -signal.SIGTERM, code
    assert files(out) == before
    assert [n for n in os.listdir(out) if ".partial-" in n or ".old-" in n] == []


def test_a_handler_of_the_users_own_is_kept(tmp_path):
    seen = []
    previous = signal.signal(signal.SIGTERM, lambda *a: seen.append(a))
    try:
        hydroservo.run(preset="open-loop-sine")
        assert signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL
    finally:
        signal.signal(signal.SIGTERM, previous)
    # The default is restored after a call that installed its own.
    hydroservo.run(preset="open-loop-sine")
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL


FIRST_CALL = """
import hydroservo
print("start", flush=True)
try:
    for _ in range(50):
        hydroservo.run(preset="fig4-flsc-lab")
    print("finished", flush=True)
except KeyboardInterrupt:
    print("caught", flush=True)
"""


def test_ctrl_c_at_any_moment_of_the_first_calls_is_a_keyboard_interrupt():
    # The numpy arrays of the result are built after the run: a pending
    # Ctrl-C there once panicked in numpy's first import. At staggered
    # moments of the first calls it is a KeyboardInterrupt, never a panic.
    for k in range(8):
        p = subprocess.Popen(
            [sys.executable, "-c", FIRST_CALL], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
        )
        assert p.stdout is not None and p.stdout.readline().strip() == "start"
        time.sleep(0.013 * k)
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=60)
        assert out.strip() in ("caught", "finished"), (out, err)
        assert "Panic" not in err and "InternalError" not in err, err
        assert p.returncode == 0, err
