"""The singularity-consistent core: augmented Jacobian, null space function, measures.

Notation follows the paper: augmented coordinates ``q = (s, theta_1..theta_n)``
(eq. 5), ``eta(q) = phi(gamma(s), theta)`` (eq. 6), augmented Jacobian
``J = D_q eta = [ j_s | J_theta ]`` of shape ``(n, n+1)`` with
``j_s = D_p phi . gamma'(s)`` and ``J_theta = D_theta phi`` (eq. 4, 7).

Null space function (eq. 8-9), general form: ``nu_k = (-1)^k det(J without column k)``,
``k = 0..n``. Then ``nu_0 = det J_theta``, ``J nu = 0``, ``det [nu^T; J] = |nu|^2``
(equivalently ``det [J; nu^T] = (-1)^n |nu|^2``), and ``nu = 0`` exactly where
``rank J < n``. For diagonal ``J_theta`` this is eq. 9, computed in O(n) without
division.

Scale-free measures (all in ``[0, 1]``, zero at the singularity):

* ``theta`` - per chain for diagonal ``J_theta``: ``|d_ii| / (|D_p phi_i| c_i)``, with
  ``c_i`` the actuator's length scale; for a five-bar this is ``|sin psi_i|`` of the
  elbow angle. For a full ``J_theta``: the singular values of the same row/column
  scaled matrix. Rank deficiency of ``J_theta`` is counted against a tolerance.
* ``s`` - ``max_i |j_s,i| / (|D_p phi_i| |gamma'|)``: the largest cosine between the path
  tangent and a chain's constraint normal (zero for all chains at S2).
* ``nu`` - the smallest singular value of the augmented Jacobian after the same scaling,
  each row divided by ``sqrt(1 + |row of J_theta|^2)`` (an upper bound of its norm): in
  ``[0, 1]``, and zero exactly where ``rank J < n``, i.e. where ``nu = 0`` (Type B,
  including S3, where a whole row vanishes). It is the distance to the nearest
  rank-deficient matrix (Eckart-Young), so unlike ``|nu|`` itself (the volume spanned by
  the rows, a product of ``n`` singular values) it does not shrink with ``n``: at a HEXA
  S1 point ``|nu|`` of the scaled matrix is about 1e-3 although ``nu`` is far from zero.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

#: Default tolerance on the scale-free measures: below it a point is singular.
TOL = 1e-6
#: Default "near" tolerance: between ``TOL`` and this, a point is reported as near-singular.
NEAR_TOL = 0.1
#: A chain takes part in a null vector of ``J_theta`` when its unit-vector component exceeds this.
CHAIN_TOL = 1e-3

KINDS = ("regular", "S1", "S2", "S3", "S4")
#: The platform (direct-kinematic, Type II) singularity: ``D_p phi`` loses rank while ``nu``
#: stays regular. A kind of its own, outside the paper's S1-S4 (:func:`platform_point`).
PLATFORM = "P"
#: Exceptions that mean the numbers broke down (math domain, overflow, non-finite input to a
#: decomposition): computations catch these and report a failed result instead of crashing.
NUMERIC_ERRORS = (ZeroDivisionError, OverflowError, ValueError, np.linalg.LinAlgError)
RELATION = {"regular": None, "S1": "A", "S2": "A", "S3": "B", "S4": "B", PLATFORM: "A"}


@dataclass(slots=True)
class Linearization:
    """Everything first-order about the mechanism at augmented points ``q``.

    A read-only record (not frozen: a frozen dataclass's ``__init__`` costs four times as much).

    Attributes
    ----------
    q : ndarray, shape (..., n+1)
    eta : ndarray, shape (..., n)
    j_s : ndarray, shape (..., n)
        ``D_s eta = D_p phi . gamma'(s)``.
    d_theta : ndarray, shape (..., n) if ``diagonal`` else (..., n, n)
    d_pose : ndarray, shape (..., n, dof)
    tangent : ndarray, shape (..., dof)
        ``gamma'(s)``, the twist per unit ``s``.
    known_nu : ndarray or None
        ``nu`` when it was computed with the rest (the compiled kernels evaluate one point
        in one call: :func:`sccli.kernels.trace.linearization`); :meth:`nu` returns it.
    known_measures : Measures or None
        The same for :func:`measures` (and the platform measures).
    """

    q: np.ndarray
    eta: np.ndarray
    j_s: np.ndarray
    d_theta: np.ndarray
    d_pose: np.ndarray
    tangent: np.ndarray
    diagonal: bool
    twist_weights: np.ndarray
    actuator_scale: np.ndarray
    known_nu: np.ndarray | None = field(default=None, repr=False, compare=False)
    known_measures: Measures | None = field(default=None, repr=False, compare=False)

    @property
    def n(self) -> int:
        return self.eta.shape[-1]

    def j_theta(self) -> np.ndarray:
        """``J_theta`` as a full matrix, shape ``(..., n, n)``."""
        if not self.diagonal:
            return self.d_theta
        return self.d_theta[..., :, None] * np.eye(self.n)

    def jacobian(self) -> np.ndarray:
        """Augmented Jacobian ``J = [j_s | J_theta]``, shape ``(..., n, n+1)``."""
        return np.concatenate([self.j_s[..., None], self.j_theta()], axis=-1)

    def nu(self) -> np.ndarray:
        """Null space function, shape ``(..., n+1)``; the O(n) form when diagonal (one point
        compiled when numba is loaded: :func:`sccli.kernels.batched.null_space`)."""
        if self.known_nu is not None:
            return self.known_nu
        if self.diagonal:
            from sccli.kernels.batched import null_space as compiled_null_space

            fast = compiled_null_space(self)
            return fast if fast is not None else null_space_diagonal(self.j_s, self.d_theta)
        return null_space(self.jacobian())


def linearize(mechanism, path, q) -> Linearization:
    """Evaluate ``eta`` and its derivatives at ``q = (s, theta)``, shape ``(..., n+1)``.

    When numba is already loaded and the compiled kernels cover the mechanism and path, they
    evaluate it (:func:`sccli.kernels.batched.linearize`, the same numbers to about 1e-15).
    """
    from sccli.kernels.batched import linearize as compiled_linearize

    fast = compiled_linearize(mechanism, path, q)
    if fast is not None:
        return fast
    q = np.asarray(q, dtype=float)
    s, theta = q[..., 0], q[..., 1:]
    pose, tangent = path.gamma(s), path.tangent(s)
    eta, d_pose, d_theta = mechanism.linearize(pose, theta)
    j_s = np.einsum("...ij,...j->...i", d_pose, tangent)
    return Linearization(
        q,
        eta,
        j_s,
        d_theta,
        d_pose,
        tangent,
        mechanism.diagonal,
        mechanism.twist_weights,
        mechanism.actuator_scale,
    )


def s_direction(lin: Linearization, b: float) -> int:
    """Sign of ``sdot`` under ``qdot = b nu`` (eq. 8): ``+1`` when ``s`` increases.

    ``sdot = b nu_0``; at an S1 point (``nu_0 = 0``) the answer is ``+1``.
    """
    value = b * float(lin.nu()[..., 0])
    return -1 if value < 0 else 1


def null_space(J: np.ndarray) -> np.ndarray:
    """Null space function of any ``(..., n, n+1)`` matrix by signed cofactors (eq. 8).

    ``nu_k = (-1)^k det(J with column k removed)``.

    Examples
    --------
    >>> null_space(np.array([[1.0, 2.0]]))
    array([ 2., -1.])
    """
    J = np.asarray(J, dtype=float)
    n = J.shape[-2]
    keep = np.array([[j for j in range(n + 1) if j != k] for k in range(n + 1)])
    minors = np.swapaxes(J[..., :, keep], -3, -2)  # (..., n+1, n, n)
    signs = np.where(np.arange(n + 1) % 2 == 0, 1.0, -1.0)
    with np.errstate(divide="ignore", invalid="ignore"):  # LAPACK warns on exact zeros
        return signs * np.linalg.det(minors)


def null_space_diagonal(j_s: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Null space function for ``J = [j_s | diag(d)]`` (eq. 9), O(n), no division.

    ``nu_0 = prod_i d_i`` and ``nu_i = -j_s,i prod_{j != i} d_j``.
    """
    j_s = np.asarray(j_s, dtype=float)
    d = np.asarray(d, dtype=float)
    ones = np.ones_like(d[..., :1])
    before = np.cumprod(np.concatenate([ones, d[..., :-1]], axis=-1), axis=-1)
    after = np.cumprod(np.concatenate([ones, d[..., :0:-1]], axis=-1), axis=-1)[..., ::-1]
    others = before * after
    return np.concatenate([(others[..., :1] * d[..., :1]), -j_s * others], axis=-1)


@dataclass(slots=True)
class Measures:
    """Scale-free singularity measures at one or many points (read-only; see the module doc).

    Attributes
    ----------
    theta : ndarray, shape (..., n)
        Per chain ``|d_ii|`` normalised (diagonal ``J_theta``) or the singular values
        of the normalised ``J_theta`` in ascending order (full ``J_theta``).
    theta_null : ndarray, shape (..., n, n) or None
        For a full ``J_theta``: right singular vectors, column ``k`` belongs to ``theta[k]``.
    s_chain : ndarray, shape (..., n)
        Per chain ``|j_s,i|`` normalised.
    s : ndarray, shape (...)
        ``max_i s_chain``.
    nu : ndarray, shape (...)
        Smallest singular value of the scaled augmented Jacobian (zero where ``nu = 0``).
    p : ndarray, shape (...)
        Smallest singular value of the row-normalised, twist-weighted ``D_p phi`` (zero
        where ``D_p phi`` loses rank: a platform singularity).
    p_det : ndarray, shape (...)
        Signed determinant of that matrix (NaN unless ``n = dof``).
    """

    theta: np.ndarray
    theta_null: np.ndarray | None
    s_chain: np.ndarray
    s: np.ndarray
    nu: np.ndarray
    p: np.ndarray | None = None
    p_det: np.ndarray | None = None


def measures(lin: Linearization) -> Measures:
    """Compute the scale-free measures of a :class:`Linearization`.

    A large diagonal batch goes to the compiled kernel when numba is already loaded
    (:func:`sccli.kernels.batched.measures`, the same numbers to about 1e-15).
    """
    if lin.known_measures is not None:
        return lin.known_measures
    from sccli.kernels.batched import measures as compiled_measures

    fast = compiled_measures(lin)
    if fast is not None:
        return fast
    w = lin.twist_weights
    row = np.maximum(np.linalg.norm(lin.d_pose / w, axis=-1), 1e-300)  # |D_p phi_i|
    speed = np.maximum(np.linalg.norm(lin.tangent * w, axis=-1), 1e-300)  # |gamma'|
    js_hat = lin.j_s / (row * speed[..., None])
    if lin.diagonal:
        jt_hat = lin.d_theta / (row * lin.actuator_scale)
        theta, null = np.abs(jt_hat), None
        aug = np.concatenate([js_hat[..., None], jt_hat[..., :, None] * np.eye(lin.n)], axis=-1)
    else:
        jt_hat = lin.d_theta / row[..., :, None] / lin.actuator_scale
        sv, vt = _svd(jt_hat)
        theta, null = sv[..., ::-1], np.swapaxes(vt, -1, -2)[..., ::-1]
        aug = np.concatenate([js_hat[..., None], jt_hat], axis=-1)
    # Rows divided by sqrt(1 + |jt_hat row|^2) >= their norm (|js_hat| <= 1): sigma <= 1, and a
    # row that vanishes (S3: j_s,i = 0 and d_ii = 0) keeps vanishing, so sigma_min -> 0 there.
    jt_rows = np.abs(jt_hat) if lin.diagonal else np.linalg.norm(jt_hat, axis=-1)
    aug = aug / np.sqrt(1.0 + jt_rows**2)[..., None]
    sigma_min = _singular_values(aug)[..., -1]
    s_chain = np.abs(js_hat)
    from sccli.core.platform import platform_measures

    p, p_det = platform_measures(lin, row)
    return Measures(theta, null, s_chain, s_chain.max(axis=-1), sigma_min, p, p_det)


def _singular_values(a: np.ndarray) -> np.ndarray:
    """Singular values (descending) alone of a stack of matrices (no ``U``, ``V^T``); NaN for
    a matrix with a non-finite entry."""
    finite = np.isfinite(a).all(axis=(-2, -1))
    if finite.all():
        return np.linalg.svd(a, compute_uv=False)
    sv = np.full(a.shape[:-2] + (min(a.shape[-2:]),), np.nan)
    if finite.any():
        sv[finite] = np.linalg.svd(a[finite], compute_uv=False)
    return sv


def _svd(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Singular values (descending) and ``V^T`` of a stack of matrices; NaN for a matrix
    with a non-finite entry (the mechanism evaluated beyond the float range)."""
    finite = np.isfinite(a).all(axis=(-2, -1))
    if finite.all():
        return np.linalg.svd(a)[1:]
    sv = np.full(a.shape[:-2] + (min(a.shape[-2:]),), np.nan)
    vt = np.full(a.shape[:-2] + (a.shape[-1], a.shape[-1]), np.nan)
    if finite.any():
        sv[finite], vt[finite] = np.linalg.svd(a[finite])[1:]
    return sv, vt


@dataclass(slots=True)
class PointClass:
    """Classification of one point of the path-induced curve (paper section 3); a read-only
    record (not frozen, as :class:`Linearization`).

    Attributes
    ----------
    kind : str
        ``regular``, ``S1``, ``S2``, ``S3`` or ``S4``.
    relation : str or None
        Velocity relation ``A`` (``nu != 0``) or ``B`` (``nu = 0``); None when regular.
    near : bool
        The deciding measure lies between ``tol`` and ``near_tol``.
    measure : float
        The deciding measure (for a regular point, the smallest measure).
    chains : tuple of int
        1-based chains involved: those in the null space of ``J_theta`` (S1, S3, S4),
        all chains for S2.
    values : dict
        The measures ``theta_min``, ``s``, ``nu`` (and, for a platform singularity, ``p``
        and ``along_path``).
    direction : tuple of float
        For a platform singularity (kind ``P``): the singular direction as a twist
        (:class:`sccli.core.platform.PlatformDirection`); empty otherwise.
    """

    kind: str
    relation: str | None
    near: bool
    measure: float
    chains: tuple[int, ...]
    values: dict = field(default_factory=dict)
    direction: tuple[float, ...] = ()

    @property
    def label(self) -> str:
        return f"near-{self.kind}" if self.near else self.kind


def classify_point(lin: Linearization, tol: float = TOL, near_tol: float = NEAR_TOL) -> PointClass:
    """Classify one point (no batch axis) as regular, S1..S4, possibly near.

    The rank of ``J_theta`` is the number of theta-measures at or above ``tol``; the
    point is Type B when the ``nu`` measure is below ``tol``. The same rules with
    ``near_tol`` give the near-kinds for points that are not singular at ``tol``.
    """
    m = measures(lin)
    theta = np.asarray(m.theta, dtype=float).tolist()  # one point: plain floats are cheaper
    least = math.nan if any(x != x for x in theta) else min(theta)  # NaN wins, as np.min
    values = {"theta_min": least, "s": float(m.s), "nu": float(m.nu)}
    for threshold, near in ((tol, False), (near_tol, True)):
        kind, measure = _kind_at(theta, values["s"], values["nu"], threshold)
        if kind != "regular":
            chains = _chains(m, threshold) if kind != "S2" else tuple(range(1, lin.n + 1))
            return PointClass(kind, RELATION[kind], near, measure, chains, values)
    return PointClass("regular", None, False, min(values.values()), (), values)


def point_fields(point: PointClass, q) -> dict:
    """A classified point ``q = (s, theta)`` as output fields: kind, label, relation, near,
    s, theta, chains, measure (and a platform singularity's :func:`platform_fields`)."""
    return {
        "kind": point.kind,
        "label": point.label,
        "relation": point.relation,
        "near": point.near,
        "s": float(q[0]),
        "theta": [float(x) for x in q[1:]],
        "chains": list(point.chains),
        "measure": point.measure,
        **platform_fields(point),
    }


def platform_fields(point: PointClass) -> dict:
    """The output fields only a platform singularity has: ``direction`` and ``along_path``."""
    if point.kind != PLATFORM:
        return {}
    return {"direction": list(point.direction), "along_path": point.values.get("along_path")}


def near_type_b(lin: Linearization, tol: float = TOL, near_tol: float = NEAR_TOL):
    """The near-Type-B class of a point whose ``nu`` measure lies in ``[tol, near_tol)``.

    Used where :func:`classify_point` answers with an exact S1 but the point is also close
    to a bifurcation (a path passing just beside an S4 point, or an S1 with a small
    ``j_s,i``): near-S4 when two or more theta-measures are below ``near_tol``, else
    near-S3. Returns None when the ``nu`` measure is outside that range.
    """
    m = measures(lin)
    if not tol <= float(m.nu) < near_tol:
        return None
    kind = "S4" if int(np.sum(m.theta < near_tol)) >= 2 else "S3"
    values = {"theta_min": float(np.min(m.theta)), "s": float(m.s), "nu": float(m.nu)}
    return PointClass(kind, RELATION[kind], True, float(m.nu), _chains(m, near_tol), values)


def _kind_at(theta: list, s: float, nu: float, threshold: float) -> tuple[str, float]:
    """Kind and deciding measure at ``threshold`` (floats; NaN is never below it)."""
    small = sorted(x for x in theta if x < threshold)
    if len(small) >= 2:
        return "S4", small[1]
    if len(small) == 1:
        if nu < threshold:
            return "S3", nu
        return "S1", small[0]
    if s < threshold:
        return "S2", s
    return "regular", math.nan


def _chains(m: Measures, threshold: float) -> tuple[int, ...]:
    """1-based chains that move in the (near) null space of ``J_theta``."""
    if m.theta_null is None:
        return tuple(i + 1 for i, x in enumerate(np.asarray(m.theta).tolist()) if x < threshold)
    vectors = m.theta_null[:, m.theta < threshold]
    return tuple(int(i) + 1 for i in np.flatnonzero(np.abs(vectors).max(axis=1) > CHAIN_TOL))
