"""The paper's five-bar run (section 6.1) against geometry computed here, independently."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from sccli.core import sc
from sccli.curve.classify import Settings, classify
from sccli.motion.track import track
from sccli.spec import load_scenario

A, L, M = 1.0, 1.0, 1.12
U = np.array([np.cos(3 * np.pi / 4), np.sin(3 * np.pi / 4)])
P0 = np.array([0.0, -1.5])
BASES = np.array([[A, 0.0], [-A, 0.0]])


def extension_s(base):
    """Roots of |P0 + s U - B|^2 = (l + m)^2: where the chain is fully extended."""
    w = P0 - base
    return np.sort(np.roots([1.0, 2 * w @ U, w @ w - (L + M) ** 2]).real)


@pytest.fixture(scope="module")
def paper_run():
    s = load_scenario("five_bar_paper")
    return s, track(s.mechanism, s.path, s.q0, s.track_settings)


def test_start_is_off_the_manifold_and_error_vanishes_after_3s(paper_run):
    _, r = paper_run
    assert r.status == "completed" and r.t[-1] == pytest.approx(14.0)
    np.testing.assert_allclose(r.eta[0], [-0.0022, -0.0022], atol=1e-12)
    assert np.abs(r.eta[r.t >= 3.0]).max() < 1e-9
    assert r.max_eta_after_transient < 1e-9


def test_end_point_traverses_the_line_between_the_extension_points(paper_run):
    _, r = paper_run
    hi = extension_s(BASES[0])[1]  # chain 1 extended, on the far side
    lo = extension_s(BASES[1])[0]  # chain 2 extended, behind the start
    s = r.q[:, 0]
    assert s.min() == pytest.approx(lo, abs=1e-6) and s.max() == pytest.approx(hi, abs=1e-6)
    sdot = r.qdot[:, 0]
    reversals = np.sum(np.sign(sdot[1:]) != np.sign(sdot[:-1]))
    assert reversals >= 4  # traversed several times


def test_s1_passages_at_chain_extension(paper_run):
    s_, r = paper_run
    s1 = [e for e in r.events if e.point.kind == "S1"]
    assert len(s1) == 4
    for e in s1:
        (chain,) = e.point.chains
        assert e.point.relation == "A"
        # the first passage (t = 0.59 s) is still in the transient: eta is about 1e-5 there
        tol = 1e-9 if e.t > r.transient else 1e-4
        assert np.min(np.abs(extension_s(BASES[chain - 1]) - e.q[0])) < tol
        # the chain is straight: |P - B| = l + m
        p = s_.path.gamma(e.q[0])
        assert np.linalg.norm(p - BASES[chain - 1]) == pytest.approx(L + M, abs=tol)
    assert [e.point.chains for e in s1] == [(2,), (1,), (2,), (1,)]


def test_output_pauses_and_only_the_singular_chain_moves_at_s1(paper_run):
    _, r = paper_run
    passages = [e for e in r.events if e.point.kind == "S1" and e.t > r.transient]
    assert len(passages) == 3
    for e in passages:
        (chain,) = e.point.chains
        other = 2 if chain == 1 else 1
        assert abs(e.qdot[0]) < 1e-8  # sdot = 0: the output link rests and reverses
        assert abs(e.qdot[other]) < 1e-8
        assert abs(e.qdot[chain]) > 0.1


def test_comes_near_s2(paper_run):
    _, r = paper_run
    near = [e for e in r.events if e.point.kind == "S2"]
    assert near and all(e.point.near for e in near)
    # rods aligned with the path direction: both d^s small relative to |r|
    lin = sc.linearize(paper_run[0].mechanism, paper_run[0].path, near[0].q)
    assert np.max(np.abs(lin.j_s) / np.linalg.norm(lin.d_pose, axis=1)) < 0.1


def test_full_cycle_returns_close_to_the_start(paper_run):
    s_, r = paper_run
    back = r.closest_return()
    t_back, dist = back.t, back.distance
    # one cycle of the closed curve, independently: the period of qdot = b nu along
    # classify's finely traced curve, T = (1/b) sum |dq| / |nu(q)| (midpoint rule)
    opts = {**s_.classify_options, "step": 0.01}
    q = classify(s_.mechanism, s_.path, s_.q0, Settings(**opts)).curve.q
    nu = sc.linearize(s_.mechanism, s_.path, 0.5 * (q[1:] + q[:-1])).nu()
    period = np.sum(np.linalg.norm(np.diff(q, axis=0), axis=1) / np.linalg.norm(nu, axis=1))
    assert t_back == pytest.approx(period / 1.0, abs=0.01)  # b = 1
    assert dist < 0.01  # the start itself is 0.0022 off the manifold
    far = np.linalg.norm(r.q - r.q[0], axis=1).max()
    assert far > 1.0  # it went somewhere in between
    k = int(np.argmin(np.abs(r.t - t_back)))
    pose = s_.path.gamma(r.q[k, 0])
    np.testing.assert_array_equal(
        s_.mechanism.modes(pose, r.q[k, 1:]), s_.mechanism.modes(s_.path.gamma(0.0), r.q[0, 1:])
    )


def test_rk4_convergence_fourth_order():
    s = load_scenario("five_bar_paper", ["run.duration=4"])
    base = s.track_settings
    runs = [
        track(s.mechanism, s.path, s.q0, replace(base, rate=rate)) for rate in (50.0, 100.0, 200.0)
    ]
    common = [r.q[:: (r.t.size - 1) // 200] for r in runs]  # the 50 Hz instants
    assert all(np.allclose(r.t[:: (r.t.size - 1) // 200], runs[0].t) for r in runs)
    d1 = np.abs(common[0] - common[1]).max()
    d2 = np.abs(common[1] - common[2]).max()
    assert 10 < d1 / d2 < 22, (d1, d2)
    print(f"RK4 halving-step ratio {d1 / d2:.2f}")


def test_adaptive_agrees_with_rk4():
    s = load_scenario("five_bar_paper", ["run.duration=3"])
    rk = track(s.mechanism, s.path, s.q0, s.track_settings)
    s2 = load_scenario("five_bar_paper", ["run.duration=3", "run.integrator=adaptive"])
    ad = track(s2.mechanism, s2.path, s2.q0, s2.track_settings)
    assert ad.status == "completed"
    np.testing.assert_allclose(ad.t, rk.t)
    assert np.abs(ad.q - rk.q).max() < 1e-9
