"""The SC field of eq. 19 and the RK4 loop of ``track``, compiled.

Each function repeats, operation for operation, a float kernel of :mod:`sccli.motion` (the
SC field of :mod:`sccli.motion.controller` with the translating kernels of
:mod:`sccli.motion.kernels`, the RK4 step of :mod:`sccli.motion.integrate`, the profiles of
:mod:`sccli.motion.profiles`), so both give the same numbers up to the order of a few
additions. Errors cannot be raised from inside the loop as Python does, so they come back as
codes (:data:`OK`, :data:`DIVISION`, :data:`DOMAIN`, :data:`NONFINITE`, :data:`STOPPED`).
The innermost functions are inlined into the loop (``inline="always"``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sccli.kernels.model import ARM, HALF_ROD2, PRISMATIC

OK, DIVISION, DOMAIN, NONFINITE, STOPPED = 0, 1, 2, 3, 4


@njit(cache=True, error_model="numpy", inline="always")
def chain(chains, u, s, th, i):
    """Chain ``i`` at path parameter ``s`` and actuator coordinate ``th``: its rod vector
    ``r = (rx, ry, rz)``, ``eta_i``, ``j_s,i`` and ``d_ii`` (the formulas of
    :mod:`sccli.motion.kernels`; elements indexed directly, no array views)."""
    if chains[i, PRISMATIC] != 0.0:
        rx = chains[i, 0] + s * u[0]
        ry = chains[i, 1] + s * u[1]
        rz = chains[i, 2] + s * u[2]
        eta = 0.5 * (rx * rx + ry * ry + rz * rz - th * th)
        return rx, ry, rz, eta, rx * u[0] + ry * u[1] + rz * u[2], -th
    cs, sn = math.cos(th), math.sin(th)
    ex = cs * chains[i, 3] + sn * chains[i, 6]
    ey = cs * chains[i, 4] + sn * chains[i, 7]
    ez = cs * chains[i, 5] + sn * chains[i, 8]
    arm = chains[i, ARM]
    rx = chains[i, 0] + s * u[0] - arm * ex
    ry = chains[i, 1] + s * u[1] - arm * ey
    rz = chains[i, 2] + s * u[2] - arm * ez
    eta = 0.5 * (rx * rx + ry * ry + rz * rz) - chains[i, HALF_ROD2]
    cx, cy, cz = ey * rz - ez * ry, ez * rx - ex * rz, ex * ry - ey * rx
    d = -arm * (chains[i, 9] * cx + chains[i, 10] * cy + chains[i, 11] * cz)
    return rx, ry, rz, eta, rx * u[0] + ry * u[1] + rz * u[2], d


@njit(cache=True, error_model="numpy", inline="always")
def point(chains, u, q, eta, js, d):
    """``eta``, ``j_s`` and the diagonal of ``D_theta phi`` at ``q = (s, theta)`` (in place;
    the RK4 loop's innermost call)."""
    for i in range(chains.shape[0]):
        _, _, _, eta[i], js[i], d[i] = chain(chains, u, q[0], q[1 + i], i)


@njit(cache=True, error_model="numpy", inline="always")
def rate(eta, js, d, gain, b, normalize, work, out):
    """Eq. 19 for diagonal ``J_theta``: ``qdot`` into ``out`` (``min_norm_diagonal``).

    ``work``: scratch, shape ``(5, n + 1)``. Returns :data:`OK` or :data:`DIVISION` (``nu = 0``).
    """
    n = len(d)
    pre, suf, nu, acc, v = 0, 1, 2, 3, 4  # rows of work
    for i in range(n):
        work[v, i] = gain[i] * eta[i]
    work[pre, 0] = 1.0
    work[suf, n] = 1.0
    for i in range(n):
        work[pre, i + 1] = work[pre, i] * d[i]
        work[suf, n - 1 - i] = work[suf, n - i] * d[n - 1 - i]
    nu0 = work[pre, n]
    work[nu, 0] = nu0
    nn = nu0 * nu0
    x0 = 0.0
    for i in range(n):
        p = work[pre, i] * work[suf, i + 1]
        nu_i = -js[i] * p
        work[nu, i + 1] = nu_i
        nn += nu_i * nu_i
        a = p * p * work[v, i]
        work[acc, i] = a
        x0 += js[i] * a
    for i in range(n - 1):
        mid = 1.0
        for k in range(i + 1, n):
            q = work[pre, i] * mid * work[suf, k + 1]
            cross = q * q * (js[k] * work[v, i] - js[i] * work[v, k])
            work[acc, i] += js[k] * cross
            work[acc, k] -= js[i] * cross
            mid *= d[k]
    if nn == 0.0:
        return DIVISION
    inv = 1.0 / nn
    if normalize:
        total = 0.0
        for j in range(n + 1):
            total += work[nu, j] * work[nu, j]
        b = b / math.sqrt(total)
    out[0] = b * nu0 - x0 * inv
    for i in range(n):
        out[i + 1] = b * work[nu, i + 1] - d[i] * work[acc, i] * inv
    return OK


@njit(cache=True, error_model="numpy", inline="always")
def smoothstep5(x):
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    return x * x * x * (10.0 + x * (-15.0 + 6.0 * x))


@njit(cache=True, error_model="numpy", inline="always")
def profile(p, t):
    """``b(t)`` of a packed profile ``p = (kind, sign * value, up, down, duration)``:
    kind 0 constant, 1 quintic (:mod:`sccli.motion.profiles`)."""
    if p[0] == 0.0:
        return p[1]
    r = 1.0
    up, down, duration = p[2], p[3], p[4]
    if up > 0.0 and t < up:
        r = smoothstep5(t / up)
    if down > 0.0 and t > duration - down:
        r = min(r, smoothstep5((duration - t) / down))
    return p[1] * r


@njit(cache=True, error_model="numpy", inline="always")
def finite(q) -> bool:
    """All of ``q`` is finite: ``0 * x`` is ``+-0`` for a finite ``x``, NaN for an inf or NaN,
    so one test of the sum answers for all (no branch per element)."""
    zero = 0.0
    for j in range(len(q)):
        zero += 0.0 * q[j]
    return zero == 0.0


@njit(cache=True, error_model="numpy")
def rk4(chains, u, gain, prof, normalize, lo, hi, h, k0, buf):
    """RK4 steps ``k0 .. k0 + len(buf) - 2`` from the state ``buf[0]``, writing ``buf[j + 1]``.

    Each stage evaluates the SC field ``f(t, y)``: :data:`DOMAIN` on a non-finite ``y``, else
    :func:`point` and :func:`rate` with ``b = profile(t)``. The four stages are written out
    here, not through a helper that calls ``point`` and ``rate``: the same bits, but the
    five-bar loop took 6.6 ms with one stage helper inlined and 8.0 ms with it called,
    against 4.0 ms written out (numba inlines ``point`` and ``rate`` a level deeper).

    Returns ``(j, code)``: the steps taken and why the run ended (:data:`OK` when all were
    taken; :data:`STOPPED`: ``s`` outside ``[lo, hi]`` at the start of step ``k0 + j``).
    """
    n1 = buf.shape[1]
    h2, h6 = 0.5 * h, h / 6.0
    n = n1 - 1
    eta, js, d = np.zeros(n), np.zeros(n), np.zeros(n)
    work = np.zeros((5, n1))
    s1, s2, s3, s4 = np.zeros(n1), np.zeros(n1), np.zeros(n1), np.zeros(n1)
    q, y = np.zeros(n1), np.zeros(n1)
    for j in range(buf.shape[0] - 1):
        for i in range(n1):  # a copy, not the view buf[j]: a view per step costs more
            q[i] = buf[j, i]
        t = (k0 + j) * h
        code = OK if finite(q) else DOMAIN
        b_mid = profile(prof, t + h2)  # b of the two middle stages, once
        if code == OK:
            point(chains, u, q, eta, js, d)
            code = rate(eta, js, d, gain, profile(prof, t), normalize, work, s1)
        if code != OK:
            return j, code
        if not lo <= q[0] <= hi:
            return j, STOPPED
        zero = 0.0  # finite(y) in the same loop
        for i in range(n1):
            y[i] = q[i] + h2 * s1[i]
            zero += 0.0 * y[i]
        code = OK if zero == 0.0 else DOMAIN
        if code == OK:
            point(chains, u, y, eta, js, d)
            code = rate(eta, js, d, gain, b_mid, normalize, work, s2)
        if code != OK:
            return j, code
        zero = 0.0  # finite(y) in the same loop
        for i in range(n1):
            y[i] = q[i] + h2 * s2[i]
            zero += 0.0 * y[i]
        code = OK if zero == 0.0 else DOMAIN
        if code == OK:
            point(chains, u, y, eta, js, d)
            code = rate(eta, js, d, gain, b_mid, normalize, work, s3)
        if code != OK:
            return j, code
        zero = 0.0  # finite(y) in the same loop
        for i in range(n1):
            y[i] = q[i] + h * s3[i]
            zero += 0.0 * y[i]
        code = OK if zero == 0.0 else DOMAIN
        if code == OK:
            point(chains, u, y, eta, js, d)
            code = rate(eta, js, d, gain, profile(prof, t + h), normalize, work, s4)
        if code != OK:
            return j, code
        total = 0.0
        for i in range(n1):
            buf[j + 1, i] = q[i] + h6 * (s1[i] + 2.0 * (s2[i] + s3[i]) + s4[i])
            total += buf[j + 1, i]
        if not math.isfinite(total):
            return j, NONFINITE
    return buf.shape[0] - 1, OK


@njit(cache=True, error_model="numpy")
def rates(eta, j_s, d_theta, gain, b, normalize, out):
    """Eq. 19 at ``N`` points (:func:`rate` on each); NaN where ``nu = 0`` exactly. Each point
    is copied into scratch (a view per point costs more than the arithmetic)."""
    count, n = eta.shape
    work = np.zeros((5, n + 1))
    e, js, d, y = np.empty(n), np.empty(n), np.empty(n), np.empty(n + 1)
    for k in range(count):
        for i in range(n):
            e[i], js[i], d[i] = eta[k, i], j_s[k, i], d_theta[k, i]
        code = rate(e, js, d, gain, b[k], normalize, work, y)
        for i in range(n + 1):
            out[k, i] = y[i] if code == OK else np.nan


@njit(cache=True, error_model="numpy")
def profiles(p, t, out):
    """``b(t)`` of a packed profile at every ``t`` (:func:`profile`)."""
    for k in range(len(t)):
        out[k] = profile(p, t[k])
