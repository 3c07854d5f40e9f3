"""The GIL is released while simulating: threads run scenarios in parallel
and give the same results as a serial loop."""

from __future__ import annotations

import os
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import hydroservo
from conftest import assert_same_run, shortened

SEEDS = [1, 2, 3, 4]
# Long enough (about 0.1 s of simulation per run here) that thread start-up
# and the machine's noise are small against it.
DURATION = 30.0


def scenario(seed: int) -> dict:
    s = shortened("fig7-aflsc-lab", DURATION)
    s["seed"] = seed
    return s


def serial(scenarios):
    start = time.perf_counter()
    results = [hydroservo.run(s) for s in scenarios]
    return results, time.perf_counter() - start


def threaded(scenarios):
    with ThreadPoolExecutor(max_workers=len(scenarios)) as pool:
        start = time.perf_counter()
        results = list(pool.map(hydroservo.run, scenarios))
        return results, time.perf_counter() - start


def test_four_threads_match_a_serial_loop_in_less_time():
    scenarios = [scenario(seed) for seed in SEEDS]
    loop, _ = serial(scenarios)
    # the seeds matter: the laboratory's noise differs
    assert not np.array_equal(loop[0].trajectory["x1_meas"], loop[1].trajectory["x1_meas"])
    par, wall = threaded(scenarios)
    for a, b in zip(loop, par):
        assert_same_run(a, b)
    # Concurrency: with the GIL held the runs' simulations could not overlap,
    # and their times would add up to at most the wall time.
    cores = len(os.sched_getaffinity(0))
    overlap = sum(r.elapsed for r in par) / wall
    print(f"simulation time / wall time of the threads: {overlap:.2f}")
    if cores >= 2:
        assert overlap > 1.5, overlap
    # Speed: the best of each, over rounds of a loop and threads back to back,
    # until the threads win or eight rounds have run (other work on the
    # machine slows either at times). This needs the cores free, as in CI:
    # while other processes keep both busy, threads cannot win.
    rounds = []
    while len(rounds) < 8:
        rounds.append((serial(scenarios)[1], threaded(scenarios)[1]))
        serial_s = min(r[0] for r in rounds)
        threaded_s = min(r[1] for r in rounds)
        if len(rounds) >= 2 and threaded_s < 0.8 * serial_s:
            break
    print(f"serial {serial_s:.3f} s, 4 threads {threaded_s:.3f} s on {cores} cores: {threaded_s / serial_s:.2f}x")
    if cores >= 2:
        assert threaded_s < 0.8 * serial_s, (serial_s, threaded_s)
    else:
        # One core cannot run two at once; threads must still not cost more.
        assert threaded_s < 1.2 * serial_s, (serial_s, threaded_s)
