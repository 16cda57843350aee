"""Equation specs through `classify` and `track`: the same events as the built-in models."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from sccli.curve.classify import classify
from sccli.motion.track import track
from sccli.spec import load_scenario

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def extension_roots():
    """s where chain i of the paper's five-bar is fully extended: |p(s) - B_i| = l + m."""
    p0, u = np.array([0.0, -1.5]), np.array([np.cos(3 * np.pi / 4), np.sin(3 * np.pi / 4)])
    roots = []
    for base in ([1.0, 0.0], [-1.0, 0.0]):
        d = p0 - base
        roots += list(np.roots([1.0, 2 * d @ u, d @ d - 2.12**2]).real)
    return roots


@pytest.fixture(scope="module")
def builtin():
    s = load_scenario("five_bar_paper")
    return classify(s.mechanism, s.path, s.q0)


@pytest.mark.parametrize("name", ["five_bar_equations", "five_bar_coupled"])
def test_same_events_as_the_builtin_five_bar(builtin, name):
    s = load_scenario(str(EXAMPLES / f"{name}.yaml"))
    result = classify(s.mechanism, s.path, s.q0)
    assert result.closed
    mine = sorted((e.kind, e.near, e.s) for e in result.events)
    ref = sorted((e.kind, e.near, e.s) for e in builtin.events)
    assert [m[:2] for m in mine] == [r[:2] for r in ref]
    np.testing.assert_allclose([m[2] for m in mine], [r[2] for r in ref], atol=1e-9)
    s1 = [e.s for e in result.events if e.kind == "S1"]
    assert len({round(x, 6) for x in s1}) == 2  # one extension point per chain on this curve
    assert all(min(abs(x - root) for root in extension_roots()) < 1e-8 for x in s1)


def test_coupled_actuators_name_both_motors_at_s1():
    """With u = A theta each motor drives both arms, so both move in the S1 null vector."""
    s = load_scenario(str(EXAMPLES / "five_bar_coupled.yaml"))
    assert not s.mechanism.diagonal
    result = classify(s.mechanism, s.path, s.q0)
    assert all(e.chains == (1, 2) for e in result.events if e.kind == "S1")


def test_track_runs_on_an_equation_spec():
    s = load_scenario(str(EXAMPLES / "five_bar_coupled.yaml"), ["run.duration=5"])
    r = track(s.mechanism, s.path, s.q0, s.track_settings)
    assert r.status == "completed"
    assert np.abs(r.eta[r.t > 3]).max() < 1e-9
    s1 = [e.q[0] for e in r.events if e.point.kind == "S1"]
    assert s1 and all(min(abs(x - root) for root in extension_roots()) < 1e-6 for x in s1)
