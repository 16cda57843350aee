"""`sccli.curve.classify`: events along the path-induced curve against independent geometry.

Truth is computed here from the five-bar's geometry alone: a chain is fully extended where
``|p(s) - B_i| = l + m`` (a quadratic in ``s`` for a line), folded where ``|p - B_i| = |m - l|``,
and the S2 measure is ``max_i |r_i . d| / |r_i|`` with the rod vectors from the test's own
inverse kinematics.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sccli.core import sc
from sccli.core.paths import Line
from sccli.curve.classify import SCHEMA, Settings, classify
from sccli.mechanisms import Mechanism, PlanarRotaryRod, PointPlatform
from sccli.spec import load_scenario

BASES = np.array([[1.0, 0.0], [-1.0, 0.0]])


def five_bar(rod: float, arm: float = 1.0) -> Mechanism:
    legs = PlanarRotaryRod(BASES.copy(), np.full(2, arm), np.full(2, rod))
    return Mechanism("test", "", PointPlatform(2), legs, np.zeros((2, 2)))


def circle_roots(start, d, centre, radius) -> np.ndarray:
    """Real ``s`` with ``|start + s d - centre| = radius`` (``|d| = 1``)."""
    w = np.asarray(start) - centre
    b, c = 2 * w @ d, w @ w - radius**2
    disc = b * b - 4 * c
    return (
        np.array([]) if disc < 0 else np.sort([(-b - np.sqrt(disc)) / 2, (-b + np.sqrt(disc)) / 2])
    )


def elbows(p, modes, arm, rod):
    """Elbow points of both chains by circle intersection, picked by elbow-angle sign."""
    out = []
    for base, mode in zip(BASES, modes, strict=True):
        w = p - base
        rho = np.linalg.norm(w)
        a = (rho**2 + arm**2 - rod**2) / (2 * rho)
        h = np.sqrt(max(arm**2 - a**2, 0.0))
        mid, perp = base + a * w / rho, np.array([-w[1], w[0]]) / rho
        for e in (mid + h * perp, mid - h * perp):
            arm_v, rod_v = e - base, p - e
            if np.sign(arm_v[0] * rod_v[1] - arm_v[1] * rod_v[0]) == mode:
                out.append(e)
                break
    return np.array(out)


def start_q(mech, path, s0, modes):
    return np.concatenate([[s0], mech.inverse(path.gamma(s0), np.array(modes))])


def non_near(result):
    return [e for e in result.events if not e.near]


# --- the paper's five-bar --------------------------------------------------------------------


@pytest.fixture(scope="module")
def paper():
    scen = load_scenario("five_bar_paper")
    return scen, classify(scen.mechanism, scen.path, scen.q0, Settings())


def test_paper_curve_is_closed(paper):
    _, r = paper
    assert r.closed and r.status == "closed" and r.success
    assert "closed" in r.message


def test_paper_start_is_pulled_onto_the_curve(paper):
    scen, r = paper
    eta0 = scen.mechanism.eta(scen.path.gamma(scen.q0[0]), scen.q0[1:])
    assert np.allclose(eta0, -0.0022, atol=1e-12)  # the paper's off-manifold start
    assert "pulled onto eta = 0" in r.start_note
    eta = scen.mechanism.eta(scen.path.gamma(r.q_start[0]), r.q_start[1:])
    assert np.max(np.abs(eta)) < 1e-12


def test_paper_s1_where_each_chain_is_fully_extended(paper):
    _, r = paper
    start, d = np.array([0.0, -1.5]), np.array([np.cos(3 * np.pi / 4), np.sin(3 * np.pi / 4)])
    ext = [circle_roots(start, d, BASES[i], 1.0 + 1.12) for i in range(2)]
    # The reachable interval is the intersection of both reach disks: [max lo, min hi].
    lo, hi = max(e[0] for e in ext), min(e[1] for e in ext)
    chain_at = {i + 1: next(s for s in ext[i] if lo - 1e-12 <= s <= hi + 1e-12) for i in (0, 1)}
    s1 = [e for e in r.events if e.kind == "S1"]
    assert len(s1) == 4 and all(not e.near and e.relation == "A" for e in s1)
    for chain in (1, 2):
        mine = [e for e in s1 if e.chains == (chain,)]
        assert len(mine) == 2
        for e in mine:
            assert abs(e.s - chain_at[chain]) < 1e-8
            p = start + e.s * d
            elbow = BASES[chain - 1] + np.array(
                [np.cos(e.theta[chain - 1]), np.sin(e.theta[chain - 1])]
            )
            # fully extended: the elbow lies on the segment from the base to p
            assert np.linalg.norm(p - BASES[chain - 1]) == pytest.approx(2.12, abs=1e-9)
            assert np.linalg.norm(p - elbow) + 1.0 == pytest.approx(2.12, abs=1e-9)
    # the output link reverses at each S1: events alternate between the two ends of the segment
    assert [e.chains for e in s1] in ([(1,), (2,), (1,), (2,)], [(2,), (1,), (2,), (1,)])


def test_paper_near_s2_with_its_measure(paper):
    _, r = paper
    near = [e for e in r.events if e.near]
    assert [e.kind for e in near] == ["S2"]
    e = near[0]
    assert e.relation == "A" and e.chains == (1, 2)
    assert sc.TOL <= e.measure < sc.NEAR_TOL
    d = np.array([np.cos(3 * np.pi / 4), np.sin(3 * np.pi / 4)])
    p = np.array([0.0, -1.5]) + e.s * d
    el = BASES + np.stack([np.cos(e.theta), np.sin(e.theta)], axis=1)
    rods = p - el
    assert np.allclose(np.linalg.norm(rods, axis=1), 1.12, atol=1e-9)
    cosines = np.abs(rods @ d) / np.linalg.norm(rods, axis=1)
    assert e.measure == pytest.approx(cosines.max(), abs=1e-9)
    # rods (nearly) aligned: both nearly perpendicular to the path
    sin_between = abs(rods[0, 0] * rods[1, 1] - rods[0, 1] * rods[1, 0]) / 1.12**2
    assert sin_between < 0.01
    # a local minimum along the curve: the sampled measures are not below it
    assert np.min(r.curve.s) >= e.measure - 1e-12


def test_paper_result_document(paper):
    scen, r = paper
    doc = r.to_dict(scen.name, scen.mechanism.name, scen.path.describe())
    assert doc["schema"] == SCHEMA == "sccli.classify/1"
    assert doc["summary"]["counts"] == {"S1": 4, "S2": 0, "S3": 0, "S4": 0, "P": 2}
    assert doc["summary"]["near"] == {"S1": 0, "S2": 1, "S3": 0, "S4": 0, "P": 0}
    assert doc["summary"]["closed"] is True
    arcs = [e["arc"] for e in doc["events"]]
    assert arcs == sorted(arcs)
    for e in doc["events"]:
        assert {"kind", "relation", "near", "s", "theta", "chains", "measure"} <= set(e)
        assert len(e["theta"]) == 2 and all(1 <= c <= 2 for c in e["chains"])


def test_paper_curve_samples(paper):
    scen, r = paper
    c = r.curve
    assert c.q.shape == (len(c.arc), 3) and c.theta.shape == (len(c.arc), 2)
    assert np.all(np.diff(c.arc) > 0)
    eta = scen.mechanism.eta(scen.path.gamma(c.q[:, 0]), c.q[:, 1:])
    assert np.max(np.abs(eta)) < 1e-10
    assert np.allclose(c.q[-1], c.q[0], atol=1e-9)  # closed


# --- constructed paths -----------------------------------------------------------------------

X = np.array([0.0, -np.sqrt(2.12**2 - 1.0)])  # at distance l + m = 2.12 from both bases
D20 = np.array([np.sin(np.radians(20)), np.cos(np.radians(20))])  # into the reach lens


@pytest.mark.parametrize("modes", [(1, 1), (1, -1), (-1, 1), (-1, -1)])
def test_both_chains_fully_extended_is_s4(modes):
    mech, path = five_bar(1.12), Line(X + 0.5 * D20, D20)
    roots = [circle_roots(path.start, D20, BASES[i], 2.12) for i in range(2)]
    common = [s for s in roots[0] if np.min(np.abs(roots[1] - s)) < 1e-12]
    assert len(common) == 1  # the independent truth: one s where both chains extend
    r = classify(mech, path, start_q(mech, path, 0.0, modes), Settings(direction=-1))
    events = non_near(r)
    assert [(e.kind, e.relation, e.chains) for e in events] == [("S4", "B", (1, 2))]
    assert abs(events[0].s - common[0]) < 1e-9
    assert r.status == "stalled" and "tracking stalls here" in r.message


def tangent_line():
    """A line tangent to chain 1's inner circle |p - B_1| = m - l = 0.5 (m = 1.5, l = 1)."""
    phi = np.radians(-60)
    touch = BASES[0] + 0.5 * np.array([np.cos(phi), np.sin(phi)])
    d = np.array([-np.sin(phi), np.cos(phi)])
    return Line(touch - 0.6 * d, d)


