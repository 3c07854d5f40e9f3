"""How long `hydroservo.run` takes against the command line's own
simulation time, on one preset (default fig7-aflsc-lab).

The command line reports "simulated in X ms": the time of `run::run` (the
simulation and its columns), without reading the scenario or writing
files. The Python figure is the wall time of the whole call: reading and
checking the scenario, the same simulation, and the arrays and dicts of
the result. Calls alternate between the two so that the machine's other
load hits both alike; medians over the repetitions.

    python crates/hydroservo-py/benches/run_speed.py --cli target/release/hydroservo
"""

from __future__ import annotations

import argparse
import re
import statistics
import subprocess
import tempfile
import time

import hydroservo

SIMULATED = re.compile(r"simulated in ([0-9.]+) ms")


def cli_ms(cli: str, preset: str, out: str) -> float:
    done = subprocess.run([cli, "run", "--preset", preset, "--out", out], capture_output=True, text=True, check=True)
    m = SIMULATED.search(done.stdout)
    if not m:
        raise SystemExit(f"no 'simulated in' in the command line's output:\n{done.stdout}")
    return float(m.group(1))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cli", required=True, help="the hydroservo binary (a release build)")
    ap.add_argument("--preset", default="fig7-aflsc-lab")
    ap.add_argument("--repeat", type=int, default=30)
    args = ap.parse_args()
    hydroservo.run(preset=args.preset)  # warm: page in the library
    cli, wall, inside = [], [], []
    with tempfile.TemporaryDirectory() as out:
        for _ in range(args.repeat):
            cli.append(cli_ms(args.cli, args.preset, out))
            start = time.perf_counter()
            r = hydroservo.run(preset=args.preset)
            wall.append((time.perf_counter() - start) * 1e3)
            inside.append(r.elapsed * 1e3)
    med = statistics.median
    print(f"{args.preset}, {args.repeat} calls each, median (min):")
    print(f"  command line, simulated in      {med(cli):7.2f} ms ({min(cli):.2f})")
    print(f"  hydroservo.run, whole call      {med(wall):7.2f} ms ({min(wall):.2f})")
    print(f"  hydroservo.run, its simulation  {med(inside):7.2f} ms ({min(inside):.2f})")
    print(f"  whole call / command line: {med(wall) / med(cli):.3f} (medians), {min(wall) / min(cli):.3f} (minima)")
    overhead = [w - i for w, i in zip(wall, inside)]
    print(f"  outside the simulation (scenario, arrays, metrics): {med(overhead):.2f} ms")


if __name__ == "__main__":
    main()
