#!/usr/bin/env python3
"""Whole-process time of `hydroservo run --preset NAME` against the
simulation time the run reports for itself ("simulated in X ms"), both
measured on the same runs: prints the medians and their ratio.

    output_speed.py target/release/hydroservo [--preset open-loop-sine] [--runs 200]
"""

import argparse
import re
import statistics
import subprocess
import tempfile
import time


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("--preset", default="open-loop-sine")
    ap.add_argument("--runs", type=int, default=200)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as out:
        cmd = [a.binary, "run", "--preset", a.preset, "--out", out]
        for _ in range(5):
            subprocess.run(cmd, check=True, capture_output=True)
        whole, sim = [], []
        for _ in range(a.runs):
            t = time.perf_counter()
            p = subprocess.run(cmd, check=True, capture_output=True, text=True)
            whole.append((time.perf_counter() - t) * 1e3)
            sim.append(float(re.search(r"simulated in ([0-9.]+) ms", p.stdout).group(1)))
    w, s = statistics.median(whole), statistics.median(sim)
    print(f"{a.preset}: {a.runs} runs, whole process median {w:.2f} ms (min {min(whole):.2f}), "
          f"simulation median {s:.2f} ms (min {min(sim):.2f}), ratio {w / s:.2f}")


if __name__ == "__main__":
    main()
