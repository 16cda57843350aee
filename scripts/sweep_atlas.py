"""The atlas of ``docs/sweep.md``: the paper's five-bar, line angle swept 0..180 deg.

Runs ``scp sweep examples/sweep_five_bar_angles.yaml --locate`` (the default engine), copies
its atlas to ``docs/figures/sweep_five_bar_angles.png`` and rewrites the table of located
angles in ``docs/sweep.md`` (between its ``atlas`` markers), each next to the angle derived
from the geometry alone:

* S3 - the line is tangent to a chain's inner circle ``|p - B_i| = m - l = 0.12`` (chain i
  folds back, ``d_ii = 0``, with its rod across the line, ``j_s,i = 0``);
* S4 - the line passes ``(0, -sqrt((l + m)^2 - a^2))``, where both chains are fully
  extended: the vertical line, 90 deg;
* S2 - both rods across the line at one point ``p`` (``j_s,1 = j_s,2 = 0``): both elbows on
  the normal to the line through ``p``, at distance ``m`` from it and ``l`` from their bases.
  With the two elbows at the origin (where the arm circles meet) this is the line tangent
  to the circle ``|p| = m``: 90 deg -+ asin(m / 1.5); with the elbows on opposite sides of
  ``p`` it is solved numerically below (two equations in ``s`` and the angle).

Usage::

    python scripts/sweep_atlas.py             # the figure and docs/sweep.md
    python scripts/sweep_atlas.py --out DIR   # keep the sweep's folder there
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from scipy.optimize import fsolve

ROOT = Path(__file__).resolve().parent.parent
SWEEP = ROOT / "examples" / "sweep_five_bar_angles.yaml"
FIGURE = ROOT / "docs" / "figures" / "sweep_five_bar_angles.png"
DOC = ROOT / "docs" / "sweep.md"
BEGIN, END = "<!-- atlas:begin -->", "<!-- atlas:end -->"

A, L, M = 1.0, 1.0, 1.12  # the paper's five-bar: bases (+-a, 0), arms l, rods m
START = np.array([0.0, -1.5])  # the paper's start, on every line of the sweep


def s3_angles() -> list[float]:
    out = []
    for base in (np.array([A, 0.0]), np.array([-A, 0.0])):
        d = base - START
        centre = math.degrees(math.atan2(d[1], d[0]))
        half = math.degrees(math.asin((M - L) / np.linalg.norm(d)))
        out += [centre - half, centre + half]
    return out


def s4_angles() -> list[float]:
    corner = np.array([0.0, -math.sqrt((L + M) ** 2 - A**2)])
    d = corner - START
    return [math.degrees(math.atan2(d[1], d[0])) % 180.0]


def s2_angles() -> list[float]:
    half = math.degrees(math.asin(M / abs(START[1])))
    found = {round(90.0 - half, 9), round(90.0 + half, 9)}
    bases = (np.array([A, 0.0]), np.array([-A, 0.0]))
    for s1, s2 in ((1, -1), (-1, 1)):  # elbows on opposite sides of p

        def f(x, s1=s1, s2=s2):
            s, a = x
            d = np.array([math.cos(a), math.sin(a)])
            n = np.array([-d[1], d[0]])
            p = START + s * d
            return [np.sum((p + s1 * M * n - bases[0]) ** 2) - L * L,
                    np.sum((p + s2 * M * n - bases[1]) ** 2) - L * L]  # fmt: skip

        for s0 in np.linspace(-3, 3, 13):
            for a0 in np.radians(np.arange(2.0, 180.0, 4.0)):
                x, _, ok, _ = fsolve(f, [s0, a0], full_output=True, xtol=1e-14)
                if ok == 1 and max(map(abs, f(x))) < 1e-13:
                    found.add(round(math.degrees(x[1]) % 180.0, 9))
    return sorted(found)


def geometry() -> list[tuple[float, str, str]]:
    half = math.degrees(math.asin(M / abs(START[1])))
    rows = [(a, "S3", "tangent to a chain's inner circle, radius 0.12") for a in s3_angles()]
    rows += [(a, "S4", "through (0, -1.8693), both chains fully extended") for a in s4_angles()]
    for a in s2_angles():
        common = min(abs(a - 90.0 + half), abs(a - 90.0 - half)) < 1e-6
        what = "both elbows at the origin, rods along the normal" if common else (
            "elbows on opposite sides of p, rods along the normal")  # fmt: skip
        rows.append((a, "S2", what))
    return sorted(rows)


def table(changes: list[dict], truth: list[tuple[float, str, str]]) -> str:
    lines = ["| located (deg) | how | results before / after, or events there | geometry (deg)"
             " | kind | difference (deg) |", "|---|---|---|---|---|---|"]  # fmt: skip
    for c in changes:
        at = c["at"]
        seen = f"`{c['before']}`"
        if c["kind"] == "topology":
            held = "".join(f" / at it: `{t}`" for t in c.get("through", []))
            seen += f"{held} / `{c['after']}`"
            if not held and _without_p(c["before"]) == _without_p(c["after"]):
                lines.append(f"| {at:.7f} | bisection | {seen} | - | P events appear or go (the"
                             " line touches the locus where the rods are collinear); not derived"
                             " here | - |")  # fmt: skip
                continue
        a, kind, what = _match(at, seen, truth)
        if c["kind"] == "topology":
            how = f"bisection, bracket {c['bracket'][1] - c['bracket'][0]:.0e} wide"
            how += ", isolated" if c.get("isolated") else ""
        else:
            w = c["window"]
            how = f"minimum of {c['measure']}: {c['value']:.1e}"
            if w:
                how += f"; below tol over {w[1] - w[0]:.1e} deg, centred"
        lines.append(f"| {at:.7f} | {how} | {seen} | {a:.7f} | {kind}: {what} |"
                     f" {abs(at - a):.1e} |")  # fmt: skip
    return "\n".join(lines)


def _without_p(signature: str) -> list[str]:
    return [w for w in signature.split() if w != "P"]


def _match(at: float, seen: str, truth):
    """The geometric angle nearest ``at``; among those at the same place, one of a kind the
    sweep saw there (before the change first: at an isolated S4 line that is the S4)."""
    best = min(abs(t[0] - at) for t in truth)
    near = [t for t in truth if abs(t[0] - at) <= best + 1e-6]
    before = seen.split(" / ")[0]
    return next((t for t in near if t[1] in before), next((t for t in near if t[1] in seen),
                                                          near[0]))  # fmt: skip


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=None, help="keep the sweep folder here")
    parser.add_argument(
        "--table-only",
        action="store_true",
        help="rewrite the table from DIR/sweep.json of an earlier --out DIR run",
    )
    args = parser.parse_args(argv)
    out = args.out or Path(tempfile.mkdtemp(prefix="sccli-atlas-"))
    if args.table_only:
        doc = json.loads((out / "sweep.json").read_text())
    else:
        cmd = [sys.executable, "-m", "sccli", "sweep", str(SWEEP), "--locate", "--out",
               str(out), "--format", "json"]  # fmt: skip
        doc = json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)
    shutil.copyfile(out / "atlas.png", FIGURE)
    text = DOC.read_text()
    head, rest = text.split(BEGIN)
    _, tail = rest.split(END)
    timing = doc["timing"]
    body = (f"\n{table(doc['changes'], geometry())}\n\n"
            f"({doc['cases']} cases in {timing['wall_s']:.1f} s ({timing['engine']}, kernels"
            f" {timing['kernels']}), then {timing['locate_evaluations']} more classifications"
            f" in {timing['locate_s']:.0f} s to locate the changes.)\n")  # fmt: skip
    DOC.write_text(head + BEGIN + body + END + tail)
    print(f"wrote {FIGURE} and {DOC}")


if __name__ == "__main__":
    main()
