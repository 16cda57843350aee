"""`run.branch`: tracking through a Type B point onto the chosen branch.

Truth from the five-bar's geometry (see tests/test_branches_local.py): at the double full
extension (S4) both branches pass both chains' limits, so going straight on (``continue``)
flips both working modes and turning onto the other branch (``switch``) flips exactly one;
at a line tangent to chain 1's folded circle (S3) the smooth branch through the point flips
chain 1's mode (``continue``), the other branch keeps it (``switch``).
"""

from __future__ import annotations

import numpy as np
import pytest

from sccli.core import sc
from sccli.core.paths import Line
from sccli.mechanisms import Mechanism, PlanarRotaryRod, PointPlatform
from sccli.motion.profiles import Constant
from sccli.motion.track import track
from sccli.spec import SpecError, load_scenario
from sccli.spec.run import RunSettings

BASES = np.array([[1.0, 0.0], [-1.0, 0.0]])
#: |eta| after a passage, once the transient window after it is over.
ETA_AFTER = 1e-9


def run(branch, b=1.0, duration=8.0, transient=3.0):
    return RunSettings(duration, Constant(b), np.full(2, 10.0), 1000.0, "rk4", False, transient,
                       1e-10, 1e-12, tuple(branch))  # fmt: skip


def modes_at(mech, path, q):
    return np.asarray(mech.modes(path.gamma(q[0]), q[1:]))


def check_recovery(r, passage):
    after = r.t >= passage.t + r.transient
    assert after.any()
    assert r.eta_norm[after].max() < ETA_AFTER
    assert r.eta_norm[r.t > passage.t].max() < 1e-6  # the step itself keeps |eta| small


@pytest.fixture(scope="module")
def s4():
    return load_scenario("examples/five_bar_bifurcation.yaml", ["run.b=-1"])


@pytest.mark.parametrize("choice", ["continue", "switch"])
def test_s4_passage_lands_on_the_expected_branch(s4, choice):
    settings = s4.track_settings
    r = track(s4.mechanism, s4.path, s4.q0, run([choice], b=-1.0, duration=settings.duration))
    assert r.status == "completed"
    (p,) = r.extra["branch_passages"]
    assert p.kind == "S4" and p.structure == "crossing"
    # the located point is where both chains are fully extended: |p - B_i| = l + m
    x = s4.path.gamma(p.q_point[0])
    assert np.allclose(np.linalg.norm(x - BASES, axis=1), 2.12, atol=1e-9)
    flipped = int(np.sum(p.modes_before != p.modes_after))
    assert flipped == (2 if choice == "continue" else 1)
    k = np.searchsorted(r.t, p.t, side="right")
    assert np.array_equal(modes_at(s4.mechanism, s4.path, r.q[k]), p.modes_after)
    # the run keeps moving away from the point along the new branch
    assert np.linalg.norm(r.q[-1] - p.q_point) > 0.1
    check_recovery(r, p)


def test_stall_is_the_default_and_unchanged(s4):
    r = track(s4.mechanism, s4.path, s4.q0, s4.track_settings)
    assert s4.track_settings.branch == ("stall",)
    assert r.status == "stalled" and "branch_passages" not in r.extra
    r2 = track(s4.mechanism, s4.path, s4.q0, run(["stall"], b=-1.0, duration=10.0))
    assert r2.status == "stalled" and np.array_equal(r2.q, r.q)


def five_bar(rod, arm=1.0):
    legs = PlanarRotaryRod(BASES.copy(), np.full(2, arm), np.full(2, rod))
    return Mechanism("test", "", PointPlatform(2), legs, np.zeros((2, 2)))


@pytest.mark.parametrize("choice", ["continue", "switch"])
def test_s3_passage_lands_on_the_expected_branch(choice):
    mech = five_bar(1.5)
    phi = np.radians(-60)
    touch = BASES[0] + 0.5 * np.array([np.cos(phi), np.sin(phi)])
    d = np.array([-np.sin(phi), np.cos(phi)])
    path = Line(touch - 0.6 * d, d)
    q0 = np.concatenate([[0.0], mech.inverse(path.gamma(0.0), np.array([1, 1]))])
    b = sc.s_direction(sc.linearize(mech, path, q0), 1.0)  # the sign of b that moves s up
    r = track(mech, path, q0, run([choice], b=float(b), duration=9.0, transient=2.0))
    (p,) = r.extra["branch_passages"]
    assert p.kind == "S3" and abs(p.q_point[0] - 0.6) < 1e-8  # the touching point, s = 0.6
    assert p.modes_before[1] == p.modes_after[1]  # chain 2 is not at a limit
    assert (p.modes_before[0] != p.modes_after[0]) == (choice == "continue")
    k = np.searchsorted(r.t, p.t, side="right")
    assert r.q[k + 200, 0] > 0.6  # both choices go on along the path
    check_recovery(r, p)


def test_run_branch_is_validated():
    with pytest.raises(SpecError, match="branch"):
        load_scenario("examples/five_bar_bifurcation.yaml", ["run.branch=sideways"])
    s = load_scenario("examples/five_bar_bifurcation.yaml", ["run.branch=[switch, continue]"])
    assert s.track_settings.branch == ("switch", "continue")