@pytest.mark.parametrize("modes", [(1, 1), (1, -1), (-1, 1), (-1, -1)])
def test_tangent_to_inner_circle_is_s3(modes):
    mech, path = five_bar(1.5), tangent_line()
    d = path.direction
    s_touch = (BASES[0] - path.start) @ d  # foot of the perpendicular from B_1
    foot = path.start + s_touch * d
    assert np.linalg.norm(foot - BASES[0]) == pytest.approx(0.5)
    # chain 2 never reaches its limits on [0, s_touch]: its circles are not met
    for radius in (0.5, 2.5):
        roots = circle_roots(path.start, d, BASES[1], radius)
        assert not np.any((roots >= 0) & (roots <= s_touch))
    r = classify(mech, path, start_q(mech, path, 0.0, modes), Settings(direction=1))
    events = non_near(r)
    assert [(e.kind, e.relation, e.chains) for e in events] == [("S3", "B", (1,))]
    assert abs(events[0].s - s_touch) < 1e-9
    assert r.status == "stalled" and "tracking stalls here" in r.message


def test_path_without_singularity():
    mech = five_bar(1.12)
    d = np.array([1.0, 0.0])
    path = Line(np.array([0.0, -1.5]), d, (-0.2, 0.2))
    grid = np.linspace(-0.2, 0.2, 4001)
    pts = path.gamma(grid)
    for b in BASES:  # strictly inside both reach annuli: no chain at a limit (no S1, S3, S4)
        rho = np.linalg.norm(pts - b, axis=1)
        assert rho.max() < 2.12 - 0.1 and rho.min() > 0.12 + 0.1
    modes = (1, 1)
    worst = min(
        np.max(np.abs((p - elbows(p, modes, 1.0, 1.12)) @ d) / 1.12) for p in pts
    )  # S2 measure along the branch, from the test's own inverse kinematics
    assert worst > sc.NEAR_TOL
    r = classify(mech, path, start_q(mech, path, 0.0, modes), Settings(direction=0))
    assert r.events == []
    assert r.status == "left_s_range" and not r.closed
    assert [t.direction for t in r.terminations] == [1, -1]
    assert sorted(round(t.q[0], 12) for t in r.terminations) == [-0.2, 0.2]


