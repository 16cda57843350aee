"""The paper's open question in numbers: motor torques near the five-bar's S2.

Finds the line through the paper's start (0, -1.5) m whose SC run passes the dual
instantaneous self-motion singularity (S2) exactly (the inclination minimising the located
S2 measure), then tracks a family of lines at inclinations approaching it and writes, for
each, the passage's measures and torques (:mod:`sccli.dynamics.verdict`) as Markdown tables,
and the torque figures of the paper's run and of one member, to ``docs/``.

Usage::

    python scripts/s2_torques.py                 # docs/torques_s2_table.md, docs/figures/
    python scripts/s2_torques.py --out DIR

Every number comes from the runs this script makes (about 30 runs of 7 s of simulated time).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE.parent)]

import numpy as np  # noqa: E402
from scipy.optimize import minimize_scalar  # noqa: E402

from sccli.dynamics import torques as tq  # noqa: E402
from sccli.dynamics import verdict as vd  # noqa: E402
from sccli.motion.track import track  # noqa: E402
from sccli.report.figures_torque import plot_torques  # noqa: E402
from sccli.spec import load_scenario  # noqa: E402

PAPER = 135.0  # deg
#: Offsets (deg) above the exact-S2 inclination (no platform singularity on these lines) ...
ABOVE = (3.0, 1.0, 0.3, 0.1, 0.03, 0.01, 0.003, 0.001)
#: ... and below it (these lines cross the platform-singularity locus).
BELOW = (-0.01, -0.1, -1.0)
DURATION = 7.0  # s: past the S2 passage and the paper run's two platform singularities


def scenario(angle: float, duration: float = DURATION):
    sets = [f"path.angle={float(angle)!r}deg", f"run.duration={duration}"]
    return load_scenario("five_bar_paper", sets)


def run(angle: float, duration: float = DURATION):
    sc_ = scenario(angle, duration)
    return sc_, track(sc_.mechanism, sc_.path, sc_.q0, sc_.track_settings)


def s2_measure(angle: float) -> float:
    _, result = run(angle)
    found = [e.point.measure for e in result.events if e.point.kind == "S2"]
    return min(found) if found else 1.0


def exact_angle() -> float:
    res = minimize_scalar(s2_measure, bounds=(PAPER + 3.0, PAPER + 4.0), method="bounded",
                          options={"xatol": 1e-7})  # fmt: skip
    return float(res.x)


def row(angle: float, offset: float) -> str:
    sc_, result = run(angle)
    verdicts = vd.verdicts(sc_.mechanism, sc_.path, sc_.dynamics, sc_.track_settings, result)
    s2 = [v for v in verdicts if v.label.removeprefix("near-") == "S2"]
    platform = [v for v in verdicts if v.label == "P"]
    torques = tq.along(sc_.mechanism, sc_.path, sc_.dynamics, sc_.track_settings, result)
    peak = float(np.abs(torques.tau).max())
    if not s2:
        return f"| {offset:+g} | - | - | - | - | - | {peak:.3g} | {len(platform)} |"
    v = min(s2, key=lambda x: x.platform_measure)
    measure = [e.point.measure for e in result.events if abs(e.t - v.t) < 1e-9][0]
    return (f"| {offset:+g} | {measure:.3g} | {v.platform_measure:.3g} |"
            f" {np.abs(v.tau).max():.4g} | {v.growth:.3g} | {v.consistency:.3f} | {peak:.4g} |"
            f" {len(platform)} |")  # fmt: skip


HEAD = (
    "| offset from the exact-S2 line (deg) | S2 measure | platform measure sigma_p |"
    " max abs tau at the passage (N m) | K = max abs tau * sigma_p (N m) |"
    " consistency abs(v.w)/abs(w) | peak abs tau of the run (N m) |"
    " exact P elsewhere on the run |\n"
    "|---:|---:|---:|---:|---:|---:|---:|---:|"
)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=HERE.parent / "docs")
    args = parser.parse_args(argv)
    star = exact_angle()
    lines = [f"exact-S2 inclination: {star:.8f} deg (S2 measure {s2_measure(star):.2e})", ""]
    lines += ["Approaching from above (the lines pass beside the platform singularity):", "", HEAD]
    lines += [row(star + d, d) for d in ABOVE]
    lines += ["", "Approaching from below (the lines cross it):", "", HEAD]
    lines += [row(star + d, d) for d in BELOW]
    lines += [row(PAPER, PAPER - star).replace("| ", "| paper's 135 deg line: ", 1)]
    out = Path(args.out)
    (out / "figures").mkdir(parents=True, exist_ok=True)
    (out / "torques_s2_table.md").write_text("\n".join(lines) + "\n")
    for name, angle, duration in (("torques_five_bar_paper", PAPER, 14.0),
                                  ("torques_five_bar_near_s2", star + 0.1, DURATION)):  # fmt: skip
        sc_, result = run(angle, duration)
        model, mech, path = sc_.dynamics, sc_.mechanism, sc_.path
        verdicts = vd.verdicts(mech, path, model, sc_.track_settings, result)
        torques = tq.along(mech, path, model, sc_.track_settings, result)
        plot_torques(mech, path, result, torques, verdicts, out / "figures" / f"{name}.png")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
