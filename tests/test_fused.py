"""Fused eq. 19 fields and the unrolled RK4 loop against the composed field and closed forms.

- A fused field returns exactly (bit for bit) what the composed field (float kernel, then
  ``sc_rate_diagonal``) returns, and agrees with the batched numpy rate of ``sc.linearize``
  (an independent implementation: a linear solve) to 1e-12.
- The unrolled RK4 loop gives bit-identical samples to the generic loop, and ends runs as
  it does (stop, non-finite state, numeric exception); on ``qdot = -q`` it matches
  ``exp(-t)``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sccli.core import sc
from sccli.motion.controller import sc_field, sc_rate
from sccli.motion.fused import UnpackedField, closed_loop
from sccli.motion.integrate import INTEGRATORS, rk4
from sccli.motion.kernels import point_kernel
from sccli.motion.profiles import Constant, Quintic
from sccli.spec import load_scenario

FIVE_BAR = load_scenario("five_bar_paper")
PROFILES = [Constant(1.0), Constant(0.7, -1), Quintic(2.0, 1.0, 0.5, 3.0)]


def composed(s, profile, gain, normalize):
    kernel = point_kernel(s.mechanism, s.path)
    return sc_field(kernel, profile, gain, normalize, True)


def test_the_five_bar_on_a_line_gets_the_fused_field_and_others_the_composed_one():
    assert isinstance(closed_loop(FIVE_BAR.mechanism, FIVE_BAR.path, Constant(1.0), [1, 1], False),
                      UnpackedField)  # fmt: skip
    slow = closed_loop(FIVE_BAR.mechanism, FIVE_BAR.path, Constant(1.0), [1, 1], False, False)
    assert not isinstance(slow, UnpackedField)
    for name in ("delta_line", "hexa_paper", "rrr3_spline"):
        s = load_scenario(name)
        f = closed_loop(s.mechanism, s.path, s.track_settings.b, s.track_settings.gain, False)
        assert not isinstance(f, UnpackedField), name


@settings(max_examples=200, deadline=None)
@given(
    st.floats(-0.5, 1.8),
    st.floats(-math.pi, math.pi),
    st.floats(-math.pi, math.pi),
    st.floats(0.0, 3.0),
    st.sampled_from(PROFILES),
    st.lists(st.floats(0.1, 50.0), min_size=2, max_size=2),
    st.booleans(),
)
def test_fused_field_is_the_composed_field_bit_for_bit(s, th1, th2, t, profile, gain, normalize):
    m, path = FIVE_BAR.mechanism, FIVE_BAR.path
    fused = closed_loop(m, path, profile, gain, normalize)
    q = [s, th1, th2]
    mine = fused(t, q)
    assert mine == composed(FIVE_BAR, profile, gain, normalize)(t, q)
    lin = sc.linearize(m, path, np.array(q))
    ref = sc_rate(lin, np.array(profile(t)), np.array(gain), normalize)
    np.testing.assert_allclose(mine, ref, rtol=0, atol=1e-12 * max(1.0, np.abs(ref).max()))


@pytest.mark.parametrize("normalize", [False, True])
def test_unrolled_loop_is_the_generic_loop_bit_for_bit(normalize):
    run = FIVE_BAR.track_settings
    fused = closed_loop(FIVE_BAR.mechanism, FIVE_BAR.path, run.b, run.gain, normalize)
    plain = composed(FIVE_BAR, run.b, run.gain, normalize)
    mine = rk4(fused, FIVE_BAR.q0, 2.0, 1000.0)
    ref = rk4(plain, FIVE_BAR.q0, 2.0, 1000.0)
    assert (mine.status, mine.message) == (ref.status, ref.message) == ("completed",) * 2
    assert np.array_equal(mine.q, ref.q) and np.array_equal(mine.t, ref.t)


def unpacked(rhs):
    """A field of three states given as ``rhs(t, s, a, b) -> tuple``."""
    return UnpackedField(rhs)


def test_unrolled_loop_matches_the_closed_form():
    sol = rk4(unpacked(lambda t, s, a, b: (-s, -a, -b)), [1.0, 2.0, -3.0], 2.0, 100.0)
    assert sol.status == "completed" and len(sol.t) == 201
    np.testing.assert_allclose(sol.q, np.exp(-sol.t)[:, None] * [1.0, 2.0, -3.0], rtol=1e-8)


@pytest.mark.parametrize("bounded", [False, True])
def test_unrolled_loop_stops_where_the_generic_one_does(bounded):
    def stop(t, q, qdot):
        return f"past 0.5 at t = {t:g}" if not -1.0 <= q[0] <= 0.5 else None

    if bounded:
        stop.bounds = (-1.0, 0.5)
    field = unpacked(lambda t, s, a, b: (1.0, a, 0.0))
    mine = rk4(field, [0.0, 1.0, 0.0], 2.0, 10.0, stop)
    ref = rk4(lambda t, q: field(t, q), [0.0, 1.0, 0.0], 2.0, 10.0, stop)
    assert mine.status == "stopped" and mine.message == ref.message
    assert mine.q[-1, 0] == pytest.approx(0.6) and np.array_equal(mine.q, ref.q)


def test_unrolled_loop_fails_as_the_generic_one_does():
    blow_up = unpacked(lambda t, s, a, b: (math.inf if t > 0.3 else 1.0, 0.0, 0.0))
    divide = unpacked(lambda t, s, a, b: (1.0 / (0.5 - t) if t < 0.5 else 1.0 / 0.0, 0.0, 0.0))
    for field, reason in ((blow_up, "non-finite state"), (divide, "float division by zero")):
        mine = rk4(field, [0.0, 0.0, 0.0], 1.0, 10.0)
        ref = INTEGRATORS["rk4"](lambda t, q, f=field: f(t, q), [0.0, 0.0, 0.0], 1.0, 10.0)
        assert mine.status == ref.status == "failed" and mine.message == ref.message
        assert reason in mine.message and np.array_equal(mine.q, ref.q)


@settings(max_examples=50, deadline=None)
@given(
    st.sampled_from(PROFILES + [Quintic(1.5, 0.0, 2.0, 4.0), Quintic(1.0, 3.0, 0.0, 2.0, -1)]),
    st.lists(st.floats(-1.0, 6.0), min_size=1, max_size=40),
)
def test_profile_values_are_its_calls_bit_for_bit(profile, times):
    t = np.array(times + [0.0, profile.up, profile.duration] if hasattr(profile, "up") else times)
    assert profile.values(t).tolist() == [profile(x) for x in t.tolist()]
    assert profile.constant is None or all(profile(x) == profile.constant for x in times)