# --- invariance ------------------------------------------------------------------------------


def signature(result, s_map=lambda s: s):
    return [(e.label, e.chains, round(float(s_map(e.s)), 8)) for e in result.events]


def test_reversed_path_gives_the_same_events(paper):
    scen, r = paper
    p = scen.path
    rev = Line(p.start, -p.direction)
    q0 = scen.q0 * np.array([-1.0, 1.0, 1.0])
    r2 = classify(scen.mechanism, rev, q0, Settings(direction=-1))
    assert r2.closed
    assert signature(r2, lambda s: -s) == signature(r)
    assert np.allclose([e.arc for e in r2.events], [e.arc for e in r.events], atol=1e-6)


@settings(max_examples=6, deadline=None)
@given(shift=st.floats(-1.5, 1.5))
def test_shifted_s_gives_the_same_events(shift):
    mech, path = five_bar(1.5), tangent_line()
    base = classify(mech, path, start_q(mech, path, 0.0, (1, 1)), Settings(direction=1))
    moved = Line(path.start + shift * path.direction, path.direction)
    q0 = start_q(mech, path, 0.0, (1, 1)) - np.array([shift, 0.0, 0.0])
    r = classify(mech, moved, q0, Settings(direction=1))
    assert signature(r, lambda s: s + shift) == signature(base)
    assert r.status == base.status


def test_direction_both_on_a_closed_curve_traces_once(paper):
    scen, r = paper
    r2 = classify(scen.mechanism, scen.path, scen.q0, Settings(direction=0))
    assert r2.closed and len(r2.terminations) == 1
    assert signature(r2) == signature(r)


