"""`analyze`'s loops checked by an independent tool, python-control.

`analysis.json` gives each linear loop's sampled open loop `L(z)` as the four
matrices of `ss(a, b, c, d, dt)`. From them python-control computes the
closed loop (`feedback`), its poles, its DC gain, its frequency response and
its step characteristics (`step_info`), and the numbers must be
`analysis.json`'s to 1e-6 relative: both tools use the same discretisation
(the exact zero-order hold of the plant, the PID's own recursion).

Where python-control's own routines cannot be used as they stand on these
loops, the test says so and works around them with python-control's
evaluation of the same system:

- `stability_margins(method='poly')` finds its crossings as roots of
  polynomials in z; for loops sampled a thousand times above their 2 rad/s
  bandwidth, with poles a hair from z = 1, the polynomials are so badly
  conditioned that most roots are spurious (|L| = 0.09 at a "gain
  crossover") and the true gain crossover is missed. Its candidates are kept
  for the gain margin only after checking, with python-control's `L(z)`,
  that each lies on the negative real axis, and the margin is `1 / |L|`
  evaluated there on the state space. Its 'frd' fallback interpolates
  the sharp resonance too coarsely (a gain margin of 2.80 for 2.14).
- `bandwidth()` evaluates a discrete system at z = j w rather than at
  exp(j w T).
For both, the crossings are solved with scipy's `brentq` on python-control's
frequency response of the system, on a log grid of 4000 frequencies (hydroservo's own grid is as fine).
"""

import json
import math
import subprocess

import control
import numpy as np
import pytest
from scipy.optimize import brentq

REL = 1e-6


def analysis(bin_path, tmp_path, preset):
    out = tmp_path / preset
    subprocess.run([str(bin_path), "analyze", "--preset", preset, "--out", str(out), "--quiet"], check=True)
    return json.loads((out / "analysis.json").read_text())


def loops(a):
    for op in a["operating_points"]:
        for ax in op["axes"]:
            if ax["open_loop"] is not None:
                yield ax


def system(ax):
    s = ax["open_loop"]
    n = len(s["b"])
    return control.ss(
        np.array(s["a"]).reshape(n, n),
        np.array(s["b"]).reshape(n, 1),
        np.array(s["c"]).reshape(1, n),
        np.array([[s["d"]]]),
        s["dt"],
    )


def evaluate(sys, w):
    """python-control's L(exp(j w T)), at one frequency or an array of them."""
    return np.asarray(sys(np.exp(1j * np.asarray(w) * sys.dt))).reshape(np.shape(w))


def crossings(sys, f, w_low, w_high):
    """Every root of f (vectorised over frequency) on a log grid, refined by brentq."""
    grid = np.geomspace(w_low, w_high, 4000)
    values = f(grid)
    roots = []
    for k in np.nonzero(np.sign(values[:-1]) != np.sign(values[1:]))[0]:
        roots.append(brentq(f, grid[k], grid[k + 1], xtol=1e-14, rtol=1e-15))
    return roots


def close(ours, theirs, what):
    assert theirs == pytest.approx(ours, rel=REL), f"{what}: hydroservo {ours}, python-control {theirs}"


