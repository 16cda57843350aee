"""Event detection and location along a traced curve (paper section 3).

Test functions, all evaluated on accepted samples of :mod:`sccli.curve.trace`:

* **S1** - the tangent's ``s`` component changes sign (``nu_0 = det J_theta`` crosses zero)
  while ``nu`` does not flip against the continued tangent. Located by ``brentq`` on ``nu_0``
  along the piece of curve between the two samples.
* **Type B** (S3/S4) - ``nu`` flips sign against the continued tangent (at a simple
  bifurcation ``nu`` passes through zero along the branch). Located by ``brentq`` on
  ``nu_u . chord``; also any local minimum of the ``nu`` measure below the near tolerance,
  located by bounded minimisation. S3 or S4 follows from how many theta-measures are below
  ``tol`` at the located point (:func:`sccli.core.sc.classify_point`).
* **S2** - a local minimum of the ``s`` measure (``max_i |j_s,i|`` normalised), located by
  bounded minimisation; singular below ``tol``, near-S2 between ``tol`` and ``near_tol``.
* **P** (platform singularity, outside S1-S4) - ``p_det`` (the signed determinant of the
  row-normalised ``D_p phi``) changes sign between two samples, located by ``brentq``; or a
  local minimum of the ``p`` measure, located by bounded minimisation and, where ``D_p phi``
  only touches singularity, refined to the root of the slope of ``p_det``
  (:meth:`sccli.core.locate.Param.touch`). A P point that the paper's S2 explains is folded into
  the S2 event (:func:`sccli.core.locate.fold_platform`).

Location, classification and duplicate rules are the shared core :mod:`sccli.core.locate` (also
used by ``track``, :mod:`sccli.motion.passages`); this module supplies the parametrisation:
pieces of curve (:class:`sccli.curve.trace.Piece`, curve points on hyperplanes normal to the
chord), so every evaluated point lies on ``eta = 0``. Location tolerance: :data:`XTOL` =
``1e-10`` of the piece parameter (pieces are shorter than the length scale, so at most about
``1e-10`` in ``s``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from sccli.core import locate, sc
from sccli.core.locate import BESIDE, MINIMA
from sccli.curve.trace import Curve, Piece, Sample

#: Location tolerance on the piece parameter (pieces are shorter than the length scale).
XTOL = locate.XTOL


@dataclass(frozen=True)
class Event:
    """One singularity met along the curve, located and classified.

    Attributes
    ----------
    kind : str
        ``S1``, ``S2``, ``S3``, ``S4``, or ``P`` (platform singularity: ``D_p phi`` loses
        rank while ``nu`` stays regular).
    relation : str
        Velocity relation: ``A`` (``nu != 0``) or ``B`` (``nu = 0``).
    near : bool
        The deciding measure lies between ``tol`` and ``near_tol``.
    s, arc : float
        Path parameter and (scaled) arc length from the start.
    q : ndarray, shape (n+1,)
        Augmented coordinates ``(s, theta)`` of the located point.
    chains : tuple of int
        1-based chains involved (in the null space of ``J_theta``; all chains for S2).
    measure : float
        The deciding scale-free measure at the located point.
    measures : dict
        ``theta_min``, ``s`` and ``nu`` measures at the located point.
    test : str
        Which test function found it.
    note : str
        What else is true at the place (e.g. a folded near-Type-B or P point).
    direction : tuple of float
        For ``P``: the singular direction, the twist the platform can make with the motors
        locked (:class:`sccli.core.platform.PlatformDirection`); empty otherwise.
    """

    kind: str
    relation: str
    near: bool
    s: float
    arc: float
    q: np.ndarray
    chains: tuple[int, ...]
    measure: float
    measures: dict = field(default_factory=dict)
    test: str = ""
    note: str = ""
    direction: tuple[float, ...] = ()

    @property
    def theta(self) -> np.ndarray:
        return self.q[1:]

    @cached_property
    def point(self) -> sc.PointClass:
        """The event's classification as an :class:`sccli.core.sc.PointClass` (built once:
        merging events reads it many times)."""
        return sc.PointClass(
            self.kind, self.relation, self.near, self.measure, self.chains, self.measures,
            self.direction,
        )  # fmt: skip

    @property
    def label(self) -> str:
        """``S1``, ``near-S2`` ...: :attr:`sccli.core.sc.PointClass.label`."""
        return self.point.label

    def to_dict(self) -> dict:
        return {**self._base(), **sc.platform_fields(self.point)}

    def _base(self) -> dict:
        return {
            "kind": self.kind,
            "label": self.label,
            "relation": self.relation,
            "near": self.near,
            "s": float(self.s),
            "arc": float(self.arc),
            "theta": [float(x) for x in self.theta],
            "chains": list(self.chains),
            "measure": float(self.measure),
            "measures": dict(self.measures),
            "test": self.test,
            "note": self.note,
        }


def _event(curve: Curve, found: locate.Found, arc: float) -> Event:
    q = curve.to_q(np.asarray(found.x, dtype=float))
    p = found.point
    return Event(
        p.kind, p.relation, p.near, float(q[0]), float(arc), q, p.chains, float(p.measure),
        p.values, found.test, "", p.direction,
    )  # fmt: skip


def _param(curve: Curve, pieces: list) -> locate.Param:
    """The parametrisation of one piece (``tau`` in ``[0, 1]``) or two consecutive pieces
    (``[-1, 0]`` on the first, ``[0, 1]`` on the second), with the location loops compiled
    when the curve's inner loops are (:mod:`sccli.kernels.locate`)."""
    if curve.compiled is not None:
        return curve.compiled.param(pieces)
    return python_param(curve, pieces)


