"""The paper's HEXA run (section 6.2) on the HEXA-type geometry of docs/mechanisms.md."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from sccli.core import sc
from sccli.curve.classify import classify
from sccli.motion.track import track
from sccli.spec import load_scenario


@pytest.fixture(scope="module")
def hexa():
    return load_scenario("hexa_paper")


@pytest.fixture(scope="module")
def hexa_run(hexa):
    return track(hexa.mechanism, hexa.path, hexa.q0, hexa.track_settings)


def arm_rod_in_axis_plane(mechanism, path, q, chain):
    """Independent geometry: the rod lies in the plane of arm and actuator axis (d_ii = 0)."""
    legs = mechanism.legs
    th = q[1 + chain]
    e = np.cos(th) * legs.zero[chain] + np.sin(th) * np.cross(legs.axis[chain], legs.zero[chain])
    elbow = legs.base[chain] + legs.arm[chain] * e
    rod = mechanism.points(path.gamma(q[0]))[chain] - elbow
    return abs(np.dot(np.cross(e, rod), legs.axis[chain])) / np.linalg.norm(rod)


def fd_augmented_jacobian(scenario, q, h=1e-7):
    """``d eta / d (s, theta)`` by central differences of the mechanism's ``eta``."""

    def eta(x):
        return scenario.mechanism.eta(scenario.path.gamma(x[0]), x[1:])

    cols = []
    for j in range(len(q)):
        e = np.zeros(len(q))
        e[j] = h
        cols.append((eta(q + e) - eta(q - e)) / (2 * h))
    return np.stack(cols, axis=1)


def test_classify_meets_only_s1_each_on_one_chain(hexa):
    result = classify(hexa.mechanism, hexa.path, hexa.q0)
    assert result.closed and result.events
    # platform singularities are only near (test_platform.py checks them by a rank test)
    assert all(e.near for e in result.events if e.kind == "P")
    result = replace(result, events=[e for e in result.events if e.kind != "P"])
    for e in result.events:
        assert (e.kind, e.relation, e.near, len(e.chains)) == ("S1", "A", False, 1)
        assert arm_rod_in_axis_plane(hexa.mechanism, hexa.path, e.q, e.chains[0] - 1) < 1e-9
    # the paper's order (Fig. 7): chain 6 at the largest s, then chain 2 at the smallest
    assert [e.chains[0] for e in result.events[:2]] == [6, 2]
    s = result.curve.q[:, 0]  # the traced curve's samples: S1 points are its extremes in s
    assert s.max() <= result.events[0].s + 1e-12 and s.min() >= result.events[1].s - 1e-12
    assert s.max() > result.events[0].s - 1e-3 and s.min() < result.events[1].s + 1e-3


def test_track_passes_only_s1_with_small_error_and_realistic_speeds(hexa, hexa_run):
    r = hexa_run
    assert r.status == "completed"
    assert r.t[-1] == pytest.approx(10.0)
    assert all(e.point.near for e in r.events if e.point.kind == "P")  # near-P only
    passages = [e for e in r.events if e.point.kind != "P"]
    assert passages and all(e.point.kind == "S1" and not e.point.near for e in passages)
    after = r.t > r.transient
    assert np.abs(r.eta[after]).max() < 1e-9
    # the fastest joint moves at b |nu_i| (eq. 8: on the curve the feedback term is nil), with
    # nu computed independently: the unit null vector of a finite-difference augmented
    # Jacobian (SVD) scaled by |nu| = sqrt(det(J J^T)) (Cauchy-Binet on eq. 9's cofactors)
    k = int(np.argmax(np.abs(r.qdot[:, 1:]).max(axis=1)))
    assert r.t[k] > r.transient
    J = fd_augmented_jacobian(hexa, r.q[k])
    direction = np.linalg.svd(J)[2][-1]
    nu = np.sqrt(np.linalg.det(J @ J.T)) * direction
    nu *= np.sign(nu @ r.qdot[k])
    np.testing.assert_allclose(r.qdot[k], abs(r.b[k]) * nu, rtol=1e-5, atol=1e-9)
    for e in passages:
        chain = e.point.chains[0] - 1
        others = np.delete(e.qdot[1:], chain)
        assert abs(e.qdot[0]) < 1e-7  # the output link rests
        assert np.abs(others).max() < 1e-6 * abs(e.qdot[1 + chain])  # one motor moves
        lin = sc.linearize(hexa.mechanism, hexa.path, e.q)
        assert abs(lin.d_theta[chain]) < 1e-9


def test_b_ramps_follow_the_quintic(hexa_run):
    r = hexa_run
    assert r.b[0] == 0.0 and r.b[-1] == pytest.approx(0.0, abs=1e-6)
    middle = (r.t > 2.0) & (r.t < 8.0)
    np.testing.assert_allclose(r.b[middle], 3.0e6)
