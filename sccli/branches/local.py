"""The branches of the path-induced curve through a Type B point (second-order expansion).

At a point ``u*`` of ``eta(u) = 0`` where the augmented Jacobian ``J_u`` (shape ``(n, n+1)``,
scaled coordinates of :mod:`sccli.curve.trace`) has rank ``r <= n - 1``, a curve
``u(t) = u* + t v + t^2/2 x + ...`` on ``eta = 0`` needs ``J_u v = 0`` (``v = V c`` in the
right null space ``V``, dimension ``k = n + 1 - r >= 2``) and, at second order,
``J_u x + D^2 eta(v, v) = 0``, solvable only if the left null vectors ``W`` (``k - 1`` of them)
annihilate ``D^2 eta(v, v)``: the algebraic bifurcation equation

    c^T Q_j c = 0,   Q_j = V^T (sum_i W_ij D^2 eta_i) V,   j = 1 .. k-1,   |c| = 1.

Each simple real root (nonsingular Jacobian of the system on the unit sphere) is the tangent
of one smooth branch through ``u*`` (two half-branches, ``+v`` and ``-v``). No real root: the
point is an isolated solution. A root that is not simple, or a form that vanishes: the second
order does not decide (higher order), and no branch is guessed.

Second derivatives: by central differences of ``J_u`` along the null directions,
``D^2 eta(V_a, .) ~ (J_u(u* + h V_a) - J_u(u* - h V_a)) / 2h``, with Richardson extrapolation
over ``h`` and ``h/2`` (error ``O(h^4)``); the difference between the extrapolated and the
plain ``h/2`` value is reported as the error estimate of ``Q``. Every leg model and platform
gets the same treatment (no model has to supply analytic second derivatives).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sccli.core import sc
from sccli.curve.trace import Curve

#: Singular values of ``J_u`` below this fraction of the largest count as zero (rank).
RANK_TOL = 1e-6
#: Step of the central differences of ``J_u``, relative to the curve's length scale.
FD_STEP = 1e-3
#: A quadratic form whose eigenvalue ratio (small / large) is below this is degenerate.
DEGENERATE = 1e-6
#: Distance from the point, relative to the length scale, of the start of a half-branch.
OFFSET = 1e-3
#: Starts on the unit sphere for the bifurcation equation with a null space of dimension >= 3.
SPHERE_STARTS = 200

KINDS = ("crossing", "isolated", "higher_order", "not_type_b")


@dataclass(frozen=True)
class HalfBranch:
    """One way out of the point along one branch.

    Attributes
    ----------
    branch : int
        0-based index of the branch (the smooth curve through the point) it belongs to.
    sign : int
        ``+1`` or ``-1``: the half-branch leaves along ``sign * Branch.tangent``.
    tangent_u, tangent : ndarray, shape (n+1,)
        Unit tangent leaving the point, in scaled and in plain ``(s, theta)`` coordinates.
    start_u : ndarray, shape (n+1,)
        A point on ``eta = 0`` on this half-branch at distance ``OFFSET * length``.
    modes : ndarray of int, shape (n,)
        Working modes of the chains along the half-branch (at ``start_u``).
    s_direction : int
        Sign of ``s - s*`` at ``start_u`` (at an S4 point of a five-bar the tangent has no
        ``s`` part, yet every half-branch leaves towards one side: it shows here).
    b_sign : int
        Sign of ``b`` for which the flow ``qdot = b nu`` moves away from the point along it.
    ok : bool
        The start could be pulled onto the curve near the predicted tangent.
    """

    branch: int
    sign: int
    tangent_u: np.ndarray
    tangent: np.ndarray
    start_u: np.ndarray
    modes: np.ndarray
    s_direction: int
    b_sign: int
    ok: bool = True

    def to_dict(self) -> dict:
        return {
            "branch": self.branch + 1,
            "sign": self.sign,
            "tangent": [float(x) for x in self.tangent],
            "modes": [int(m) for m in self.modes],
            "s_direction": self.s_direction,
            "b_sign": self.b_sign,
        }


@dataclass(frozen=True)
class BranchPoint:
    """The branch structure at one Type B point.

    Attributes
    ----------
    q, u : ndarray, shape (n+1,)
    kind : str
        ``crossing`` (real branches meet), ``isolated`` (no real branch: the point is an
        isolated solution of ``eta = 0``), ``higher_order`` (second order undecided) or
        ``not_type_b`` (``J_u`` has full rank: no bifurcation here).
    point_class : sc.PointClass
    null_dim : int
        Dimension ``k`` of the right null space of ``J_u``.
    tangents : ndarray, shape (m, n+1)
        Unit branch tangents in plain ``(s, theta)`` (``m`` real branches).
    half : list of HalfBranch
    forms : ndarray, shape (k-1, k, k)
        The quadratic forms ``Q_j`` (scaled coordinates).
    form_error : float
        Error estimate of ``Q`` (Richardson), relative to its largest entry.
    changes : list of tuple of int
        Per branch, the 1-based chains whose working mode differs between its two halves.
    message : str
    """

    q: np.ndarray
    u: np.ndarray
    kind: str
    point_class: sc.PointClass
    null_dim: int
    tangents: np.ndarray
    half: list
    forms: np.ndarray
    form_error: float
    changes: list
    message: str

    @property
    def branches(self) -> int:
        return len(self.tangents)

    def to_dict(self) -> dict:
        return {
            "s": float(self.q[0]),
            "theta": [float(x) for x in self.q[1:]],
            "kind": self.kind,
            "class": self.point_class.kind,
            "chains": list(self.point_class.chains),
            "null_dim": self.null_dim,
            "branches": self.branches,
            "tangents": [[float(x) for x in t] for t in self.tangents],
            "mode_changes": [list(c) for c in self.changes],
            "half_branches": [h.to_dict() for h in self.half],
            "second_order": "central differences of J along the null space, Richardson",
            "form_error": self.form_error,
            "message": self.message,
        }


def branch_point(curve: Curve, u: np.ndarray, tol: float = sc.TOL) -> BranchPoint:
    """Analyse the Type B point ``u`` (scaled coordinates, on ``eta = 0``) of ``curve``.

    Parameters
    ----------
    curve : sccli.curve.trace.Curve
    u : ndarray, shape (n+1,)
    tol : float
        Classification tolerance (for the reported point class).

    Returns
    -------
    BranchPoint
    """
    u = np.asarray(u, dtype=float)
    q = curve.to_q(u)
    pc = sc.classify_point(curve.lin(u), tol)
    _, J = curve.residual(u)
    n = J.shape[0]
    left, sv, right_t = np.linalg.svd(J)
    rank = int(np.sum(sv > RANK_TOL * max(sv[0], 1e-300)))
    k = n + 1 - rank
    V, W = right_t[rank:].T, left[:, rank:]
    empty = np.zeros((0, n + 1))
    if k < 2:
        msg = "J has full rank here: a regular point of the curve, no bifurcation"
        return BranchPoint(q, u, "not_type_b", pc, k, empty, [], np.zeros((0, k, k)), 0.0, [],
                           msg)  # fmt: skip
    forms, error = quadratic_forms(curve, u, V, W)
    roots, status = bifurcation_roots(forms)
    if status != "crossing":
        msg = {
            "isolated": "no real root of the bifurcation equation: an isolated point of eta = 0",
            "higher_order": "the second-order terms do not decide the branches (degenerate "
            "quadratic form or a multiple root): higher order, not resolved",
        }[status]
        return BranchPoint(q, u, status, pc, k, empty, [], forms, error, [], msg)
    tangents_u = np.array([V @ c for c in roots])
    half = [
        _half(curve, u, t * sign, i, sign) for i, t in enumerate(tangents_u) for sign in (1, -1)
    ]
    tangents = np.array([_plain(curve, t) for t in tangents_u])
    changes = [tuple(int(c) + 1 for c in np.flatnonzero(half[2 * i].modes != half[2 * i + 1].modes))
               for i in range(len(roots))]  # fmt: skip
    msg = f"{len(roots)} real branches cross here"
    if not all(h.ok for h in half):
        msg += "; some half-branch could not be started on the curve"
    return BranchPoint(q, u, "crossing", pc, k, tangents, half, forms, error, changes, msg)


def quadratic_forms(curve: Curve, u: np.ndarray, V: np.ndarray, W: np.ndarray):
    """``Q_j = V^T (sum_i W_ij D^2 eta_i) V`` by central differences of ``J_u`` along ``V``.

    Returns ``(forms, error)``: shape ``(k-1, k, k)``, and the Richardson error estimate
    relative to the largest entry of ``forms``.
    """
    h = FD_STEP * curve.length

    def directional(step):
        cols = []
        for a in range(V.shape[1]):
            plus = curve.residual(u + step * V[:, a])[1]
            minus = curve.residual(u - step * V[:, a])[1]
            cols.append((plus - minus) / (2 * step))  # D^2 eta(V_a, .), shape (n, n+1)
        return np.einsum("ij,aik,kb->jab", W, np.array(cols), V)

    coarse, fine = directional(h), directional(0.5 * h)
    forms = (4.0 * fine - coarse) / 3.0
    forms = 0.5 * (forms + np.swapaxes(forms, -1, -2))
    scale = max(float(np.abs(forms).max()), 1e-300)
    return forms, float(np.abs(forms - fine).max()) / scale


def bifurcation_roots(forms: np.ndarray):
    """Real unit roots ``c`` (one per line, ``c ~ -c``) of ``c^T Q_j c = 0``, and a status.

    Returns ``(roots, status)`` with ``status`` ``crossing``, ``isolated`` or ``higher_order``.
    """
    scale = float(np.abs(forms).max())
    if scale == 0.0:
        return [], "higher_order"
    forms = forms / scale
    if forms.shape[-1] == 2:
        return _roots_2(forms[0])
    return _roots_sphere(forms)


def _roots_2(Q: np.ndarray):
    lam, vec = np.linalg.eigh(Q)
    if min(abs(lam[0]), abs(lam[1])) < DEGENERATE * max(abs(lam[0]), abs(lam[1])):
        return [], "higher_order"
    if lam[0] * lam[1] > 0:
        return [], "isolated"
    phi = np.arctan(np.sqrt(-lam[0] / lam[1]))
    return [vec @ np.array([np.cos(p), np.sin(p)]) for p in (phi, -phi)], "crossing"


def _roots_sphere(forms: np.ndarray):
    """Newton on ``[c^T Q_j c; |c|^2 - 1] = 0`` from evenly spread starts on the sphere."""
    k = forms.shape[-1]
    rng = np.random.default_rng(0)  # fixed seed: the same starts every run
    starts = rng.normal(size=(SPHERE_STARTS, k))
    roots, multiple = [], False
    for c in starts / np.linalg.norm(starts, axis=1)[:, None]:
        for _ in range(50):
            F = np.append(np.einsum("a,jab,b->j", c, forms, c), c @ c - 1.0)
            G = np.vstack([2 * np.einsum("jab,b->ja", forms, c), 2 * c])
            try:
                dc = np.linalg.solve(G, -F)
            except np.linalg.LinAlgError:
                break
            c = c + dc
            if np.linalg.norm(dc) < 1e-14:
                break
        F = np.append(np.einsum("a,jab,b->j", c, forms, c), c @ c - 1.0)
        if np.abs(F).max() > 1e-12:
            continue
        G = np.vstack([2 * np.einsum("jab,b->ja", forms, c), 2 * c])
        if np.linalg.svd(G, compute_uv=False)[-1] < DEGENERATE:
            multiple = True
        if not any(abs(c @ r) > 1 - 1e-8 for r in roots):
            roots.append(c / np.linalg.norm(c))
    if multiple:
        return [], "higher_order"
    return roots, "crossing" if roots else "isolated"


def _plain(curve: Curve, t_u: np.ndarray) -> np.ndarray:
    t = t_u / curve.scale
    return t / np.linalg.norm(t)


def _half(curve: Curve, u: np.ndarray, t: np.ndarray, branch: int, sign: int) -> HalfBranch:
    h = OFFSET * curve.length
    start = curve.bordered_newton(u + h * t, t)
    eta = curve.residual(start)[0]
    ok = not curve.off(eta) and float(np.linalg.norm(start - u - h * t)) <= 0.1 * h
    lin = curve.lin(start)
    q = curve.to_q(start)
    modes = np.asarray(curve.mechanism.modes(curve.path.gamma(q[0]), q[1:]), dtype=int)
    away = start - u
    s_dir = 0 if abs(away[0]) <= curve.xtol else int(np.sign(away[0]))
    b_sign = 1 if float((lin.nu() * curve.scale) @ away) >= 0 else -1
    return HalfBranch(branch, sign, t, _plain(curve, t), start, modes, s_dir, b_sign, ok)
