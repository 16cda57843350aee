"""``classify``'s stepping loop (:meth:`sccli.curve.trace.Stepper.advance`), compiled, run over
the *quiet* steps: those on which none of the event tests of :mod:`sccli.curve.events` and
none of the stops of :mod:`sccli.curve.stops` can fire. The first step that is not quiet goes
back to Python, which processes it as every step was processed before.

Samples are records in arrays: ``u, tangent (K, n+1)``, ``sigma, arc (K,)`` and the
:func:`~sccli.kernels.compiled.linear.evaluate_one` buffer of each (``eta``, ``nu``, the
measures). Rows 0 and 1 hold the two samples before the run (row 0 only read when
``before > 1``); a run writes from row 2. Divisions follow numpy's rules (``inf``/NaN, no
exception), as the Python stepper's arrays do.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sccli.curve.trace import BOUNDS, MINIMA, NEAR_START, SIGNS
from sccli.kernels.compiled.correct import newton
from sccli.kernels.compiled.linear import evaluate_one

#: Why :func:`advance` failed (the messages of :meth:`Stepper.advance`), or ACCEPTED.
ACCEPTED, CORRECTOR, SHARP, COLLAPSED = 0, 1, 2, 3
#: How :func:`run` ended: at a step Python must see, at a failed step, out of steps.
LOUD, FAILED, BUDGET = 0, 1, 2


@njit(cache=True, error_model="numpy", inline="always")
def _dot(a, b):
    total = 0.0
    for i in range(len(a)):
        total += a[i] * b[i]
    return total


@njit(cache=True, error_model="numpy", inline="always")
def orient(model, cscale, u, previous, buf, tangent):
    """:meth:`sccli.curve.trace.Curve.sample` at scaled ``u``: ``buf`` and the unit tangent
    oriented along ``previous`` into ``tangent``; returns ``sigma``."""
    chains, mu, tan_p, w, mscale = model
    n1 = len(u)
    n = n1 - 1
    q = np.empty(n1)
    for i in range(n1):
        q[i] = u[i] / cscale[i]
    evaluate_one(chains, mu, q, tan_p, w, mscale, buf)
    for i in range(n1):
        tangent[i] = buf[3 * n + i] * cscale[i]
    norm = math.sqrt(_dot(tangent, tangent))
    for i in range(n1):
        tangent[i] = tangent[i] / norm if norm > 0 else 0.0
    sigma = 1 if _dot(tangent, previous) >= 0 else -1
    for i in range(n1):
        tangent[i] = sigma * tangent[i]
    return sigma


@njit(cache=True, error_model="numpy", inline="always")
def _off(eta, limit):
    """``max |eta| > limit`` as numpy's (a NaN makes the maximum NaN: not off)."""
    off = False
    for x in eta:
        if x != x:
            return False
        off = off or abs(x) > limit
    return off


@njit(cache=True, error_model="numpy", inline="always")
def advance(model, cscale, consts, pu, pt, pnu, parc, h, bend, u_out, t_out, buf):
    """One accepted step from the sample ``pu, pt`` (``pnu``: its ``nu`` measure, ``parc``:
    its arc length), :meth:`sccli.curve.trace.Stepper.advance` step for step, into
    ``u_out, t_out, buf``; ``bend`` updated in place.

    ``consts = (h_max, h_min, arc_sign, cos_max, cos_far, length, xtol, eta_tol, max_newton,
    near_b, max_angle, far_angle)``. Returns ``(reason, sigma, arc, h)``.
    """
    h_max, h_min, arc_sign, cos_max, cos_far, length, xtol, eta_tol = consts[:8]
    max_newton, near_b, max_angle, far_angle = consts[8:]
    chains, mu = model[0], model[1]
    n1 = len(pu)
    n = n1 - 1
    reason = ACCEPTED
    guess, along = np.empty(n1), np.empty(n1)
    while h >= h_min:
        for i in range(n1):
            guess[i] = pu[i] + h * pt[i] + (0.5 * h * h) * bend[i]
        x, ok, steps, _ = newton(
            chains, mu, cscale, guess, 0.5 * h, length, xtol, eta_tol, int(max_newton)
        )
        if not ok:
            reason, h = CORRECTOR, 0.5 * h
            continue
        for i in range(n1):
            along[i] = x[i] - pu[i]
        chord = math.sqrt(_dot(along, along))
        sigma = orient(model, cscale, x, pt, buf, t_out)
        if _off(buf[:n], 1e3 * eta_tol):
            reason, h = CORRECTOR, 0.5 * h
            continue
        cos = abs(_dot(t_out, pt))
        nu = buf[6 * n + 2]
        low = nu if nu < pnu else pnu
        limit = cos_max if low < near_b else cos_far
        for i in range(n1):
            along[i] = along[i] / chord
        ca, cb = abs(_dot(along, pt)), abs(_dot(along, t_out))
        bent = (cb if cb < ca else ca) < limit
        if cos < limit or bent or not 0.5 * h <= chord <= 1.5 * h:
            reason, h = SHARP, 0.5 * h
            continue
        angle = math.acos(1.0 if cos > 1.0 else cos)
        arc = parc + arc_sign * chord * (1.0 + angle**2 / 24.0)
        target = max_angle if low < near_b else far_angle
        ratio = 0.5 * target / (1e-12 if angle < 1e-12 else angle)
        grow = ratio if ratio < 2.0 else 2.0
        if steps <= 3:
            step = (0.5 if grow < 0.5 else grow) * h
        else:
            step = (grow if grow < 1.0 else 1.0) * h
        for i in range(n1):
            bend[i] = (t_out[i] - pt[i]) / chord
        u_out[:] = x
        return ACCEPTED, sigma, arc, (step if step < h_max else h_max)
    return (reason if reason != ACCEPTED else COLLAPSED), 0, parc, h


