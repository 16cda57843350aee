"""Straightforward SC tracking loop (numpy.linalg.pinv at every RK4 stage) vs sccli.motion.track.

Usage: ``python benchmarks/track_baseline.py [SCENARIO] [DURATION]``; prints the medians of 5
runs and the speed-up. Issue 5 asks for at least 10x.
"""

from __future__ import annotations

import sys

import numpy as np
from timing import median_time  # noqa: E402

from sccli.core import sc
from sccli.motion.track import track
from sccli.spec import load_scenario


def naive_track(mechanism, path, q0, run):
    """Eq. 19 by the book: linearize, pinv, nu at every stage of a plain RK4 loop."""
    gain = run.gain

    def f(t, q):
        lin = sc.linearize(mechanism, path, q)
        J = lin.jacobian()
        return -np.linalg.pinv(J) @ (gain * lin.eta) + run.b(t) * lin.nu()

    n = round(run.duration * run.rate)
    h = run.duration / n
    q = np.asarray(q0, float)
    out = [q]
    for k in range(n):
        t = k * h
        k1 = f(t, q)
        k2 = f(t + h / 2, q + h / 2 * k1)
        k3 = f(t + h / 2, q + h / 2 * k2)
        k4 = f(t + h, q + h * k3)
        q = q + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        out.append(q)
    return np.array(out)


def main(name="five_bar_paper", duration=None):
    sets = [f"run.duration={duration}"] if duration else []
    s = load_scenario(name, sets)
    run = s.track_settings
    fast, result = median_time(lambda: track(s.mechanism, s.path, s.q0, run))
    slow, naive = median_time(lambda: naive_track(s.mechanism, s.path, s.q0, run))
    diff = np.abs(naive - result.q).max()
    print(f"{name}: {run.duration:g} s at {run.rate:g} Hz RK4, median of 5")
    print(f"  sccli.motion.track (whole call: integration, recording, events): {fast:.3f} s")
    print(f"  naive pinv loop (integration only):                       {slow:.3f} s")
    print(f"  speed-up: {slow / fast:.1f}x;  max |q_naive - q_sccli| = {diff:.2e}")


if __name__ == "__main__":
    main(*sys.argv[1:])
