"""The compiled inner loops of ``classify``'s curve tracer (:class:`sccli.curve.trace.Curve`).

:class:`CompiledCurve` serves a :class:`~sccli.curve.trace.Curve` whose mechanism and path
:func:`sccli.kernels.model.model` covers: ``residual``, the Newton correctors and ``lin`` run on
the compiled kernels, and so do the location loops of its event tests (:meth:`param`); the
tracer and the classification of located points stay in Python.
"""

from __future__ import annotations

import numpy as np

from sccli.core import sc
from sccli.curve.trace import FAR_ANGLE, MAX_ANGLE, MAX_NEWTON, NEAR_B, Sample
from sccli.kernels.locate import model_arrays
from sccli.kernels.model import Model, model

#: Most samples one compiled run of quiet steps writes (then it is called again).
CHUNK = 256
#: The messages of :meth:`sccli.curve.trace.Stepper.advance`, by the compiled reason code.
REASONS = {
    1: "the corrector did not converge onto eta = 0",
    2: "the curve turns too sharply for the step size",
    3: "step size collapsed",
}


class CompiledCurve:
    """Compiled evaluations for one :class:`~sccli.curve.trace.Curve` (see :func:`for_curve`)."""

    def __init__(self, curve, m: Model):
        from sccli.kernels import compiled

        self._c = compiled
        self.curve, self.model = curve, m
        self._arrays = model_arrays(m)
        self._stepper, self._consts = None, ()  # the constants of the stepper last served

    def residual(self, u):
        n = self.model.n
        eta, jac = np.empty(n), np.empty((n, n + 1))
        m, c = self.model, self.curve
        self._c.residual(m.chains, m.u, c.scale, np.asarray(u, dtype=float), eta, jac)
        return eta, jac

    def newton(self, u, max_first):
        m, c = self.model, self.curve
        x, ok, k, moved = self._c.newton(
            m.chains, m.u, c.scale, np.array(u, dtype=float), float(max_first), c.length,
            c.xtol, c.eta_tol, MAX_NEWTON,
        )  # fmt: skip
        return x, bool(ok), int(k), float(moved)

    def bordered_newton(self, u, normal, iters):
        m, c = self.model, self.curve
        return self._c.bordered_newton(
            m.chains, m.u, c.scale, np.array(u, dtype=float), np.asarray(normal, dtype=float),
            c.length, c.xtol, c.eta_tol, iters,
        )  # fmt: skip

    def lin(self, u) -> sc.Linearization:
        q = np.asarray(u, dtype=float) / self.curve.scale
        return linearization(self.model, self.curve.mechanism, self.curve.path, q)

    def nu(self, u) -> np.ndarray:
        """``lin(u).nu()`` alone (the same evaluation, without the linearization's record)."""
        n, q = self.model.n, np.asarray(u, dtype=float) / self.curve.scale
        return _evaluated(self.model, q)[3 * n : 4 * n + 1]

    def quiet(self, stepper, samples: list, left: bool, ends: tuple, budget: int):
        """Quiet steps of ``stepper`` compiled (:func:`sccli.kernels.compiled.trace.run`):
        those on which no event test and no stop of ``classify`` can fire.

        ``samples``: the trace so far (its last is ``stepper.last``); ``left``: the trace has
        left the start; ``ends = (first, u0, periods, s_lo, s_hi, max_arc, near_tol)``.
        Returns ``(quiet, b, reason, left, why)``: the quiet samples, then the next sample for
        Python to process (None when a step failed, ``reason`` then says why, or when
        ``budget`` steps or a chunk were all quiet: ``reason`` empty), and which tests that
        step can fire (:data:`sccli.curve.trace.SIGNS` ...).
        """
        from sccli.kernels.compiled import trace as loops

        c, m = self.curve, self.model
        first, u0, periods, s_lo, s_hi, max_arc, near_tol = ends
        n1 = len(c.scale)
        n, size = n1 - 1, (n1 - 1) * (len(m.tangent) + 6) + 5
        rows = min(budget, CHUNK) + 2
        rec = (np.empty((rows, n1)), np.empty((rows, n1)), np.empty(rows), np.empty(rows),
               np.empty((rows, size)))  # fmt: skip
        before = min(len(samples), 2)
        _load(rec, 1, samples[-1], n)
        if before > 1:
            _load(rec, 0, samples[-2], n)
        if stepper is not self._stepper:  # a trace calls many times with one stepper
            self._stepper, self._consts = stepper, (
                stepper.h_max, stepper.h_min, float(stepper.arc_sign), stepper.cos_max,
                stepper.cos_far, c.length, c.xtol, c.eta_tol, float(MAX_NEWTON), NEAR_B,
                MAX_ANGLE, FAR_ANGLE,
            )  # fmt: skip
        stops = (left, float(s_lo), float(s_hi), float(max_arc), first.u, periods,
                 float(c.scale[0]))  # fmt: skip
        bend = np.array(stepper.bend, dtype=float)
        count, how, reason, h, left, why = loops.run(
            self._arrays, c.scale, self._consts, rec, before, stepper.h, bend, u0, stops,
            float(near_tol), int(budget),
        )  # fmt: skip
        stepper.h, stepper.bend = h, bend
        new = _samples(rec, count, n, c.scale)
        b = new.pop() if how == loops.LOUD else None
        if new or b is not None:
            stepper.last = b if b is not None else new[-1]
        reason = REASONS.get(reason, "") if how == loops.FAILED else ""
        return new, b, reason, bool(left), int(why)

    def param(self, pieces: list):
        """One or two consecutive pieces of the curve with the location loops compiled
        (:func:`sccli.kernels.locate.curve_param`)."""
        from sccli.kernels.locate import curve_param

        return curve_param(self.curve, self.model, pieces)