@pytest.mark.parametrize("preset", ["single-rod-pid-step", "linear-sim", "pump-servo-step"])
def test_python_control_computes_the_same_margins_poles_bandwidth_and_step(cli, tmp_path, preset):
    a = analysis(cli, tmp_path, preset)
    checked = 0
    for ax in loops(a):
        sys = system(ax)
        dt = sys.dt
        nyquist = math.pi / dt
        w_low = 1e-3 * ax["formula_rad_s"]

        # Gain margin: python-control's polynomial candidates on the negative real axis.
        _, _, _, wpcs, _, _ = control.stability_margins(sys, returnall=True, method="poly")
        valid = []
        for w in np.atleast_1d(wpcs):
            if w <= 0:
                continue
            # The margin from the state space's own L at the crossing: the
            # polynomial's value there carries the conversion's rounding
            # (1e-6 on linear-sim), the frequency far less (3e-10).
            l_w = complex(evaluate(sys, w))
            if l_w.real < 0 and abs(l_w.imag) <= 1e-6 * abs(l_w):
                gm = 1.0 / abs(l_w)
                valid.append((abs(math.log(gm)), gm, w))
        if ax["undamped_resonance_rad_s"] is None:
            assert valid, f"{preset}: python-control found no phase crossover"
            _, gm, w_pc = min(valid)
            close(ax["gain_margin"], gm, f"{preset} x_p {ax['position_m']}: gain margin")
            close(ax["phase_crossover_rad_s"], w_pc, f"{preset}: phase crossover")

        # Phase margin at the gain crossover nearest zero margin.
        def mag(w):
            return np.abs(evaluate(sys, w)) - 1.0

        gcs = crossings(sys, mag, w_low, 0.999 * nyquist)
        pms = [((math.degrees(np.angle(complex(evaluate(sys, w)))) + 360.0) % 360.0 - 180.0, w) for w in gcs]
        pm, w_gc = min(pms, key=lambda p: abs(p[0]))
        close(ax["phase_margin_deg"], pm, f"{preset}: phase margin")
        close(ax["gain_crossover_rad_s"], w_gc, f"{preset}: gain crossover")

        # The closed loop: poles, DC gain, bandwidth, step.
        cl = control.feedback(sys, 1)
        theirs = sorted((p for p in cl.poles() if p.imag >= -1e-12), key=lambda p: (round(p.real, 9), p.imag))
        ours = sorted((complex(*p) for p in ax["closed_loop_poles_z"]), key=lambda p: (round(p.real, 9), p.imag))
        assert len(theirs) == len(ours)
        for p, q in zip(ours, theirs):
            assert abs(p - q) <= REL * max(abs(p), 1e-3), f"{preset}: pole {p} against {q}"
        # The mean chamber pressure of an equal-area cylinder leaking only
        # across its piston is a pole at z = 1 for any gain, reached by
        # neither the valve nor the position: as many such poles as the
        # plant (the first four states) has at 1 beyond its position
        # integrator are left out of the stability test, as hydroservo does.
        plant_poles = np.linalg.eigvals(np.array(ax["open_loop"]["a"])[:4, :4])
        hidden = max(sum(abs(p - 1) < 1e-7 for p in plant_poles) - 1, 0)
        poles = sorted(cl.poles(), key=lambda p: abs(p - 1))
        skip = sum(abs(p - 1) < 1e-7 for p in poles[:hidden])
        radius = max(abs(p) for p in poles[skip:])
        close(ax["closed_loop_spectral_radius"], radius, f"{preset}: closed-loop spectral radius")
        assert (radius < 1.0) == ax["stable"]
        dc = abs(complex(cl.dcgain()))
        level = dc * 10 ** (-3.0 / 20.0)
        bws = crossings(cl, lambda w: np.abs(evaluate(cl, w)) - level, w_low, 0.999 * nyquist)
        close(ax["bandwidth_rad_s"], bws[0], f"{preset}: bandwidth")

        info = ax["step_info"]
        if ax["stable"]:
            samples = round(info["duration_s"] / dt)
            s = control.step_info(cl, T=np.arange(samples) * dt)
            close(info["rise_time_s"], s["RiseTime"], f"{preset}: rise time")
            close(info["settling_time_s"], s["SettlingTime"], f"{preset}: settling time")
            close(info["peak"], s["Peak"], f"{preset}: peak")
            close(info["steady_state"], s["SteadyStateValue"], f"{preset}: steady state")
            assert s["Overshoot"] == pytest.approx(info["overshoot_percent"], rel=REL, abs=1e-9)
            if info["overshoot_percent"] > 1e-3:
                close(info["peak_time_s"], s["PeakTime"], f"{preset}: peak time")
        checked += 1
    assert checked >= 10, f"{preset}: only {checked} loops"
