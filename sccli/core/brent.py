"""Brent's bracketing root finder and bounded minimiser, in plain Python.

The two scalar solvers the locate-and-classify core needs, step for step the algorithms of
``scipy.optimize.brentq`` (Brent 1973, chapter 4, as in scipy's ``brentq.c``) and
``scipy.optimize.minimize_scalar(method="bounded")`` (``fminbound``, Brent's chapter 5), so
they return the same numbers. Why not scipy's: importing ``scipy.optimize`` costs about
0.37 s, more than a whole ``scp classify`` of the paper's five-bar after this package's own
imports, for two loops of 40 lines whose cost is in the function evaluations anyway.
``tests/test_brent.py`` compares both with scipy's on many functions.
"""

from __future__ import annotations

import math
from collections.abc import Callable

#: scipy's defaults: relative tolerance of ``brentq`` and its iteration limit.
RTOL = 4 * 2.220446049250313e-16
MAXITER = 100
#: scipy's defaults for the bounded minimiser: absolute tolerance and evaluation limit.
XATOL = 1e-5
MAXFUN = 500
_SQRT_EPS = math.sqrt(2.2e-16)
_GOLDEN = 0.5 * (3.0 - math.sqrt(5.0))


def brentq(
    f: Callable[[float], float],
    a: float,
    b: float,
    xtol: float = 2e-12,
    rtol: float = RTOL,
    maxiter: int = MAXITER,
) -> float:
    """A root of ``f`` in ``[a, b]``, where ``f(a)`` and ``f(b)`` have opposite signs.

    Inverse quadratic interpolation, secant steps and bisection (Brent's method); the root is
    found to within ``xtol + rtol |x|``.

    Raises
    ------
    ValueError
        ``f(a)`` and ``f(b)`` have the same sign, or a tolerance is not positive.
    RuntimeError
        No convergence within ``maxiter`` iterations.
    """
    if not xtol > 0 or rtol < RTOL:
        raise ValueError(f"xtol must be > 0 and rtol >= {RTOL:g}")
    xpre, xcur = float(a), float(b)
    fpre, fcur = float(f(xpre)), float(f(xcur))
    if fpre == 0:
        return xpre
    if fcur == 0:
        return xcur
    if math.copysign(1.0, fpre) == math.copysign(1.0, fcur):
        raise ValueError("f(a) and f(b) must have different signs")
    xblk = fblk = spre = scur = 0.0
    for _ in range(maxiter):
        if fpre != 0 and fcur != 0 and math.copysign(1.0, fpre) != math.copysign(1.0, fcur):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = (xtol + rtol * abs(xcur)) / 2
        sbis = (xblk - xcur) / 2
        if fcur == 0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:  # interpolate (secant)
                stry = _ratio(-fcur * (xcur - xpre), fcur - fpre)
            else:  # extrapolate (inverse quadratic)
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = _ratio(-fcur * (fblk * dblk - fpre * dpre), dblk * dpre * (fblk - fpre))
            if 2 * abs(stry) < min(abs(spre), 3 * abs(sbis) - delta):
                spre, scur = scur, stry  # a good short step
            else:
                spre = scur = sbis
        else:
            spre = scur = sbis
        xpre, fpre = xcur, fcur
        xcur += scur if abs(scur) > delta else (delta if sbis > 0 else -delta)
        fcur = float(f(xcur))
    raise RuntimeError(f"brentq: no convergence after {maxiter} iterations (x = {xcur!r})")


def _ratio(num: float, den: float) -> float:
    """``num / den`` as C computes it (scipy's brentq is C): ``inf`` or NaN for a zero
    denominator (underflowed products of tiny values), which the step test then rejects for a
    bisection step, instead of Python's ZeroDivisionError."""
    if den == 0:
        return math.nan if num == 0 else math.copysign(math.inf, num) * math.copysign(1.0, den)
    return num / den


def fminbound(
    f: Callable[[float], float],
    lo: float,
    hi: float,
    xatol: float = XATOL,
    maxfun: int = MAXFUN,
) -> tuple[float, float]:
    """``(x, f(x))`` at a local minimum of ``f`` on ``[lo, hi]`` (Brent's bounded method).

    Golden-section search with parabolic steps; ``x`` is found to within about
    ``sqrt(eps) |x| + xatol / 3``. As ``minimize_scalar(method="bounded")``, ends after
    ``maxfun`` evaluations at the best point so far.
    """
    if not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
        raise ValueError(f"bounds must be finite with lo <= hi, got [{lo!r}, {hi!r}]")
    a, b = float(lo), float(hi)
    fulc = a + _GOLDEN * (b - a)
    nfc = xf = fulc
    rat = e = 0.0
    fx = float(f(xf))
    num = 1
    ffulc = fnfc = fx
    xm = 0.5 * (a + b)
    tol1 = _SQRT_EPS * abs(xf) + xatol / 3.0
    tol2 = 2.0 * tol1
    while abs(xf - xm) > tol2 - 0.5 * (b - a):
        golden = True
        if abs(e) > tol1:  # try a parabolic fit
            golden = False
            r = (xf - nfc) * (fx - ffulc)
            q = (xf - fulc) * (fx - fnfc)
            p = (xf - fulc) * q - (xf - nfc) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                p = -p
            q = abs(q)
            r, e = e, rat
            if abs(p) < abs(0.5 * q * r) and q * (a - xf) < p < q * (b - xf):
                rat = (p + 0.0) / q
                x = xf + rat
                if (x - a) < tol2 or (b - x) < tol2:
                    rat = tol1 * _sign(xm - xf)
            else:
                golden = True
        if golden:
            e = (a - xf) if xf >= xm else (b - xf)
            rat = _GOLDEN * e
        x = xf + _sign(rat) * max(abs(rat), tol1)
        fu = float(f(x))
        num += 1
        if fu <= fx:
            if x >= xf:
                a = xf
            else:
                b = xf
            fulc, ffulc = nfc, fnfc
            nfc, fnfc = xf, fx
            xf, fx = x, fu
        else:
            if x < xf:
                a = x
            else:
                b = x
            if fu <= fnfc or nfc == xf:
                fulc, ffulc = nfc, fnfc
                nfc, fnfc = x, fu
            elif fu <= ffulc or fulc == xf or fulc == nfc:  # noqa: SIM109 (NaN: == not "in")
                fulc, ffulc = x, fu
        xm = 0.5 * (a + b)
        tol1 = _SQRT_EPS * abs(xf) + xatol / 3.0
        tol2 = 2.0 * tol1
        if num >= maxfun:
            break
    return xf, fx


def _sign(x: float) -> float:
    """``np.sign(x) + (x == 0)``: +1 for zero, as scipy's minimiser steps (NaN stays NaN)."""
    return x if x != x else (-1.0 if x < 0 else 1.0)
