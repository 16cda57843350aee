"""Point classification (paper section 3) on constructed five-bar configurations."""

from __future__ import annotations

import numpy as np
import pytest

from sccli.core import sc
from sccli.core.paths import Line, line_from_angle
from tests.conftest import L, M, five_bar


def classify(mech, path, s, theta, **kw):
    return sc.classify_point(sc.linearize(mech, path, np.concatenate([[s], theta])), **kw)


def test_chain_one_fully_extended_is_s1():
    mech = five_bar()
    th1 = -2.3
    p = mech.legs.base[0] + (L + M) * np.array([np.cos(th1), np.sin(th1)])
    theta = np.array([th1, mech.inverse(p, [1, 1])[1]])
    pc = classify(mech, line_from_angle(p, 0.4), 0.0, theta)
    assert (pc.kind, pc.relation, pc.near, pc.chains) == ("S1", "A", False, (1,))
    assert pc.measure < 1e-12


def test_both_chains_fully_extended_is_s4():
    mech = five_bar()
    p = np.array([0.0, -np.sqrt((L + M) ** 2 - 1.0)])  # l + m from both bases (+-1, 0)
    theta = np.arctan2(p[1] - mech.legs.base[:, 1], p[0] - mech.legs.base[:, 0])
    pc = classify(mech, line_from_angle(p, 2.0), 0.0, theta)
    assert (pc.kind, pc.relation, pc.chains) == ("S4", "B", (1, 2))
    lin = sc.linearize(mech, line_from_angle(p, 2.0), np.concatenate([[0.0], theta]))
    np.testing.assert_allclose(lin.nu(), 0.0, atol=1e-12)


def test_rods_perpendicular_to_path_is_s2():
    """Both elbows at the origin, both rods vertical, path horizontal: all d_i^s = 0."""
    mech = five_bar()
    p, theta = np.array([0.0, -M]), np.array([np.pi, 0.0])
    assert np.max(np.abs(mech.eta(p, theta))) < 1e-15
    pc = classify(mech, Line(p, np.array([1.0, 0.0])), 0.0, theta)
    assert (pc.kind, pc.relation, pc.chains) == ("S2", "A", (1, 2))


def test_near_s2_reports_its_measure():
    mech = five_bar()
    p, theta = np.array([0.0, -M]), np.array([np.pi, 0.0])
    tilt = 0.05  # path 0.05 rad off horizontal: |cos(rod, path)| = sin(0.05)
    pc = classify(mech, line_from_angle(p, tilt), 0.0, theta)
    assert (pc.kind, pc.near) == ("S2", True)
    assert pc.measure == pytest.approx(np.sin(tilt), rel=1e-12)
    assert pc.label == "near-S2"


def test_regular_point_and_tolerances():
    mech = five_bar()
    p = np.array([0.0, -1.5])
    theta = mech.inverse(p, [-1, 1])
    pc = classify(mech, line_from_angle(p, 3 * np.pi / 4), 0.0, theta)
    assert pc.kind == "regular" and pc.relation is None
    # the same point is "near" under a generous near tolerance
    assert classify(mech, line_from_angle(p, 3 * np.pi / 4), 0.0, theta, near_tol=0.99).near


def test_theta_measure_is_sine_of_elbow_angle():
    mech = five_bar()
    rng = np.random.default_rng(3)
    for _ in range(20):
        p = rng.uniform(-0.25, 0.25, 2) + [0, -1.3]  # inside both annuli
        theta = mech.inverse(p, rng.choice([-1, 1], 2))
        m = sc.measures(sc.linearize(mech, line_from_angle(p, 1.0), np.r_[0.0, theta]))
        np.testing.assert_allclose(m.theta, np.abs(np.sin(mech.passive(p, theta))), atol=1e-12)


@pytest.mark.parametrize("factor", [1e-3, 1.0, 1e3])
def test_measures_are_scale_free(factor):
    """Changing the length unit leaves every measure unchanged."""
    p = np.array([0.2, -1.4])
    base = five_bar()
    theta = base.inverse(p, [-1, 1])
    scaled = five_bar(a=factor, arm=factor, rod=M * factor)
    path = line_from_angle(p, 0.7)
    spath = line_from_angle(p * factor, 0.7)
    m0 = sc.measures(sc.linearize(base, path, np.r_[0.3, theta]))
    m1 = sc.measures(sc.linearize(scaled, spath, np.r_[0.3 * factor, theta]))
    for name in ("theta", "s", "nu"):
        np.testing.assert_allclose(getattr(m1, name), getattr(m0, name), rtol=1e-9)
