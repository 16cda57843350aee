"""SC against resolved rate and DLS on the paper's five-bar: the facts of the comparison."""

from __future__ import annotations

import numpy as np
import pytest

from sccli.motion.baselines import Limits, TimeLaw
from sccli.motion.compare import compare
from sccli.motion.profiles import smoothstep5
from sccli.spec import load_scenario


@pytest.fixture(scope="module")
def comparison():
    s = load_scenario("five_bar_paper")
    limits = Limits(joint_speed=1e3)  # high, so that the growth itself is visible
    return compare(s.mechanism, s.path, s.q0, s.track_settings, limits)


def test_time_law_integrates_its_speed():
    law = TimeLaw(0.3, 0.5, 1.0, -1)
    t = np.linspace(0, 3, 3001)
    sdot = np.array([law.sdot(x) for x in t])
    s = np.array([law.s(x) for x in t])
    assert sdot[0] == 0.0 and sdot[-1] == -0.5
    trapezoid = np.concatenate([[0], np.cumsum(0.5 * (sdot[1:] + sdot[:-1]) * np.diff(t))])
    np.testing.assert_allclose(s - 0.3, trapezoid, atol=1e-6)
    assert law.sdot(0.5) == -0.5 * smoothstep5(0.5)


def test_nominal_speed_is_the_sc_mean(comparison):
    sc_run = comparison.runs[0]
    assert comparison.law.speed == pytest.approx(np.mean(np.abs(sc_run.qdot[:, 0])))
    assert comparison.law.sign == -1  # the SC run first moves to chain 2's extension, s < 0


def test_sc_passes_the_first_singular_point(comparison):
    row = comparison.rows[0]
    assert row["method"] == "SC" and row["passed_first_singular_point"]
    assert row["failure"] is None and row["max_joint_speed"] < 2.0


def test_resolved_rate_speed_grows_without_bound_at_the_first_s1(comparison):
    rr, row = comparison.runs[1], comparison.rows[1]
    assert rr.method == "resolved-rate" and not row["passed_first_singular_point"]
    # it fails right at the singular s (beyond it the path is out of reach of chain 2)
    assert row["failure"]["s"] == pytest.approx(comparison.first_s, abs=1e-3)
    closest = int(np.argmin(np.abs(rr.q[:, 0] - comparison.first_s)))
    approach = slice(0, closest)  # the samples before it reaches s*
    dist = np.abs(rr.q[approach, 0] - comparison.first_s)
    speed = np.abs(rr.qdot[approach, 1:]).max(axis=1)
    near = (dist < 1e-2) & (dist > 1e-5)
    assert near.sum() > 10 and np.all(np.diff(speed[near]) > 0)  # grows towards s*
    # like 1/sqrt(distance): the speed times sqrt(distance) stays of one order
    scaled = speed[near] * np.sqrt(dist[near])
    assert scaled.max() < 5 * scaled.min()
    assert row["max_joint_speed"] > 100 * comparison.rows[0]["max_joint_speed"]


def test_resolved_rate_stops_at_the_first_s1_with_a_real_speed_limit():
    s = load_scenario("five_bar_paper", ["run.duration=3"])
    c = compare(s.mechanism, s.path, s.q0, s.track_settings, Limits(joint_speed=10.0))
    row = c.rows[1]
    assert row["status"] == "stopped"
    assert row["failure"]["kind"] == "joint speed limit exceeded"
    assert row["failure"]["s"] == pytest.approx(c.first_s, abs=2e-3)


def test_dls_bounded_but_leaves_the_path(comparison):
    sc_row, dls, row = comparison.rows[0], comparison.runs[2], comparison.rows[2]
    assert dls.method == "DLS" and not row["passed_first_singular_point"]
    assert row["failure"]["kind"] == "path left"
    assert row["failure"]["s"] == pytest.approx(comparison.first_s, abs=2e-2)
    # bounded while it crosses the singular s (where resolved rate blows up)
    window = np.abs(dls.q[:, 0] - comparison.first_s) < 0.05
    assert window.any() and np.abs(dls.qdot[window, 1:]).max() < 10.0
    assert row["max_eta"] > 100 * sc_row["max_eta"]  # orders of magnitude above SC's
    assert row["max_eta"] > 1e6 * sc_row["max_eta_after_transient"]
