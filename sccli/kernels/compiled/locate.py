"""The location loops of :mod:`sccli.core.locate`, compiled: Brent's root finder and bounded
minimiser (:mod:`sccli.core.brent`, step for step) on a 1-D parametrisation ``tau -> x`` whose
points are evaluated by :func:`~sccli.kernels.compiled.linear.evaluate_one`.

A parametrisation is one tuple ``par = (kind, pieces, geo, aux, seen_lam, seen_x, seen_n,
cscale)`` (one type for both kinds, so each loop compiles once):

* ``kind = CURVE``: one or two pieces of ``classify``'s traced curve
  (:class:`sccli.curve.trace.Piece`); ``geo`` rows ``a.u, b.u, ta, tb, normal`` per piece,
  ``aux = (length_0, length_1, curve length, xtol, eta_tol)``, ``cscale`` the curve's scale
  (points are scaled, ``q = x / cscale``), ``seen_*`` each piece's computed points
  (:meth:`~sccli.curve.trace.Piece.point`'s cache, at most :data:`CAP`). With two pieces
  ``tau`` runs over ``[-1, 0]`` on the first and ``[0, 1]`` on the second.
* ``kind = HERMITE``: the cubic Hermite interpolant of ``track``'s samples
  (:func:`sccli.motion.passages.hermite_value`); ``geo`` rows ``q`` then ``qdot`` of ``m``
  samples, ``aux`` their times; points are plain ``q``.

``model = (chains, u, tangent, w, scale)``: the arrays of :mod:`sccli.kernels.model`.
Test functions (``test``): :data:`NU0` ... :data:`SLOPE`, as :mod:`sccli.core.locate` names them.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sccli.core import brent
from sccli.kernels.compiled.correct import bordered_newton
from sccli.kernels.compiled.linear import evaluate_one

CURVE, HERMITE = 0, 1
#: Test functions: ``nu_0``, ``nu_u . chord`` (piece 0's normal), ``p_det``, the ``s``,
#: ``nu`` and ``p`` measures, and the slope of ``p_det`` (fourth-order central differences).
NU0, NU_CHORD, P_DET, S, NU, P, SLOPE = range(7)
#: The points of :data:`SLOPE`'s fourth-order central difference, in steps ``h``.
STEPS = (-2.0, -1.0, 1.0, 2.0)
#: Points a piece keeps (Python's cache keeps all): more than the locations on one piece can
#: ask for (three bounded minimisations of at most 500 points, a touch refinement of at most
#: 400, a root of at most 102).
CAP = 2048
#: Iterations of the bordered Newton corrector of a piece point (Curve.bordered_newton).
BORDERED_ITERS = 30
#: Brent's limits (scipy's defaults, :mod:`sccli.core.brent`).
RTOL, MAXITER, MAXFUN = brent.RTOL, brent.MAXITER, brent.MAXFUN
#: Status of a root search.
FOUND, NO_CONVERGENCE = 0, 1


@njit(cache=True, error_model="numpy", inline="always")
def _piece_point(par, model, j, lam):
    """Piece ``j``'s curve point at ``lam`` (:meth:`sccli.curve.trace.Piece.point`)."""
    geo, aux, seen_lam, seen_x, seen_n, cscale = par[2], par[3], par[4], par[5], par[6], par[7]
    a, b = geo[5 * j], geo[5 * j + 1]
    if lam <= 0.0:
        return a.copy()
    if lam >= 1.0:
        return b.copy()
    count = seen_n[j]
    lo, hi, ilo, ihi = 0.0, 1.0, -1, -1
    for k in range(count):
        x = seen_lam[j, k]
        if x == lam:
            return seen_x[j, k].copy()
        if lam > x > lo:
            lo, ilo = x, k
        elif lam < x < hi:
            hi, ihi = x, k
    normal, length = geo[5 * j + 4], aux[j]
    n1 = len(a)
    guess = np.empty(n1)
    if hi - lo < 0.05:
        ulo = a if ilo < 0 else seen_x[j, ilo]
        uhi = b if ihi < 0 else seen_x[j, ihi]
        w = (lam - lo) / (hi - lo)
        for i in range(n1):
            guess[i] = ulo[i] + w * (uhi[i] - ulo[i])
    else:  # the cubic Hermite guess (Piece.guess)
        ta, tb = geo[5 * j + 2], geo[5 * j + 3]
        l2, l3 = lam * lam, lam * lam * lam
        c0, c1 = 2 * l3 - 3 * l2 + 1, l3 - 2 * l2 + lam
        c2, c3 = -2 * l3 + 3 * l2, l3 - l2
        for i in range(n1):
            guess[i] = c0 * a[i] + c1 * ta[i] + c2 * b[i] + c3 * tb[i]
    off = 0.0
    for i in range(n1):
        off += normal[i] * (guess[i] - a[i])
    shift = lam * length - off
    for i in range(n1):
        guess[i] += shift * normal[i]
    chains, u = model[0], model[1]
    x = bordered_newton(chains, u, cscale, guess, normal, aux[2], aux[3], aux[4], BORDERED_ITERS)
    if count < seen_lam.shape[1]:
        seen_lam[j, count] = lam
        seen_x[j, count] = x
        seen_n[j] = count + 1
    return x


