"""Singular points passed by a sampled trajectory ``q(t)``, located in time and classified.

Test functions (the classifier's, paper section 3), on the samples:

* S1: a sign change of ``nu_0 = det J_theta`` while ``nu != 0``;
* S2: a local minimum of the scale-free measure ``sc.measures(...).s`` below ``near_tol``;
* S3/S4 (Type B): a local minimum of the scale-free ``nu`` measure below ``near_tol``;
* P (platform singularity, ``D_p phi`` loses rank, outside S1-S4): a sign change of
  ``p_det`` or a local minimum of the ``p`` measure below ``near_tol``; a P point that an S2
  beside it explains is folded into the S2 (:func:`sccli.core.locate.fold_platform`).

Between samples the trajectory is the cubic Hermite interpolant of ``q`` and ``qdot``
(error O(h^4), matching RK4). Location (Brent's method for roots, bounded Brent for minima),
the candidate rule for minima, classification with :func:`sccli.core.sc.classify_point` and the
duplicate rule are the shared core :mod:`sccli.core.locate` (also used by ``classify``,
:mod:`sccli.curve.events`); this module supplies the parametrisation by time.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sccli.core import locate, sc
from sccli.core.locate import BESIDE, fold_beside_s1, fold_platform
from sccli.kernels.batched import loaded_model
from sccli.kernels.locate import hermite_param

#: Location tolerances in time (s): sign changes, minima.
ROOT_XTOL = 1e-13
MIN_XTOL = 1e-10
#: Two passages of one kind closer than this (s) are one.
GAP = 1e-6


@dataclass(frozen=True)
class Passage:
    """A singular (or near-singular) point passed at time ``t``.

    Attributes
    ----------
    t : float
    q, qdot : ndarray, shape (n+1,)
        Interpolated state and velocity at ``t``.
    point : sc.PointClass
    note : str
        E.g. "close to Type B (...)" when a near-Type-B point beside this S1 was folded in.
    """

    t: float
    q: np.ndarray
    qdot: np.ndarray
    point: sc.PointClass
    note: str = ""

    # the point's classification, at the top level as on a classify Event
    kind = property(lambda self: self.point.kind, doc="``S1`` .. ``S4``.")
    label = property(lambda self: self.point.label, doc="``S1``, ``near-S2`` ...")
    relation = property(lambda self: self.point.relation, doc="``A`` or ``B``.")
    near = property(lambda self: self.point.near, doc="A near-event.")
    chains = property(lambda self: self.point.chains, doc="1-based chains involved.")
    measure = property(lambda self: self.point.measure, doc="The deciding measure.")
    s = property(lambda self: float(self.q[0]), doc="Path parameter at ``t``.")
    theta = property(lambda self: self.q[1:], doc="Actuator coordinates at ``t``.")

    def to_dict(self) -> dict:
        return {
            "t": self.t,
            **sc.point_fields(self.point, self.q),
            "sdot": float(self.qdot[0]),
            "thetadot": self.qdot[1:].tolist(),
            "note": self.note,
        }


def hermite(t, q, qdot, k: int, tau: float):
    """Cubic Hermite interpolant on ``[t_k, t_k+1]`` at ``tau``: ``(q, qdot)``."""
    h = t[k + 1] - t[k]
    x = (tau - t[k]) / h
    val = hermite_value(t, q, qdot, k, tau)
    d00, d10 = (6 * x**2 - 6 * x) / h, 3 * x**2 - 4 * x + 1
    d01, d11 = (-6 * x**2 + 6 * x) / h, 3 * x**2 - 2 * x
    der = d00 * q[k] + d10 * qdot[k] + d01 * q[k + 1] + d11 * qdot[k + 1]
    return val, der


def hermite_value(t, q, qdot, k: int, tau: float):
    """The value alone of :func:`hermite` (what the location loops evaluate)."""
    h = t[k + 1] - t[k]
    x = (tau - t[k]) / h
    h00, h10 = 2 * x**3 - 3 * x**2 + 1, x**3 - 2 * x**2 + x
    h01, h11 = -2 * x**3 + 3 * x**2, x**3 - x**2
    return h00 * q[k] + h10 * h * qdot[k] + h01 * q[k + 1] + h11 * h * qdot[k + 1]


def find_passages(
    mechanism, path, t, q, qdot, tol=sc.TOL, near_tol=sc.NEAR_TOL, lin=None, m=None
) -> list[Passage]:
    """All S1 passages, S2, Type B and P (near-)points along the samples, in time order.

    ``lin`` and ``m``: the samples' :func:`sc.linearize` and :func:`sc.measures`, when the
    caller has them (they are computed otherwise).
    """
    if len(t) < 2:
        return []
    found = raw_passages(mechanism, path, t, q, qdot, tol, near_tol, lin, m)
    return finish(found, float(t[-1] - t[0]), near_tol)


def raw_passages(
    mechanism, path, t, q, qdot, tol=sc.TOL, near_tol=sc.NEAR_TOL, lin=None, m=None, first=0
) -> list[Passage]:
    """The passages located on the samples ``t, q, qdot``, before :func:`finish`.

    Only the sign changes between samples ``k >= first`` and ``k + 1``, and the minima at
    samples ``k >= first`` (with both neighbours) are looked for; ``first`` lets a run
    processed in overlapping chunks find each one once (see :mod:`sccli.motion.track`).
    """
    if lin is None:
        lin = sc.linearize(mechanism, path, q)
    if m is None:
        m = sc.measures(lin)
    nu0 = lin.nu()[:, 0]
    model = loaded_model(mechanism, path)

    def interval(tau):
        return min(max(int(np.searchsorted(t, tau, side="right")) - 1, 0), len(t) - 2)

    def at(tau):
        return hermite(t, q, qdot, interval(tau), tau)

    def one(x):
        return sc.linearize(mechanism, path, x)

    def point(tau):
        return hermite_value(t, q, qdot, interval(tau), tau)

    def param(first, last):  # samples first .. last, the location loops compiled if loaded
        if model is not None:
            return hermite_param(model, one, t, q, qdot, first, last)
        return locate.Param(point, one, t[first], t[last])

    found = []
    for k in _from(np.flatnonzero(nu0[:-1] * nu0[1:] <= 0), first):
        test = "sign change of nu_0"
        where = param(k, k + 1)
        found.append(locate.locate_sign_change(where, "nu0", tol, near_tol, test, ROOT_XTOL))
    for k in _from(np.flatnonzero(m.p_det[:-1] * m.p_det[1:] < 0), first):  # never for NaN
        test = "sign change of p_det"
        where = param(k, k + 1)
        found.append(locate.locate_platform_root(where, tol, near_tol, test, ROOT_XTOL))
    for name in locate.MINIMA + ("p",):
        values = np.asarray(getattr(m, name), dtype=float)
        for k in _from(locate.candidates(values, near_tol), first):
            if name == "p" and locate.crosses(m.p_det[k - 1 : k + 2]):
                continue  # a crossing: located by the sign change of p_det above
            where = param(k - 1, k + 1)
            start = (float(t[k]), values[k])
            if name == "p":
                found.append(locate.locate_platform_minimum(where, start, tol, near_tol, MIN_XTOL))
            else:
                found.append(locate.locate_minimum(where, name, start, tol, near_tol, MIN_XTOL))
    return [Passage(f.tau, *at(f.tau), f.point) for f in found if f is not None]


def _from(indices: np.ndarray, first: int) -> np.ndarray:
    return indices[indices >= first]


def finish(passages: list[Passage], extent: float, near_tol: float) -> list[Passage]:
    """Located passages of a run lasting ``extent`` seconds: in time order, duplicates
    removed, near-Type-B points beside an exact S1 folded into it, P points an S2 beside
    them explains folded into the S2."""
    passages = locate.dedupe(passages, lambda e: e.t, GAP)
    window = BESIDE * extent
    passages = fold_beside_s1(passages, [e.t for e in passages], window, near_tol)
    return fold_platform(passages, [e.t for e in passages], window, near_tol)
