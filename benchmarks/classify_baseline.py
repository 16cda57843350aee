"""Baseline a user would write: integrate qdot = nu(q) with solve_ivp and bracket nu_0 = 0.

Plain script, for comparison with ``scp classify`` (see ``classify_bench.py``): the paper's
five-bar, its start pulled onto eta = 0 by a few Newton steps, then ``solve_ivp`` (RK45,
``rtol=1e-10``, ``atol=1e-12``) over the paper's 14 s with an event function ``nu_0`` that
solve_ivp brackets and refines. Reports the compute time (median of 5) and the error of each S1
location against the independent values from ``|p(s) - B_i| = l + m``.

    python benchmarks/classify_baseline.py
"""

from __future__ import annotations

import statistics
import time

import numpy as np
from scipy.integrate import solve_ivp

from sccli.core import sc
from sccli.spec import load_scenario


def extension_s(scen) -> dict:
    """Independent truth: s where chain i is fully extended, |p(s) - B_i| = l + m."""
    legs, path = scen.mechanism.legs, scen.path
    roots = {}
    for i in range(scen.mechanism.n):
        w = path.start - legs.base[i]
        b, c = 2 * w @ path.direction, w @ w - (legs.arm[i] + legs.rod[i]) ** 2
        r = np.sqrt(b * b - 4 * c)
        roots[i + 1] = np.array([(-b - r) / 2, (-b + r) / 2])
    lo = max(r[0] for r in roots.values())
    hi = min(r[1] for r in roots.values())
    return {k: next(s for s in r if lo - 1e-9 <= s <= hi + 1e-9) for k, r in roots.items()}


def baseline(scen):
    mech, path = scen.mechanism, scen.path
    q = scen.q0.astype(float).copy()
    for _ in range(20):  # pull onto eta = 0 (minimum-norm Newton)
        lin = sc.linearize(mech, path, q)
        J = lin.jacobian()
        q = q - J.T @ np.linalg.solve(J @ J.T, lin.eta)

    def rhs(t, y):
        return sc.linearize(mech, path, y).nu()

    def nu0(t, y):
        return sc.linearize(mech, path, y).nu()[0]

    sol = solve_ivp(rhs, (0.0, 14.0), q, events=nu0, rtol=1e-10, atol=1e-12)
    return sol.y_events[0]


def main() -> None:
    scen = load_scenario("five_bar_paper")
    truth = extension_s(scen)
    baseline(scen)  # warm up
    times = []
    for _ in range(5):
        t0 = time.perf_counter()
        ev = baseline(scen)
        times.append(time.perf_counter() - t0)
    errors = [min(abs(y[0] - s) for s in truth.values()) for y in ev]
    print(f"baseline solve_ivp(rtol=1e-10): median {statistics.median(times) * 1e3:.1f} ms")
    print(f"  S1 events found: {len(ev)}; max |s - s_true| = {max(errors):.2e}")


if __name__ == "__main__":
    main()
