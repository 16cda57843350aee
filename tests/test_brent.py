"""Brent's root finder and bounded minimiser (sccli.core.brent) against scipy's, and against
closed-form roots and minima: the same numbers on many functions, brackets and tolerances."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq as scipy_brentq
from scipy.optimize import minimize_scalar

from sccli.core.brent import brentq, fminbound

#: (function, bracket, closed-form root)
ROOTS = [
    (lambda x: x**2 - 2, (0.0, 2.0), math.sqrt(2)),
    (lambda x: math.cos(x) - x, (0.0, 1.0), None),
    (lambda x: x**3, (-1.0, 0.5), 0.0),
    (lambda x: math.exp(x) - 10, (0.0, 5.0), math.log(10)),
    (lambda x: math.tanh(50 * (x - 0.3)), (-1.0, 1.0), 0.3),
    (lambda x: (x - 1e-3) * 1e-12, (-1.0, 1.0), 1e-3),
    (lambda x: math.copysign(1.0, x - 0.7), (0.0, 1.0), 0.7),  # a jump: bisection
    (lambda x: x - 1e6, (0.0, 2e6), 1e6),
    (lambda x: (x - 0.5) ** 5, (0.0, 2.0), 0.5),  # flat root
    (lambda x: math.sin(x), (3.0, 4.0), math.pi),
    (lambda x: 1.0 / (x - 0.25) + 2.0 if x != 0.25 else math.inf, (-1.0, 0.2), -0.25),
]


def outcome(solve, *args, **kwargs):
    """The value a solver returns, or the type of the exception it raises."""
    try:
        return solve(*args, **kwargs)
    except (ValueError, RuntimeError) as e:
        return type(e)


@pytest.mark.parametrize("xtol", [2e-12, 1e-13, 1e-8, 1e-3])
@pytest.mark.parametrize("case", range(len(ROOTS)))
def test_brentq_matches_scipy(case, xtol):
    f, (a, b), exact = ROOTS[case]
    ours = outcome(brentq, f, a, b, xtol=xtol)
    assert ours == outcome(scipy_brentq, f, a, b, xtol=xtol)
    if ours is RuntimeError:  # x**3 at xtol 2e-12: scipy does not converge either
        return
    if exact is not None:
        assert abs(ours - exact) <= 2 * (xtol + 4 * np.finfo(float).eps * abs(exact))


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.floats(-3, 3), min_size=2, max_size=5),
    st.floats(-4, 4),
    st.floats(0.1, 4),
)
def test_brentq_matches_scipy_on_polynomials(coefs, lo, width):
    f = np.polynomial.Polynomial(coefs)
    hi = lo + width
    ours = outcome(brentq, f, lo, hi, xtol=1e-13)
    assert ours == outcome(scipy_brentq, f, lo, hi, xtol=1e-13)
    if f(lo) * f(hi) > 0:
        assert ours is ValueError
    elif isinstance(ours, float):
        assert lo <= ours <= hi


def test_brentq_refuses_a_bad_bracket_and_bad_tolerances():
    with pytest.raises(ValueError):
        brentq(lambda x: x**2 + 1, -1.0, 1.0)
    with pytest.raises(ValueError):
        brentq(lambda x: x, -1.0, 1.0, xtol=0.0)
    assert brentq(lambda x: x, 0.0, 1.0) == 0.0  # an end that is the root


def test_brentq_reports_no_convergence():
    with pytest.raises(RuntimeError):
        brentq(lambda x: x - 0.3, 0.0, 1.0, maxiter=1)


#: (function, bounds, closed-form minimiser)
MINIMA = [
    (lambda x: (x - 0.3) ** 2, (0.0, 1.0), 0.3),
    (lambda x: abs(x - 0.123), (0.0, 1.0), 0.123),  # a V: golden steps
    (lambda x: math.cos(x), (2.0, 4.0), math.pi),
    (lambda x: x, (0.0, 1.0), 0.0),  # minimum at a bound
    (lambda x: -x, (0.0, 1.0), 1.0),
    (lambda x: (x - 5.0) ** 4, (0.0, 10.0), 5.0),  # flat minimum
    (lambda x: math.sqrt(abs(x - 1e-7)), (-1e-6, 1e-6), 1e-7),
    (lambda x: x**2 * (x - 2) ** 2 + 0.1 * x, (-1.0, 3.0), None),  # two wells
]


@pytest.mark.parametrize("xatol", [1e-5, 1e-10, 1e-13])
@pytest.mark.parametrize("case", range(len(MINIMA)))
def test_fminbound_matches_scipy(case, xatol):
    f, bounds, exact = MINIMA[case]
    x, fx = fminbound(f, *bounds, xatol=xatol)
    res = minimize_scalar(f, bounds=bounds, method="bounded", options={"xatol": xatol})
    assert (x, fx) == (res.x, res.fun)
    assert fx == f(x)
    if exact is not None:
        assert abs(x - exact) <= 10 * (1.5e-8 * abs(exact) + xatol) + 1e-6 * (exact in bounds)


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.floats(-3, 3), min_size=3, max_size=6),
    st.floats(-3, 3),
    st.floats(0.01, 4),
    st.sampled_from([1e-5, 1e-10]),
)
def test_fminbound_matches_scipy_on_polynomials(coefs, lo, width, xatol):
    f = np.polynomial.Polynomial(coefs)
    x, fx = fminbound(lambda t: float(f(t)), lo, lo + width, xatol=xatol)
    res = minimize_scalar(lambda t: float(f(t)), bounds=(lo, lo + width), method="bounded",
                          options={"xatol": xatol})  # fmt: skip
    assert (x, fx) == (res.x, res.fun)
    assert lo <= x <= lo + width


def test_fminbound_stops_after_maxfun_and_refuses_bad_bounds():
    calls = []
    fminbound(lambda x: calls.append(x) or (x - 0.3) ** 2, 0.0, 1.0, xatol=1e-14, maxfun=5)
    assert len(calls) == 5
    with pytest.raises(ValueError):
        fminbound(lambda x: x, 1.0, 0.0)
    with pytest.raises(ValueError):
        fminbound(lambda x: x, 0.0, math.inf)


def test_brentq_steps_over_an_underflowing_interpolation_as_scipy_does():
    """Found by hypothesis: products of values near 1e-240 underflow to a zero denominator in
    the inverse quadratic step; scipy (C) then gets inf and bisects, and so must we."""
    f = np.polynomial.Polynomial([-7.600477604927998e-249, 0.0, 5.719576295150654e-231])
    ours = brentq(f, 0.0, 1.0, xtol=1e-13)
    assert ours == scipy_brentq(f, 0.0, 1.0, xtol=1e-13)
    assert abs(ours - np.sqrt(7.600477604927998e-249 / 5.719576295150654e-231)) <= 1e-12
