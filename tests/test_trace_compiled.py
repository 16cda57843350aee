"""The compiled stepping loop of ``classify`` (:mod:`sccli.kernels.compiled.trace`) against the
Python stepper (:class:`sccli.curve.trace.Stepper`) on the same compiled evaluations.

The compiled loop runs only the *quiet* steps, those on which no event test and no stop can
fire, and hands every other step to Python. So a classify with it must be the classify
without it: the same samples, the same events at the same places, the same ending.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("numba")
from test_kernels import TRANSLATING, scenario  # noqa: E402

from sccli.curve.classify import Settings, classify  # noqa: E402
from sccli.curve.stops import periods  # noqa: E402
from sccli.curve.trace import ALL_TESTS, Curve, Stepper, start_sigma  # noqa: E402
from sccli.kernels.model import model  # noqa: E402
from sccli.kernels.trace import CompiledCurve, for_curve  # noqa: E402
from sccli.spec import known_scenarios, load_scenario  # noqa: E402

#: A few units in the last place (another libm may round a power differently).
ULPS = 1e-15


def python_steps(self, stepper, samples, left, ends, budget):
    """:meth:`CompiledCurve.quiet` replaced by one Python step: nothing is quiet."""
    b, reason = stepper.advance()
    return [], b, reason, left, ALL_TESTS


def same(a, b):
    np.testing.assert_allclose(a, b, rtol=ULPS, atol=ULPS)


@pytest.mark.parametrize("name", sorted(set(known_scenarios()) | set(TRANSLATING)))
def test_classify_with_quiet_steps_is_classify_without(name, monkeypatch):
    """Covered scenarios: the compiled quiet steps against Python's steps. The others (a
    turning or curved path): ``compiled=True`` falls back to the numpy classify."""
    s = scenario(name) if name in TRANSLATING else load_scenario(name)
    st = Settings(**s.classify_options)
    fast = classify(s.mechanism, s.path, s.q0, st, compiled=True)
    if model(s.mechanism, s.path) is None:  # not covered (a turning or curved path): numpy
        assert for_curve(Curve(s.mechanism, s.path, s.q0)) is None
        slow = classify(s.mechanism, s.path, s.q0, st, compiled=False)
    else:
        monkeypatch.setattr(CompiledCurve, "quiet", python_steps)
        slow = classify(s.mechanism, s.path, s.q0, st, compiled=True)
    assert (fast.status, fast.message) == (slow.status, slow.message)
    assert [e.label for e in fast.events] == [e.label for e in slow.events]
    for a, b in zip(fast.events, slow.events, strict=True):
        same(a.q, b.q)
        same(a.arc, b.arc)
        assert a.test == b.test and a.note == b.note
    same(fast.curve.q, slow.curve.q)
    same(fast.curve.arc, slow.curve.arc)
    same(fast.curve.p, slow.curve.p)


@pytest.mark.parametrize("name", sorted(TRANSLATING))
def test_compiled_steps_are_the_python_steps(name):
    """With no test able to fire (no stop, no candidate: near_tol below every measure) all
    steps are quiet; the samples equal the Python stepper's, sigma flips included."""
    s = scenario(name)
    curve = Curve(s.mechanism, s.path, s.q0, compiled=for_curve)
    u0, ok, _, _ = curve.newton(curve.to_u(s.q0))
    assert ok
    first = curve.sample(u0, 0.0, None, sign=start_sigma(curve, u0, 1))
    slow, fast = (
        Stepper(curve, first, 0.5 * curve.length),
        Stepper(curve, first, 0.5 * curve.length),
    )
    want = [first]
    for _ in range(60):
        b, _ = slow.advance()
        if b is None:
            break
        want.append(b)
    ends = (first, u0, periods(curve), -math.inf, math.inf, math.inf, -math.inf)
    got = [first]
    while len(got) < len(want):
        quiet, b, reason, _, _ = curve.compiled.quiet(fast, got, False, ends, len(want) - len(got))
        got += quiet + ([b] if b is not None else [])
        assert not reason
    assert len(got) == len(want)
    for a, b in zip(got, want, strict=True):
        same(a.u, b.u)
        same(a.tangent, b.tangent)
        assert a.sigma == b.sigma
        same(a.arc, b.arc)
        same([a.m.s, a.m.nu, a.m.p], [b.m.s, b.m.nu, b.m.p])
    same(fast.h, slow.h)
    same(fast.bend, slow.bend)