@njit(cache=True, error_model="numpy", inline="always")
def _candidate(va, vm, vb, near_tol):
    """:func:`sccli.core.locate.candidates` on three values."""
    da, db = va - vm, vb - vm
    return vm < va and vm <= vb and vm - (db if db > da else da) < near_tol


@njit(cache=True, error_model="numpy", inline="always")
def _loud(rec, r, before, n, near_tol, stops):
    """Which tests of classify can fire on the step from row ``r - 1`` to row ``r``: a sum of
    :data:`~sccli.curve.trace.SIGNS` ... :data:`~sccli.curve.trace.BOUNDS` (0: a quiet step).

    ``stops = (left, s_lo, s_hi, max_arc, first_u, periods, cscale0)``.
    """
    U, T, SIG, ARC, B = rec
    a, b = r - 1, r
    why = 0
    if SIG[a] != SIG[b] or T[a, 0] * T[b, 0] < 0 or B[a, 6 * n + 4] * B[b, 6 * n + 4] < 0:
        why |= SIGNS  # nu flips, the tangent's s component or p_det changes sign
    if before > 1 or r > 2:
        for k in range(3):  # the s, nu and p measures: a minimum at row a?
            j = 6 * n + 1 + k
            if _candidate(B[a - 1, j], B[a, j], B[b, j], near_tol):
                why |= MINIMA
    left, s_lo, s_hi, max_arc, first_u, periods, cscale0 = stops
    s_b = U[b, 0] / cscale0
    if not s_lo <= s_b <= s_hi or abs(ARC[b]) >= max_arc:
        why |= BOUNDS
    if left:  # near the start again (a superset of stops.closure's test)
        chord, gap = 0.0, 0.0
        for i in range(U.shape[1]):
            target = first_u[i]
            if math.isfinite(periods[i]):
                target += periods[i] * np.rint((U[a, i] - target) / periods[i])
            step, off = U[b, i] - U[a, i], target - U[a, i]
            chord += step * step
            gap += off * off
        if gap <= 1.21 * chord:
            why |= NEAR_START
    return why


@njit(cache=True, error_model="numpy")
def run(model, cscale, consts, rec, before, h, bend, u0, stops, near_tol, budget):
    """Quiet steps from row 1 until a loud one (:func:`_loud`), a failed step or ``budget``
    steps: ``(rows written, how, reason, h, left, why)``; the loud step's sample is the last
    row, ``why`` says which tests it can fire.

    ``rec = (U, T, SIG, ARC, B)``, ``before``: samples before the run (1 or 2).
    """
    U, T, SIG, ARC, B = rec
    n = U.shape[1] - 1
    left = stops[0]
    r = 2
    while r - 2 < budget and r < U.shape[0]:
        p = r - 1
        reason, sigma, arc, h = advance(
            model, cscale, consts, U[p], T[p], B[p, 6 * n + 2], ARC[p], h, bend, U[r], T[r], B[r]
        )
        if reason != ACCEPTED:
            return r - 2, FAILED, reason, h, left, 0
        SIG[r], ARC[r] = sigma, arc
        here = (left, stops[1], stops[2], stops[3], stops[4], stops[5], stops[6])
        why = _loud(rec, r, before, n, near_tol, here)
        if why:
            return r - 1, LOUD, ACCEPTED, h, left, why
        if not left:
            gap, chord = 0.0, 0.0
            for i in range(U.shape[1]):  # as classify: |b - u0| > 4 |b - a|
                away, step = U[r, i] - u0[i], U[r, i] - U[p, i]
                gap += away * away
                chord += step * step
            left = math.sqrt(gap) > 4 * math.sqrt(chord)
        r += 1
    return r - 2, BUDGET, ACCEPTED, h, left, 0