def python_param(curve: Curve, pieces: list) -> locate.Param:
    """:func:`_param` with the location loops in Python (on ``curve``'s evaluations)."""
    chord = (curve.scale, pieces[0].normal)
    if len(pieces) == 1:
        return locate.Param(pieces[0].point, curve.lin, 0.0, 1.0, chord)
    left, right = pieces

    def point(tau):
        return left.point(1.0 + tau) if tau < 0 else right.point(tau)

    return locate.Param(point, curve.lin, -1.0, 1.0, chord)


def piece_events(curve: Curve, a: Sample, b: Sample, tol: float, near_tol: float) -> list:
    """Sign-change events (S1, Type B, P) on the piece of curve from ``a`` to ``b``."""
    return _sign_events(curve, a, b, tol, near_tol) + _platform_events(curve, a, b, tol, near_tol)


def _platform_events(curve: Curve, a: Sample, b: Sample, tol: float, near_tol: float) -> list:
    """A P point where ``p_det`` changes sign between ``a`` and ``b``."""
    if not a.m.p_det * b.m.p_det < 0:  # False for NaN (D_p phi not square)
        return []
    param = _param(curve, [Piece(curve, a, b)])
    test = "p_det (det of the row-normalised D_p phi) changes sign"
    found = locate.locate_platform_root(param, tol, near_tol, test, XTOL)
    return [] if found is None else [_event(curve, found, a.arc + found.tau * (b.arc - a.arc))]


def _sign_events(curve: Curve, a: Sample, b: Sample, tol: float, near_tol: float) -> list:
    refine = None
    if a.sigma != b.sigma:
        test = "nu flips against the continued tangent"
        value = "nu_chord"

        def refine(u):
            return polish_type_b(curve, u, reach=0.1 * piece.length)
    elif a.tangent[0] * b.tangent[0] < 0:
        test = "s component of the tangent changes sign"
        value = "nu0"
    else:
        return []
    piece = Piece(curve, a, b)
    param = _param(curve, [piece])
    found = locate.locate_sign_change(param, value, tol, near_tol, test, XTOL, refine)
    return [] if found is None else [_event(curve, found, piece.arc(found.tau))]


