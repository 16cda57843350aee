"""The compiled inner loops of ``classify``'s curve tracer (:class:`sccli.curve.trace.Curve`).

:class:`CompiledCurve` serves a :class:`~sccli.curve.trace.Curve` whose mechanism and path
:func:`sccli.kernels.model.model` covers: ``residual``, the Newton correctors and ``lin`` run on
the compiled kernels, and so do the location loops of its event tests (:meth:`param`); the
tracer and the classification of located points stay in Python.
"""

from __future__ import annotations

import numpy as np

from sccli.core import sc
from sccli.curve.trace import MAX_NEWTON
from sccli.kernels.model import Model, model


class CompiledCurve:
    """Compiled evaluations for one :class:`~sccli.curve.trace.Curve` (see :func:`for_curve`)."""

    def __init__(self, curve, m: Model):
        from sccli.kernels import compiled

        self._c = compiled
        self.curve, self.model = curve, m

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
        buf = np.empty(n * (dof + 6) + 5)  # few arguments: numba's dispatch checks each
        compiled.evaluate_one(m.chains, m.u, q, m.tangent, w, scale, buf)
        eta, js, d = buf[:n], buf[n : 2 * n], buf[2 * n : 3 * n]
        nu = buf[3 * n : 4 * n + 1]
        meas = buf[4 * n + 1 : 6 * n + 5]
        d_pose = buf[6 * n + 5 :].reshape(n, dof)
        s, nu_m, p, p_det = meas[2 * n :]
        known = sc.Measures(meas[:n], None, meas[n : 2 * n], s, nu_m, p, p_det)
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


def for_curve(curve) -> CompiledCurve | None:
    """A :class:`CompiledCurve` for ``curve``, or None when the kernels do not cover it."""
    m = model(curve.mechanism, curve.path)
    return None if m is None else CompiledCurve(curve, m)