@njit(cache=True, error_model="numpy", inline="always")
def _hermite_point(par, tau):
    """The Hermite interpolant of the samples at ``tau`` (:func:`hermite_value`)."""
    geo, t = par[2], par[3]
    m = len(t)
    k = min(max(np.searchsorted(t, tau, side="right") - 1, 0), m - 2)
    h = t[k + 1] - t[k]
    x = (tau - t[k]) / h
    x2, x3 = math.pow(x, 2.0), math.pow(x, 3.0)
    h00, h10 = 2 * x3 - 3 * x2 + 1, x3 - 2 * x2 + x
    h01, h11 = -2 * x3 + 3 * x2, x3 - x2
    q0, q1, v0, v1 = geo[k], geo[k + 1], geo[m + k], geo[m + k + 1]
    out = np.empty(geo.shape[1])
    for i in range(len(out)):
        out[i] = h00 * q0[i] + h10 * h * v0[i] + h01 * q1[i] + h11 * h * v1[i]
    return out


@njit(cache=True, error_model="numpy")
def point(par, model, tau):
    """The parametrisation's point at ``tau``."""
    if par[0] == HERMITE:
        return _hermite_point(par, tau)
    j, lam = 0, tau  # one piece, or the first (tau < 0) or second of two
    if par[1] == 2 and tau >= 0:
        j = 1
    elif par[1] == 2:
        lam = 1.0 + tau
    return _piece_point(par, model, j, lam)


@njit(cache=True, error_model="numpy", inline="always")
def _evaluate(par, model, tau, buf):
    """:func:`evaluate_one` at the point ``tau`` into ``buf``."""
    x = point(par, model, tau)
    chains, u, tangent, w, scale = model
    if par[0] == CURVE:
        cscale = par[7]
        for i in range(len(x)):
            x[i] = x[i] / cscale[i]
    evaluate_one(chains, u, x, tangent, w, scale, buf)


@njit(cache=True, error_model="numpy", inline="always")
def _plain(par, model, test, tau, buf):
    """A test function other than :data:`SLOPE` at ``tau``."""
    _evaluate(par, model, tau, buf)
    n = model[0].shape[0]
    if test == NU0:
        return buf[3 * n]
    if test == NU_CHORD:
        normal, cscale = par[2][4], par[7]
        total = 0.0
        for i in range(n + 1):
            total += (buf[3 * n + i] * cscale[i]) * normal[i]
        return total
    if test == P_DET:
        return buf[6 * n + 4]
    return buf[6 * n + 1 + (test - S)]  # the s, nu and p measures


@njit(cache=True, error_model="numpy")
def value(par, model, test, tau, h, buf):
    """The test function ``test`` at ``tau`` (``h``: the difference step of :data:`SLOPE`,
    as :func:`sccli.core.locate.Param.touch` takes it)."""
    if test != SLOPE:
        return _plain(par, model, test, tau, buf)
    f = np.empty(4)
    for k in range(4):  # one call site: _plain is inlined where it is called
        f[k] = _plain(par, model, P_DET, tau + STEPS[k] * h, buf)
    return (f[0] - 8 * f[1] + 8 * f[2] - f[3]) / (12 * h)