def linearization(m: Model, mechanism, path, q) -> sc.Linearization:
    """:func:`sccli.core.sc.linearize` of ``mechanism`` on ``path`` at ``q (..., n+1)`` by the
    compiled kernels of its model ``m``."""
    from sccli.kernels import compiled

    q = np.asarray(q, dtype=float)
    n, w, scale = m.n, m.weights, m.scale
    if q.ndim == 1:  # one point: everything the location loops ask, in one call
        dof = len(m.tangent)
        buf = _evaluated(m, q)
        eta, js, d = buf[:n], buf[n : 2 * n], buf[2 * n : 3 * n]
        nu = buf[3 * n : 4 * n + 1]
        d_pose = buf[6 * n + 5 :].reshape(n, dof)
        s, nu_m, p, p_det = buf[6 * n + 1 : 6 * n + 5].tolist()  # plain floats, as samples'
        known = sc.Measures(buf[4 * n + 1 : 5 * n + 1], None, buf[5 * n + 1 : 6 * n + 1], s,
                            nu_m, p, p_det)  # fmt: skip
        return sc.Linearization(q, eta, js, d, d_pose, m.tangent, True, w, scale, nu, known)
    flat = np.ascontiguousarray(q.reshape(-1, q.shape[-1]))
    count = len(flat)
    eta, js, d = np.empty((count, n)), np.empty((count, n)), np.empty((count, n))
    d_pose = np.empty((count, n, len(m.tangent)))
    compiled.linearize(m.chains, m.u, flat, eta, js, d, d_pose)
    lead = q.shape[:-1]
    tangent = np.broadcast_to(m.tangent, (*lead, d_pose.shape[-1]))
    return sc.Linearization(
        q, eta.reshape(*lead, n), js.reshape(*lead, n), d.reshape(*lead, n),
        d_pose.reshape(*lead, n, -1), tangent, True, w, scale,
    )  # fmt: skip


def _evaluated(m: Model, q: np.ndarray) -> np.ndarray:
    """:func:`sccli.kernels.compiled.evaluate_one`'s buffer at one point ``q (n+1,)``:
    ``eta, j_s, d, nu, theta, s_chain, (s, nu, p, p_det), D_p phi``."""
    from sccli.kernels import compiled

    buf = np.empty(m.n * (len(m.tangent) + 6) + 5)  # few arguments: numba's dispatch checks each
    compiled.evaluate_one(m.chains, m.u, q, m.tangent, m.weights, m.scale, buf)
    return buf


def for_curve(curve) -> CompiledCurve | None:
    """A :class:`CompiledCurve` for ``curve``, or None when the kernels do not cover it."""
    m = model(curve.mechanism, curve.path)
    return None if m is None else CompiledCurve(curve, m)


def _load(rec, row: int, a: Sample, n: int) -> None:
    """Sample ``a`` into record ``row`` (what the quiet tests read of it)."""
    U, T, SIG, ARC, B = rec
    U[row], T[row], SIG[row], ARC[row] = a.u, a.tangent, a.sigma, a.arc
    B[row, 6 * n + 1 : 6 * n + 5] = (a.m.s, a.m.nu, a.m.p, a.m.p_det)


def _samples(rec, count: int, n: int, scale: np.ndarray) -> list[Sample]:
    """The :class:`Sample` of record rows ``2 .. count + 1`` (their arrays views of the
    records, their numbers plain floats)."""
    U, T, SIG, ARC, B = (x[2 : 2 + count] for x in rec)
    theta, s_chain, eta = B[:, 4 * n + 1 : 5 * n + 1], B[:, 5 * n + 1 : 6 * n + 1], B[:, :n]
    rows = zip(U, U / scale, T, theta, s_chain, eta, SIG.tolist(), ARC.tolist(),
               B[:, 3 * n].tolist(), B[:, 6 * n + 1 : 6 * n + 5].tolist(), strict=True)  # fmt: skip
    out = []
    for u, q, t, th, s_ch, e, sigma, arc, nu0, (s, nu, p, p_det) in rows:
        m = sc.Measures(th, None, s_ch, s, nu, p, p_det)
        out.append(Sample(u, q, arc, t, int(sigma), nu0, m, e))
    return out
