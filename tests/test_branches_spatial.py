"""A spatial Type B point, constructed: the Delta robot with chain 1 at a limit (rod in the plane
of its arm and actuator axis) and a line through that point normal to the rod (S3)."""

from __future__ import annotations

import numpy as np
import pytest
from family_support import library_mechanism

from sccli.branches.graph import branch_graph
from sccli.core import sc
from sccli.core.paths import Line
from sccli.curve.classify import Settings, classify
from sccli.motion.profiles import Constant
from sccli.motion.track import track
from sccli.spec.run import RunSettings


@pytest.fixture(scope="module")
def delta():
    mech = library_mechanism("delta_williams")
    legs = mech.legs
    theta1, beta = np.radians(-150), np.radians(60)
    e = legs.arm_direction(np.full(3, theta1))[0]
    w = -np.cos(beta) * e + np.sin(beta) * legs.axis[0]  # in the plane of arm and axis
    point = legs.elbow(np.full(3, theta1))[0] + legs.rod[0] * w - mech.attach[0]
    v = np.array([0.0, 1.0, 0.0])
    d = v - (v @ w) * w
    d /= np.linalg.norm(d)  # normal to the rod: j_s,1 = r_1 . d = 0 there
    path = Line(point - 0.2 * d, d)
    q0 = np.concatenate([[0.05], mech.inverse(path.gamma(0.05), np.array([1, 1, 1]))])
    return mech, path, q0, theta1


def test_delta_s3_point_and_its_branches(delta):
    mech, path, q0, theta1 = delta
    st = Settings(direction=0, max_arc=3.0)
    g = branch_graph(mech, path, classify(mech, path, q0, st), st)
    (node,) = g.points
    bp = node.point
    assert bp.point_class.kind == "S3" and bp.point_class.chains == (1,)
    assert abs(bp.q[0] - 0.2) < 1e-8  # the constructed point
    assert abs(np.angle(np.exp(1j * (bp.q[1] - theta1)))) < 1e-7  # chain 1's constructed angle
    assert bp.kind == "crossing" and bp.branches == 2 and bp.changes == [(1,), (1,)]
    for e in g.edges:
        assert np.abs(mech.eta(path.gamma(e.q[:, 0]), e.q[:, 1:])).max() < 1e-10
    assert len(node.used) == 4


@pytest.mark.parametrize("choice", ["continue", "switch"])
def test_delta_track_through_the_s3_point(delta, choice):
    mech, path, q0, _ = delta
    # |nu| of the Delta is small (a product of lengths below 1 m): b as a speed (normalize)
    b = 0.1 * sc.s_direction(sc.linearize(mech, path, q0), 1.0)
    settings = RunSettings(6.0, Constant(b), np.full(3, 10.0), 1000.0, "rk4", True, 2.0, 1e-10,
                           1e-12, (choice,))  # fmt: skip
    r = track(mech, path, q0, settings)
    (p,) = r.extra["branch_passages"]
    assert p.kind == "S3" and abs(p.q_point[0] - 0.2) < 1e-8
    assert np.array_equal(p.modes_before[1:], p.modes_after[1:])  # chains 2, 3 not at a limit
    assert (p.taken[0] == p.arrived[0]) == (choice == "continue")
    if choice == "continue":  # straight on: s goes on increasing, chain 1 passes its limit
        assert p.modes_before[0] != p.modes_after[0] and r.q[-1, 0] > 0.25
    after = r.t >= p.t + r.transient
    assert after.any() and r.eta_norm[after].max() < 1e-9


def test_delta_lowest_point_has_four_branches_by_symmetry():
    """On the Delta's axis at the lowest reachable point all three chains are fully extended
    (arm and rod in line, |P_i - B_i| = l + m): rank J = 1, a null space of dimension 3. A
    vertical line keeps the three-fold symmetry, so the three chains' angle deviations have
    equal size along every branch: the branch tangents are (0, 1, +-1, +-1) / sqrt(3), four
    lines, eight half-branches, one per working-mode combination."""
    from sccli.branches.local import branch_point
    from sccli.curve.trace import Curve

    mech = library_mechanism("delta_williams")
    legs = mech.legs
    offset = np.linalg.norm(legs.base[0, :2]) - np.linalg.norm(mech.attach[0, :2])
    z = -np.sqrt((legs.arm[0] + legs.rod[0]) ** 2 - offset**2) + legs.base[0, 2]
    point = np.array([0.0, 0.0, z - mech.attach[0, 2]])
    assert np.allclose(mech.reach_gap(point), 0.0, atol=1e-12)
    theta = []
    for i in range(3):  # the arm along P_i - B_i
        w = point + mech.attach[i] - legs.base[i]
        theta.append(np.arctan2(w @ legs.normal[i], w @ legs.zero[i]))
    up = np.array([0.0, 0.0, 1.0])
    path = Line(point - 0.3 * up, up)
    q = np.r_[0.3, theta]
    curve = Curve(mech, path, q)
    bp = branch_point(curve, curve.to_u(q))
    assert bp.point_class.kind == "S4" and bp.null_dim == 3 and bp.kind == "crossing"
    truth = [np.array([0.0, 1.0, a, b]) / np.sqrt(3) for a in (1, -1) for b in (1, -1)]
    assert len(bp.tangents) == 4
    for t in truth:
        err = min(min(np.abs(f - t).max(), np.abs(f + t).max()) for f in bp.tangents)
        assert err < 1e-8
    assert {tuple(h.modes) for h in bp.half} == {(a, b, c) for a in (1, -1) for b in (1, -1)
                                                 for c in (1, -1)}  # fmt: skip
    assert all(h.s_direction == 1 for h in bp.half)  # every branch goes up, into the workspace
