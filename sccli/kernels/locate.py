"""Parametrisations whose location loops run compiled (:mod:`sccli.kernels.compiled.locate`).

:class:`CompiledParam` has the interface of :class:`sccli.core.locate.Param` (``point``,
``lin``, ``lo``, ``hi``, ``at``, ``root``, ``minimum``, ``touch``): the locate-and-classify
functions of :mod:`sccli.core.locate` take either, and classify the located point in Python
as before. Built for pieces of ``classify``'s traced curve (:func:`curve_param`) and for
``track``'s samples in time (:func:`hermite_param`).
"""

from __future__ import annotations

import numpy as np

from sccli.core import locate
from sccli.core.brent import MAXITER

#: Test functions by name (:meth:`sccli.core.locate.Param.value` and the measures).
TESTS = {"nu0": 0, "nu_chord": 1, "p_det": 2, "s": 3, "nu": 4, "p": 5}


class CompiledParam:
    """A parametrisation ``tau -> x`` on ``[lo, hi]`` with its location loops compiled.

    Parameters
    ----------
    par : tuple
        The parametrisation's arrays (:mod:`sccli.kernels.compiled.locate`).
    model : tuple
        ``(chains, u, tangent, weights, scale)`` of :class:`sccli.kernels.model.Model`.
    lin : callable
        ``lin(x) -> sc.Linearization`` (to classify located points).
    lo, hi : float
    """

    def __init__(self, par: tuple, model: tuple, lin, lo: float, hi: float):
        from sccli.kernels.compiled import locate as loops

        self._loops, self.par, self.model = loops, par, model
        self.lin, self.lo, self.hi = lin, float(lo), float(hi)

    def point(self, tau: float) -> np.ndarray:
        return self._loops.point(self.par, self.model, float(tau))

    def at(self, tau: float):
        return self.lin(self.point(tau))

    def root(self, test: str, xtol: float = locate.XTOL) -> float:
        """:meth:`sccli.core.locate.Param.root`, compiled."""
        tau, status = self._loops.root(
            self.par, self.model, TESTS[test], self.lo, self.hi, float(xtol)
        )
        return _checked(tau, status)

    def minimum(self, test: str, start: tuple, xtol: float = locate.XTOL) -> float:
        """:meth:`sccli.core.locate.Param.minimum`, compiled."""
        return float(self._loops.minimum(
            self.par, self.model, TESTS[test], self.lo, self.hi, float(start[0]),
            float(start[1]), float(xtol),
        ))  # fmt: skip

    def touch(self, tau: float, xtol: float = locate.XTOL) -> float:
        """:meth:`sccli.core.locate.Param.touch`, compiled."""
        out, status = self._loops.touch(
            self.par, self.model, self.lo, self.hi, float(tau), float(xtol), locate.TOUCH_STEP
        )
        return _checked(out, status)


def _checked(tau: float, status: int) -> float:
    if status:  # as sccli.core.brent.brentq
        raise RuntimeError(f"brentq: no convergence after {MAXITER} iterations (x = {tau!r})")
    return float(tau)


def model_arrays(m) -> tuple:
    """The arrays of a :class:`sccli.kernels.model.Model` the compiled loops take."""
    return (m.chains, m.u, m.tangent, m.weights, m.scale)


def curve_param(curve, m, pieces: list, cap: int | None = None) -> CompiledParam:
    """One or two consecutive pieces (:class:`sccli.curve.trace.Piece`) of ``curve``
    (``tau`` in ``[0, 1]``, or ``[-1, 1]`` across two), for its model ``m``."""
    from sccli.kernels.compiled.locate import CAP, CURVE

    count = len(pieces)
    geo = np.empty((5 * 2, len(curve.scale)))
    lengths = [p.length for p in pieces] + [0.0] * (2 - count)
    for j, p in enumerate(pieces):
        geo[5 * j : 5 * j + 5] = (p.a.u, p.b.u, p.ta, p.tb, p.normal)
    geo[5 * count :] = 0.0
    aux = np.array([*lengths, curve.length, curve.xtol, curve.eta_tol])
    cap = cap or CAP
    seen = (np.empty((2, cap)), np.empty((2, cap, geo.shape[1])), np.zeros(2, dtype=np.int64))
    par = (CURVE, count, geo, aux, *seen, np.asarray(curve.scale, dtype=float))
    lo = 0.0 if count == 1 else -1.0
    return CompiledParam(par, model_arrays(m), curve.lin, lo, 1.0)


def hermite_param(m, lin, t, q, qdot, first: int, last: int) -> CompiledParam:
    """The Hermite interpolant of the samples ``first .. last`` (``tau`` in
    ``[t[first], t[last]]``, :func:`sccli.motion.passages.hermite_value`)."""
    from sccli.kernels.compiled.locate import HERMITE

    rows = slice(first, last + 1)
    geo = np.ascontiguousarray(np.concatenate([q[rows], qdot[rows]]), dtype=float)
    times = np.ascontiguousarray(t[rows], dtype=float)
    n1 = geo.shape[1]
    seen = (np.empty((1, 1)), np.empty((1, 1, n1)), np.zeros(1, dtype=np.int64))
    par = (HERMITE, 1, geo, times, *seen, np.ones(n1))
    return CompiledParam(par, model_arrays(m), lin, float(t[first]), float(t[last]))
