"""The shared locate core: candidate rule for minima and the duplicate rule."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sccli.core import locate, sc

NEAR = 0.1


@settings(max_examples=200, deadline=None)
@given(
    st.floats(0.0, 0.0999),  # true minimum value, below NEAR
    st.floats(-0.499, 0.5),  # where it lies, in sample spacings from the middle sample
    st.floats(0.01, 2.0),  # sample spacing
    st.sampled_from(["v", "parabola"]),
)
def test_a_minimum_below_near_tol_between_samples_is_a_candidate(c, d, h, shape):
    # samples at -h, 0, h of a minimum c at d*h: V-shaped (slope 1) or a parabola
    x = np.array([-h, 0.0, h]) - d * h
    values = c + (np.abs(x) if shape == "v" else x**2)
    assert list(locate.candidates(values, NEAR)) == [1]


def test_candidate_rule_sees_minima_whose_samples_are_all_above_near_tol():
    # V with its true minimum 0.05 < NEAR, sampled 0.08 off it: every sample is above NEAR
    x = np.linspace(-1.0, 1.0, 11) - 0.08
    values = 0.05 + np.abs(x)
    assert values.min() > NEAR
    assert list(locate.candidates(values, NEAR)) == [5]


@given(st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=20, unique=True))
def test_monotone_and_far_minima_are_not_candidates(xs):
    rising = np.sort(np.asarray(xs))
    assert len(locate.candidates(rising, NEAR)) == 0
    assert len(locate.candidates(rising[::-1], NEAR)) == 0
    # a minimum far above NEAR: lower estimate vm - (larger rise) stays above NEAR
    assert len(locate.candidates(np.array([10.2, 10.0, 10.1]), NEAR)) == 0


@dataclass(frozen=True)
class _Ev:
    where: float
    point: sc.PointClass


def _ev(where, kind, measure):
    return _Ev(where, sc.PointClass(kind, sc.RELATION[kind], False, measure, (1,)))


@given(st.permutations([0, 1, 2, 3]))
def test_dedupe_keeps_the_smaller_measure_in_any_order(order):
    events = [
        _ev(1.0, "S1", 3e-7),
        _ev(1.0 + 1e-9, "S1", 1e-8),  # the same S1, found again, better located
        _ev(1.0 + 2e-9, "S2", 5e-7),  # another kind at the same place: kept
        _ev(2.0, "S1", 4e-7),  # the same kind elsewhere: kept
    ]
    out = locate.dedupe([events[k] for k in order], lambda e: e.where, 1e-6)
    assert [(e.point.kind, e.point.measure) for e in out] == [
        ("S1", 1e-8),
        ("S2", 5e-7),
        ("S1", 4e-7),
    ]