#: Brent's methods, the steps of :mod:`sccli.core.brent` compiled (one source for both loops).
_brent_start = njit(cache=True)(brent.brent_start)
_brent_step = njit(cache=True, error_model="numpy")(brent.brent_step)
_fmin_start = njit(cache=True)(brent.fmin_start)
_fmin_step = njit(cache=True, error_model="numpy")(brent.fmin_step)


@njit(cache=True, error_model="numpy")
def brentq(par, model, test, a, b, xtol, h, buf):
    """:func:`sccli.core.brent.brentq` of ``value(test)`` on ``[a, b]`` (signs checked by the
    caller): ``(root, status)``."""
    fa, fb = value(par, model, test, a, h, buf), value(par, model, test, b, h, buf)
    if fa == 0:
        return a, FOUND
    if fb == 0:
        return b, FOUND
    state = _brent_start(a, b, fa, fb)
    for _ in range(MAXITER):
        if _brent_step(state, xtol, RTOL):
            return state[brent.XCUR], FOUND
        state[brent.FCUR] = value(par, model, test, state[brent.XCUR], h, buf)
    return state[brent.XCUR], NO_CONVERGENCE


@njit(cache=True, error_model="numpy")
def fminbound(par, model, test, lo, hi, xatol, buf):
    """:func:`sccli.core.brent.fminbound` of ``value(test)`` on ``[lo, hi]``: ``(x, f(x))``."""
    state = _fmin_start(lo, hi)
    while not _fmin_step(state, value(par, model, test, state[brent.X], 0.0, buf), xatol, MAXFUN):
        pass
    return state[brent.XF], state[brent.FX]


@njit(cache=True, error_model="numpy", inline="always")
def _buffer(model):
    """Scratch for :func:`evaluate_one` of the model's points."""
    n, dof = model[0].shape[0], len(model[2])
    return np.empty(n * (dof + 6) + 5)


@njit(cache=True, error_model="numpy")
def root(par, model, test, lo, hi, xtol):
    """``tau`` where ``test`` changes sign on ``[lo, hi]``: ``(tau, status)``, as
    :meth:`sccli.core.locate.Param.root` (an end when the ends do not bracket a root)."""
    buf = _buffer(model)
    fa, fb = value(par, model, test, lo, 0.0, buf), value(par, model, test, hi, 0.0, buf)
    if not math.isfinite(fa * fb):  # an end beyond the float range: keep the other end
        return (hi if math.isfinite(fb) else lo), FOUND
    if fa == 0 or fb == 0 or fa * fb > 0:
        return (lo if abs(fa) <= abs(fb) else hi), FOUND
    return brentq(par, model, test, lo, hi, xtol, 0.0, buf)


@njit(cache=True, error_model="numpy")
def minimum(par, model, test, lo, hi, start_tau, start_value, xtol):
    """``tau`` of the smallest ``test`` measure on ``[lo, hi]``, as
    :meth:`sccli.core.locate.Param.minimum` (the start when the minimiser does no better)."""
    x, fx = fminbound(par, model, test, lo, hi, xtol, _buffer(model))
    return x if fx <= start_value else start_tau


@njit(cache=True, error_model="numpy")
def touch(par, model, lo, hi, tau, xtol, touch_step):
    """``tau`` of an exact platform singularity refined, as
    :meth:`sccli.core.locate.Param.touch`: ``(tau, status)``."""
    buf = _buffer(model)
    span = hi - lo
    h = touch_step * span
    a, b = max(lo + 2 * h, tau - 1e-3 * span), min(hi - 2 * h, tau + 1e-3 * span)
    if not a < tau < b or not math.isfinite(value(par, model, P_DET, tau, h, buf)):
        return tau, FOUND
    for test in (P_DET, SLOPE):
        fa, fb = value(par, model, test, a, h, buf), value(par, model, test, b, h, buf)
        if fa * fb < 0:
            return brentq(par, model, test, a, b, xtol, h, buf)
    return tau, FOUND
