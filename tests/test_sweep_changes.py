"""Locating where a one-parameter sweep's results change: bisection and minimisation on the
parameter, against known answers (synthetic steps and dips, and the five-bar's geometry)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from sweep_support import write_sweep
from typer.testing import CliRunner

from sccli.cli import app
from sccli.sweep.changes import bisect, locate_changes, signature, touch


def row(result="closed", labels=(), **extra):
    events = [{"label": lab, "near": lab.startswith("near-"), "kind": lab.removeprefix("near-")}
              for lab in labels]  # fmt: skip
    return {"result": result, "events": events, "labels": " ".join(labels), **extra}


def test_signature_keeps_exact_events_and_the_status():
    assert signature(row("closed", ["S1", "near-S2", "S1"])) == "closed: S1 S1"
    # an S2 comes and goes with tol: the touch search has it
    assert signature(row("closed", ["S1", "S2", "P"])) == "closed: S1 P"
    assert signature(row("invalid")) == "invalid: (none)"


def test_bisection_brackets_a_step_within_xtol():
    x0 = 0.31415926

    def evaluate(x):
        return row(labels=["S1"] if x < x0 else ["S1", "S1"])

    c = bisect(evaluate, 0.0, 1.0, "closed: S1", "closed: S1 S1", 1e-9)
    lo, hi = c.bracket
    assert lo < x0 <= hi and hi - lo <= 1e-9 and abs(c.at - x0) <= 1e-9
    assert c.evaluations == math.ceil(math.log2(1.0 / 1e-9))


def test_several_changes_between_two_grid_values_are_all_located():
    def evaluate(x):
        return row(labels=["S1"] * (1 + (x >= 0.3) + (x >= 0.6)))

    changes = locate_changes([0.0, 1.0], [evaluate(0.0), evaluate(1.0)], evaluate, 1e-9)
    assert [round(c.at, 8) for c in changes] == [0.3, 0.6]
    assert [c.after for c in changes] == ["closed: S1 S1", "closed: S1 S1 S1"]


def test_a_signature_at_one_value_only_is_one_isolated_change():
    def evaluate(x):
        return row("stalled", ["S4"]) if x == 0.5 else row(labels=["S1"])

    xs = [0.0, 0.25, 0.5, 0.75]
    changes = locate_changes(xs, [evaluate(x) for x in xs], evaluate, 1e-9)
    assert len(changes) == 1 and changes[0].isolated
    assert changes[0].at == pytest.approx(0.5, abs=1e-9)
    assert (changes[0].before, changes[0].after) == ("closed: S1", "closed: S1")
    assert changes[0].through == ("stalled: S4",)


def test_a_dip_between_grid_values_is_found_by_minimisation():
    x0, slope = 0.4321, 3.0

    def evaluate(x):
        return row(labels=["near-S2"], min_s=slope * abs(x - x0) + 1e-3)

    xs = np.linspace(0.0, 1.0, 6)
    changes = locate_changes(xs, [evaluate(x) for x in xs], evaluate, 1e-10, measures=["min_s"])
    assert len(changes) == 1 and changes[0].kind == "touch" and changes[0].window == ()
    assert abs(changes[0].at - x0) < 1e-8 and changes[0].value == pytest.approx(1e-3, abs=1e-7)


def test_a_quadratic_touch_is_located_from_its_windows_not_its_noisy_minimum():
    """Measure c d^2 (1 + k d), d = x - x0, plus noise of 1e-10: a minimiser wanders by
    sqrt(1e-10 / c) ~ 3e-4, the centre of the window below tol = 1e-6 is off by k h^2 / 2 =
    5e-4 (h = sqrt(tol / c)); extrapolating the centres below tol and tol / 4 removes that."""
    x0, c, k = 0.5321, 1e-3, 1.0

    def evaluate(x):
        d = x - x0
        m = c * d * d * (1 + k * d) + 1e-10 * (1.0 + math.sin(1e7 * x))
        return row(labels=["S2" if m < 1e-6 else "near-S2"], min_s=m)

    xs = np.linspace(0.0, 1.0, 6)
    (change,) = locate_changes(xs, [evaluate(x) for x in xs], evaluate, 1e-10, measures=["min_s"])
    half = math.sqrt(1e-6 / c)
    centre = 0.5 * sum(change.window)
    assert change.window[0] < x0 < change.window[1]
    assert abs(centre - (x0 - k * half**2 / 2)) < 1e-4  # the biased centre, as derived
    assert abs(change.at - x0) < 1e-5  # 50x better
    assert change.labels == "S2" and change.value < 1e-9


def test_minima_already_singular_on_the_grid_are_not_searched_again():
    calls = []

    def evaluate(x):
        calls.append(x)
        return row(min_theta=1e-13)

    xs = [0.0, 0.5, 1.0]
    assert locate_changes(xs, [row(min_theta=v) for v in (1e-12, 1e-13, 1e-12)], evaluate, 1e-9,
                          measures=["min_theta"]) == []  # fmt: skip
    assert calls == []
    c = touch(lambda x: row(min_s=(x - 0.2) ** 2), 0.0, 1.0, "min_s", 1e-6)
    assert abs(c.at - 0.2) < 1e-5


def tangent_angles():
    """Lines through (0, -1.5) tangent to a chain's inner circle |p - (+-1, 0)| = 1.12 - 1,
    in degrees: where chain i can just fold back (d_ii = 0) with its rod across the line
    (d_i^s = 0), an S3 (derived from the geometry alone)."""
    start = np.array([0.0, -1.5])
    out = []
    for base in (np.array([1.0, 0.0]), np.array([-1.0, 0.0])):
        d = base - start
        centre = math.degrees(math.atan2(d[1], d[0]))
        half = math.degrees(math.asin(0.12 / np.linalg.norm(d)))
        out += [centre - half, centre + half]
    return sorted(out)


def common_elbow_s2_angles():
    """An exact S2 needs both rods across the line (j_s,i = r_i . gamma' = 0). One way: both
    elbows at the origin, where the two arm circles |e - (+-1, 0)| = 1 meet; then both rods
    are the segment from the origin to p, |p| = 1.12, and the line through (0, -1.5) must be
    tangent to that circle: its angle is 90 deg -+ asin(1.12 / 1.5)."""
    half = math.degrees(math.asin(1.12 / 1.5))
    return [90.0 - half, 90.0 + half]


def test_the_five_bar_s3_and_s2_angles_agree_with_the_geometry(tmp_path):
    """A coarse sweep of the paper's line angle; --locate finds the topology change where the
    line touches chain 1's inner circle (S3), and the exact S2 between two grid angles."""
    doc = {"scenario": "five_bar_paper",
           "vary": {"path.angle": ["41deg", "41.5deg", "42.5deg", "52deg", "53deg"]}}  # fmt: skip
    path = write_sweep(tmp_path, doc)
    r = CliRunner().invoke(app, ["sweep", str(path), "--out", str(tmp_path / "out"), "--locate",
                                 "--xtol", "1e-7", "--no-plot", "-f", "json"])  # fmt: skip
    assert r.exit_code == 0, r.output
    changes = json.loads(r.stdout)["changes"]

    # where the traced curve loses two of its four S1 points (P events come and go too)
    def s1(sig):
        return sig.split().count("S1")

    topologies = [c for c in changes if c["kind"] == "topology"]
    (topology,) = [c for c in topologies if (s1(c["before"]), s1(c["after"])) == (4, 2)]
    s3 = tangent_angles()[0]  # 52.4933 deg
    assert topology["bracket"][0] - 1e-6 <= s3 <= topology["bracket"][1] + 1e-6, topology
    assert topology["bracket"][1] - topology["bracket"][0] <= 1e-7
    (s2,) = [c for c in changes if c["kind"] == "touch" and c["measure"] == "min_s"]
    assert s2["labels"].split().count("S2") == 1 and s2["value"] < 1e-6
    assert s2["at"] == pytest.approx(common_elbow_s2_angles()[0], abs=1e-5), s2
    assert s2["window"][0] < s2["at"] < s2["window"][1]