def test_max_arc_stops_the_trace(paper):
    scen, r = paper
    r2 = classify(scen.mechanism, scen.path, scen.q0, Settings(max_arc=5.0))
    assert r2.status == "max_arc" and not r2.closed
    assert r2.curve.arc[-1] == pytest.approx(5.0)
    assert signature(r2) == [x for x, e in zip(signature(r), r.events, strict=True) if e.arc < 5]


def test_near_s2_at_the_start_of_a_two_sided_trace():
    """The same segment on the branch with modes (+1, -1): its S2 measure, computed here from
    the test's own inverse kinematics, has its minimum at the start (s = 0, by symmetry)."""
    mech, d = five_bar(1.12), np.array([1.0, 0.0])
    path = Line(np.array([0.0, -1.5]), d, (-0.2, 0.2))
    grid = np.linspace(-0.2, 0.2, 401)
    measure = [
        np.max(np.abs((p - elbows(p, (1, -1), 1.0, 1.12)) @ d) / 1.12) for p in path.gamma(grid)
    ]
    k = int(np.argmin(measure))
    r = classify(mech, path, start_q(mech, path, 0.0, (1, -1)), Settings(direction=0))
    assert [e.label for e in r.events] == ["near-S2"]
    assert r.events[0].s == pytest.approx(grid[k], abs=1e-9)
    assert r.events[0].measure == pytest.approx(measure[k], abs=1e-9)


# --- general (full) J_theta and step-size independence ---------------------------------------


class Mixed:
    """The five-bar in mixed actuator coordinates ``phi = A theta``: ``J_phi = J_theta A^-1``
    is a full matrix, so the general null space and SVD-based measures are used."""

    diagonal = False
    periodic = False  # mixed angles are not 2 pi periodic coordinates

    def __init__(self, base: Mechanism, A: np.ndarray):
        self.base, self.A, self.Ainv = base, A, np.linalg.inv(A)
        self.n, self.legs, self.name = base.n, base.legs, "mixed"
        self.actuator_scale, self.twist_weights = base.actuator_scale, base.twist_weights

    def linearize(self, pose, phi):
        eta, d_pose, d_theta = self.base.linearize(pose, np.asarray(phi) @ self.Ainv.T)
        return eta, d_pose, d_theta[..., :, None] * self.Ainv


def test_full_j_theta_gives_the_same_singularities(paper):
    scen, r = paper
    A = np.array([[1.0, 0.3], [0.0, 1.0]])
    q0 = np.concatenate([[scen.q0[0]], A @ scen.q0[1:]])
    r2 = classify(Mixed(scen.mechanism, A), scen.path, q0, Settings())
    assert r2.closed
    assert [(e.label, round(e.s, 8)) for e in r2.events] == [
        (e.label, round(e.s, 8)) for e in r.events
    ]
    for e, e2 in zip(r.events, r2.events, strict=True):
        assert np.allclose(A @ e.theta, e2.theta, atol=1e-7)
        if e.kind == "S1":  # joints in the null space of J_phi: the nonzero entries of A e_i
            column = A[:, e.chains[0] - 1]
            assert e2.chains == tuple(int(i) + 1 for i in np.flatnonzero(np.abs(column) > 0))


def test_events_do_not_depend_on_the_step_controls(monkeypatch):
    """Random lines and mechanisms: default steps and very small steps agree."""
    import sccli.curve.trace as trace

    rng = np.random.default_rng(3)
    cases = 0
    while cases < 5:
        mech = five_bar(rng.uniform(0.7, 1.5))
        a = rng.uniform(0, 2 * np.pi)
        path = Line(rng.uniform([-1.0, -2.0], [1.0, -0.5]), np.array([np.cos(a), np.sin(a)]))
        try:
            q0 = start_q(mech, path, 0.0, rng.choice([-1, 1], 2))
        except ValueError:
            continue
        cases += 1
        coarse = classify(mech, path, q0, Settings(max_arc=40))
        with monkeypatch.context() as m:
            m.setattr(trace, "MAX_ANGLE", 0.08)
            m.setattr(trace, "FAR_ANGLE", 0.08)
            fine = classify(mech, path, q0, Settings(max_arc=40, step=0.05))
        assert coarse.status == fine.status
        assert [(e.label, e.chains) for e in coarse.events] == [
            (e.label, e.chains) for e in fine.events
        ]
        for e, f in zip(coarse.events, fine.events, strict=True):
            assert abs(e.s - f.s) < (1e-9 if e.kind == "S1" else 1e-6)
