"""Brent's bracketing root finder and bounded minimiser, in plain Python.

The two scalar solvers the locate-and-classify core needs, step for step the algorithms of
``scipy.optimize.brentq`` (Brent 1973, chapter 4, as in scipy's ``brentq.c``) and
``scipy.optimize.minimize_scalar(method="bounded")`` (``fminbound``, Brent's chapter 5), so
they return the same numbers. Why not scipy's: importing ``scipy.optimize`` costs about
0.37 s, more than a whole ``scp classify`` of the paper's five-bar after this package's own
imports, for two loops of 40 lines whose cost is in the function evaluations anyway.
``tests/test_brent.py`` compares both with scipy's on many functions.

Each method is written once, as steps on a state array (:func:`brent_step`,
:func:`fmin_step`) that leave the function evaluations to their caller:
:func:`brentq` and :func:`fminbound` drive them in Python, and the compiled location loops
(:mod:`sccli.kernels.compiled.locate`) compile the same steps with numba and drive them there.
The steps use only float arithmetic, ``abs``, ``min``, ``max`` and :mod:`math` (and call no
other function of ours, which numba could not compile with them), so both give the same
numbers.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

#: scipy's defaults: relative tolerance of ``brentq`` and its iteration limit.
RTOL = 4 * 2.220446049250313e-16
MAXITER = 100
#: scipy's defaults for the bounded minimiser: absolute tolerance and evaluation limit.
XATOL = 1e-5
MAXFUN = 500
SQRT_EPS = math.sqrt(2.2e-16)
GOLDEN = 0.5 * (3.0 - math.sqrt(5.0))
#: The state of :func:`brent_step`: the current and previous iterates, the other end of the
#: bracket (block), their function values, and the previous two steps.
XPRE, XCUR, XBLK, FPRE, FCUR, FBLK, SPRE, SCUR = range(8)
#: The state of :func:`fmin_step`: the bracket, the point to evaluate next, the three best
#: points (``xf`` best, ``nfc`` second, ``fulc`` third) and their values, the last two steps
#: and the number of evaluations.
A, B, X, XF, NFC, FULC, FX, FNFC, FFULC, RAT, E, NUM = range(12)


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
    fa, fb = float(f(float(a))), float(f(float(b)))
    if fa == 0:
        return float(a)
    if fb == 0:
        return float(b)
    if math.copysign(1.0, fa) == math.copysign(1.0, fb):
        raise ValueError("f(a) and f(b) must have different signs")
    state = brent_start(float(a), float(b), fa, fb)
    for _ in range(maxiter):
        if brent_step(state, xtol, rtol):
            return float(state[XCUR])
        state[FCUR] = float(f(float(state[XCUR])))
    raise RuntimeError(f"brentq: no convergence after {maxiter} iterations (x = {state[XCUR]!r})")


def brent_start(a: float, b: float, fa: float, fb: float) -> np.ndarray:
    """The state of :func:`brent_step` for the bracket ``[a, b]`` (values ``fa``, ``fb``)."""
    state = np.zeros(8)
    state[XPRE], state[XCUR], state[FPRE], state[FCUR] = a, b, fa, fb
    return state


def brent_step(state: np.ndarray, xtol: float, rtol: float) -> bool:
    """One iteration of Brent's method: True when ``state[XCUR]`` is the root; else it is
    moved to the next point, whose function value the caller puts in ``state[FCUR]``."""
    xpre, xcur, xblk = float(state[XPRE]), float(state[XCUR]), float(state[XBLK])
    fpre, fcur, fblk = float(state[FPRE]), float(state[FCUR]), float(state[FBLK])
    spre, scur = float(state[SPRE]), float(state[SCUR])
    if fpre != 0 and fcur != 0 and math.copysign(1.0, fpre) != math.copysign(1.0, fcur):
        xblk, fblk = xpre, fpre
        spre = scur = xcur - xpre
    if abs(fblk) < abs(fcur):
        xpre, xcur, xblk = xcur, xblk, xcur
        fpre, fcur, fblk = fcur, fblk, fcur
    delta = (xtol + rtol * abs(xcur)) / 2
    sbis = (xblk - xcur) / 2
    done = fcur == 0 or abs(sbis) < delta
    if not done:
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:  # interpolate (secant)
                num, den = -fcur * (xcur - xpre), fcur - fpre
            else:  # extrapolate (inverse quadratic)
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                num, den = -fcur * (fblk * dblk - fpre * dpre), dblk * dpre * (fblk - fpre)
            # num / den as C computes it (scipy's brentq is C): inf or NaN for a zero
            # denominator (underflowed products of tiny values), which the test below
            # rejects for a bisection step, instead of Python's ZeroDivisionError
            if den == 0:
                stry = (
                    math.nan if num == 0 else math.copysign(math.inf, num) * math.copysign(1.0, den)
                )
            else:
                stry = num / den
            if 2 * abs(stry) < min(abs(spre), 3 * abs(sbis) - delta):
                spre, scur = scur, stry  # a good short step
            else:
                spre = scur = sbis
        else:
            spre = scur = sbis
        xpre, fpre = xcur, fcur
        xcur += scur if abs(scur) > delta else (delta if sbis > 0 else -delta)
    state[XPRE], state[XCUR], state[XBLK] = xpre, xcur, xblk
    state[FPRE], state[FCUR], state[FBLK] = fpre, fcur, fblk
    state[SPRE], state[SCUR] = spre, scur
    return done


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
    state = fmin_start(float(lo), float(hi))
    while not fmin_step(state, float(f(float(state[X]))), xatol, maxfun):
        pass
    return float(state[XF]), float(state[FX])


def fmin_start(lo: float, hi: float) -> np.ndarray:
    """The state of :func:`fmin_step` on ``[lo, hi]``; ``f`` is first wanted at ``state[X]``."""
    state = np.zeros(12)
    state[A], state[B] = lo, hi
    state[FULC] = state[NFC] = state[XF] = state[X] = lo + GOLDEN * (hi - lo)
    return state


def fmin_step(state: np.ndarray, fu: float, xatol: float, maxfun: int) -> bool:
    """Take ``fu = f(state[X])``, then propose the next point into ``state[X]``: a parabolic
    step where it is acceptable, else golden section. True when the minimiser is done
    (bracket within tolerance, or ``maxfun`` evaluations spent): the minimum is
    ``state[XF]``, its value ``state[FX]``."""
    a, b, x, xf = float(state[A]), float(state[B]), float(state[X]), float(state[XF])
    nfc, fulc, fx = float(state[NFC]), float(state[FULC]), float(state[FX])
    fnfc, ffulc, rat, e = (
        float(state[FNFC]),
        float(state[FFULC]),
        float(state[RAT]),
        float(state[E]),
    )
    num = int(state[NUM]) + 1
    if num == 1:  # the first point
        fx = ffulc = fnfc = fu
    elif fu <= fx:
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
    tol1 = SQRT_EPS * abs(xf) + xatol / 3.0
    tol2 = 2.0 * tol1
    done = (num > 1 and num >= maxfun) or not abs(xf - xm) > tol2 - 0.5 * (b - a)
    if not done:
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
                    side = xm - xf  # its sign, +1 for zero (scipy's np.sign(x) + (x == 0))
                    rat = tol1 * ((-1.0 if side < 0 else 1.0) if side == side else side)
            else:
                golden = True
        if golden:
            e = (a - xf) if xf >= xm else (b - xf)
            rat = GOLDEN * e
        sign = (-1.0 if rat < 0 else 1.0) if rat == rat else rat
        x = xf + sign * max(abs(rat), tol1)
    state[A], state[B], state[X], state[XF], state[NFC], state[FULC] = a, b, x, xf, nfc, fulc
    state[FX], state[FNFC], state[FFULC], state[RAT], state[E] = fx, fnfc, ffulc, rat, e
    state[NUM] = num
    return done
