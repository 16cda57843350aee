"""Cost of an equations mechanism against the built-in leg model (paper's five-bar).

Measures (median of 5 runs): building the spec (parse + sympy diff + lambdify), and
``sc.linearize(...).nu()`` per single point (the tracking loop's call) and per point in a
batch of 10,000. Run: ``python benchmarks/equations_linearize.py``.
"""

from __future__ import annotations

import numpy as np
from timing import median_seconds as median_time  # noqa: E402

from sccli.core import sc
from sccli.core.paths import line_from_angle
from sccli.spec import Field, build_mechanism

SPEC = {
    "type": "equations",
    "outputs": ["x", "y"],
    "actuators": ["t1", "t2"],
    "params": {"a": 1.0, "l": 1.0, "m": 1.12},
    "constraints": [
        "0.5*((x - a - l*cos(t1))**2 + (y - l*sin(t1))**2 - m**2)",
        "0.5*((x + a - l*cos(t2))**2 + (y - l*sin(t2))**2 - m**2)",
    ],
}
PATH = line_from_angle([0.0, -1.5], 3 * np.pi / 4)


def main() -> None:
    build_mechanism(Field(SPEC, "mechanism", "bench"))  # sympy import, once
    t_build = median_time(lambda: build_mechanism(Field(SPEC, "mechanism", "bench")))
    builtin = build_mechanism(Field("five_bar_paper", "mechanism", "bench"))
    equations = build_mechanism(Field(SPEC, "mechanism", "bench"))
    q = np.column_stack(
        [np.linspace(-0.3, 1.5, 10_000), np.full(10_000, -1.5), np.full(10_000, -1.6)]
    )
    print(f"build equations spec (parse + diff + lambdify): {t_build * 1e3:.1f} ms")
    for label, mech in (("built-in", builtin), ("equations", equations)):
        single = median_time(lambda m=mech: [sc.linearize(m, PATH, qi).nu() for qi in q[:2000]])
        batch = median_time(lambda m=mech: sc.linearize(m, PATH, q).nu())
        print(
            f"{label:10s} single point: {single / 2000 * 1e6:6.1f} us/point   "
            f"batch of 10000: {batch / 10_000 * 1e9:6.0f} ns/point"
        )


if __name__ == "__main__":
    main()