def minimum_events(curve: Curve, samples: list, tol: float, near_tol: float) -> list:
    """Events at a local minimum of the ``s`` or ``nu`` measure at ``samples[1]``.

    ``samples`` are three consecutive samples; the minimum is searched over both pieces
    (parameter ``tau`` in ``[-1, 0]`` on the first, ``[0, 1]`` on the second).
    """
    values = {n: [float(getattr(p.m, n)) for p in samples] for n in MINIMA + ("p",)}
    names = [n for n, v in values.items() if len(locate.candidates(v, near_tol))]
    if locate.crosses([p.m.p_det for p in samples]):  # the sign-change test locates it
        names = [n for n in names if n != "p"]
    if not names:
        return []
    a, mid, b = samples
    left, right = Piece(curve, a, mid), Piece(curve, mid, b)

    def where(tau):
        return (left, 1.0 + tau) if tau < 0 else (right, tau)

    param = _param(curve, [left, right])
    out = []
    for name in names:
        start = (0.0, values[name][1])
        if name == "p":
            found = locate.locate_platform_minimum(param, start, tol, near_tol, XTOL)
        else:
            found = locate.locate_minimum(
                param, name, start, tol, near_tol, XTOL, lambda u: polish_type_b(curve, u)
            )
        if found is not None:
            piece, lam = where(found.tau)
            out.append(_event(curve, found, piece.arc(lam)))
    return out


def polish_type_b(curve: Curve, u: np.ndarray, reach: float = 0.0, iters: int = 12):
    """Refine a located Type B point by Gauss-Newton on ``[eta; nu_u] = 0``.

    Near a bifurcation the piece parametrisation is ill-conditioned (two branches cross), so
    the located point may be ~1e-9 off. At a Type B point the overdetermined system
    ``eta = 0, nu = 0`` is consistent, and its Jacobian (``J_u`` stacked on a finite-difference
    Jacobian of ``nu_u``) generically has full column rank, so Gauss-Newton converges fast.
    The refined point is kept only if it stays within ``reach`` (at least ``1e-4`` of the length
    scale) and lowers the ``nu`` measure.
    """
    n1 = len(u)
    step = 1e-7 * curve.length
    x = np.array(u, dtype=float)

    def nu_u(v):
        return curve.nu(v) * curve.scale

    for _ in range(iters):
        eta, J = curve.residual(x)
        nu = nu_u(x)
        D = np.empty((n1, n1))
        for k in range(n1):
            e = np.zeros(n1)
            e[k] = step
            D[:, k] = (nu_u(x + e) - nu_u(x - e)) / (2 * step)
        A, r = np.vstack([J, D]), -np.concatenate([eta, nu])
        if not (np.isfinite(A).all() and np.isfinite(r).all()):
            break  # beyond the float range: keep the point reached
        dx = np.linalg.lstsq(A, r, rcond=None)[0]
        x += dx
        if np.linalg.norm(dx) <= curve.xtol:
            break
    before = float(sc.measures(curve.lin(u)).nu)
    after = float(sc.measures(curve.lin(x)).nu)
    close = np.linalg.norm(x - u) <= max(reach, 1e-4 * curve.length)
    on = np.linalg.norm(curve.lin(x).eta) <= 1e-12 * curve.length**2
    return x if close and on and after <= before else np.asarray(u, dtype=float)


def merge(events: list, length: float, near_tol: float = sc.NEAR_TOL) -> list:
    """Events in order of arc length, duplicates (same kind, same place) merged.

    Of two duplicates (within ``1e-6`` of the curve's length scale) the one with the smaller
    measure is kept (:func:`sccli.core.locate.dedupe`). A near-Type-B minimum right beside an exact
    S1 event on the same chains (within :data:`BESIDE` of the length scale) is the same place
    seen by a second test: it is folded into the S1 event as a note ("close to Type B"), so
    one place gives one row; so is a P point that an S2 beside it explains
    (:func:`sccli.core.locate.fold_platform`).
    """
    out = locate.dedupe(events, lambda e: e.arc, 1e-6 * length)
    out = locate.fold_beside_s1(out, [e.arc for e in out], BESIDE * length, near_tol)
    return locate.fold_platform(out, [e.arc for e in out], BESIDE * length, near_tol)
