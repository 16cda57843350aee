"""The compiled inner loops of ``classify``'s curve tracer (:class:`sccli.curve.trace.Curve`).

:class:`CompiledCurve` serves a :class:`~sccli.curve.trace.Curve` whose mechanism and path
:func:`sccli.kernels.model.model` covers: ``residual``, the Newton correctors and ``lin`` run on
the compiled kernels; the tracer, the event tests and the location logic stay as they are.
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
        mech, path = curve.mechanism, curve.path
        self._tangent = np.asarray(path.tangent(0.0), dtype=float)
        self._dim = mech.legs.dim
        self._platform = mech.platform.orientation_size
        self._w, self._scale = mech.twist_weights, mech.actuator_scale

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
        m, c = self.model, self.curve
        q = np.asarray(u, dtype=float) / c.scale
        n = m.n
        eta, js, d, r = np.empty(n), np.empty(n), np.empty(n), np.empty((n, 3))
        self._c.point(m.chains, m.u, q[0], q[1:], eta, js, d)
        self._c.rod(m.chains, m.u, q[0], q[1:], r)
        return sc.Linearization(
            q, eta, js, d, self._d_pose(r), self._tangent, True, self._w, self._scale
        )

    def _d_pose(self, r: np.ndarray) -> np.ndarray:
        """Rows of ``D_p phi`` on the twist from the rod vectors (:mod:`platforms`)."""
        dim = self._dim
        if not self._platform:
            return r[:, :dim]
        torque = np.cross(self.model.chains[:, 15:18], r)
        return np.concatenate([r[:, :dim], torque[:, 2:] if dim == 2 else torque], axis=1)


def for_curve(curve) -> CompiledCurve | None:
    """A :class:`CompiledCurve` for ``curve``, or None when the kernels do not cover it."""
    m = model(curve.mechanism, curve.path)
    return None if m is None else CompiledCurve(curve, m)
