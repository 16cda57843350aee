"""Speed of the mechanism family's vectorised kernels (no target; figures for reference).

For every library mechanism: inverse kinematics of 10,000 poses, and ``sc.linearize`` plus
``sc.measures`` at 10,000 augmented points along its scenario's path (or a line). Prints the
median of 5 runs in milliseconds and the cost per point in microseconds.

    python benchmarks/family_linearize.py
"""

from __future__ import annotations

import numpy as np
from timing import median_seconds  # noqa: E402

from sccli.core import sc
from sccli.core.paths import Line
from sccli.spec import build_mechanism, known_mechanisms
from sccli.spec.fields import Field

HOMES = {
    "five_bar_paper": [0.0, -1.5],
    "hexa_paper": [0.0, 0.0, -0.704, 0.0, 0.0, 0.128],
    "delta_williams": [0.0, 0.0, -1.0],
    "stewart_6ups": [0.0, 0.0, 0.6, 0.0, 0.0, 0.0],
    "rrr3_symmetric": [0.0, 0.0, 0.0],
    "rpr3_symmetric": [0.0, 0.0, 0.0],
}
N = 10_000


def main() -> None:
    print(f"{'mechanism':16s} {'IK (ms)':>9s} {'lin+meas (ms)':>14s} {'us/point':>9s}")
    for name in known_mechanisms():
        mech = build_mechanism(Field(name, "mechanism", "benchmark"))
        home = np.array(HOMES.get(name, np.zeros(mech.platform.pose_size)))
        direction = np.zeros(mech.platform.pose_size)
        direction[0] = 1.0
        path = Line(home, direction)
        s = np.linspace(-0.01, 0.01, N)
        poses = path.gamma(s)
        modes = np.ones(mech.n)
        theta = mech.inverse(poses, modes)
        q = np.concatenate([s[:, None], theta], axis=1)
        ik = 1e3 * median_seconds(lambda: mech.inverse(poses, modes))  # noqa: B023
        lin = 1e3 * median_seconds(lambda: sc.measures(sc.linearize(mech, path, q)))  # noqa: B023
        print(f"{name:16s} {ik:9.2f} {lin:14.2f} {1e3 * lin / N:9.2f}")


if __name__ == "__main__":
    main()
