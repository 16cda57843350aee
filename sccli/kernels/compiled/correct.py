"""The Newton correctors of ``classify``'s curve tracer, compiled
(:class:`sccli.curve.trace.Curve`: ``residual``, ``newton``, ``bordered_newton``)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sccli.kernels.compiled.field import point
from sccli.kernels.compiled.linalg import solve


@njit(cache=True)
def residual(chains, u, scale, x, eta, jac):
    """``eta`` and ``J_u`` at scaled ``x`` (:meth:`sccli.curve.trace.Curve.residual`), in place."""
    n = chains.shape[0]
    q = x / scale
    js, d = np.empty(n), np.empty(n)
    point(chains, u, q, eta, js, d)
    jac[:, :] = 0.0
    for i in range(n):
        jac[i, 0] = js[i] / scale[0]
        jac[i, i + 1] = d[i] / scale[i + 1]


@njit(cache=True)
def _norm(v):
    total = 0.0
    for x in v:
        total += x * x
    return math.sqrt(total)


@njit(cache=True)
def _max_abs(v):
    out = 0.0
    for x in v:
        out = max(out, abs(x))
    return out


@njit(cache=True)
def newton(chains, u, scale, x0, max_first, length, xtol, eta_tol, max_newton):
    """Minimum-norm Newton onto ``eta = 0`` (:meth:`sccli.curve.trace.Curve.newton`).

    Returns ``(x, ok, steps, moved)``.
    """
    n = chains.shape[0]
    x = x0.copy()
    eta, jac = np.empty(n), np.empty((n, len(x0)))
    last = np.inf
    for k in range(max_newton):
        residual(chains, u, scale, x, eta, jac)
        if k and last <= 3e-6 * length and _max_abs(eta) <= eta_tol:
            return x, True, k, _norm(x - x0)
        y, ok = solve(jac @ jac.T, eta)
        if not ok:
            return x, False, k, 0.0
        du = -(jac.T @ y)
        size = _norm(du)
        if not math.isfinite(size) or (k == 0 and size > max_first) or size > 2 * last:
            return x, False, k, 0.0
        x += du
        if size <= xtol or (k and size <= 1e-7 * length):
            return x, True, k + 1, _norm(x - x0)
        last = size
    return x, False, max_newton, 0.0


@njit(cache=True)
def bordered_newton(chains, u, scale, x0, normal, length, xtol, eta_tol, iters):
    """Newton onto ``eta = 0`` in the hyperplane through ``x0`` normal to ``normal``
    (:meth:`sccli.curve.trace.Curve.bordered_newton`)."""
    n = chains.shape[0]
    n1 = len(x0)
    x = x0.copy()
    eta, jac = np.empty(n), np.empty((n, n1))
    a, rhs = np.empty((n1, n1)), np.zeros(n1)
    last = np.inf
    for _ in range(iters):
        residual(chains, u, scale, x, eta, jac)
        if last <= 3e-6 * length and _max_abs(eta) <= eta_tol:
            break
        a[:n] = jac
        a[n] = normal
        rhs[:n] = -eta
        du, ok = solve(a, rhs)
        if not ok:
            break
        x += du
        last = _norm(du)
        if last <= xtol or last <= 1e-8 * length:
            break
    return x
