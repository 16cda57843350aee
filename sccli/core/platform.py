"""Platform singularities: where ``D_p phi`` loses rank (kind ``P``, outside S1-S4).

With the motors locked the platform can still move, to first order, along the singular
direction of ``D_p phi``; a load with a component along it meets unbounded constraint forces.
The measure ``p`` is the smallest singular value of ``D_p phi`` on the weighted twist with unit
rows (:func:`platform_matrix`), ``p_det`` its signed determinant when square (its sign
changes where a simple P point is crossed). A P point is classified by
:func:`platform_point`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sccli.core.sc import (
    CHAIN_TOL,
    NEAR_TOL,
    PLATFORM,
    RELATION,
    TOL,
    Linearization,
    PointClass,
    measures,
)


def platform_measures(lin: Linearization, row: np.ndarray | None = None):
    """The platform measure ``p`` and ``p_det`` alone (see :class:`Measures`), shapes ``(...)``.

    ``row``: the row norms ``|D_p phi_i|`` if already computed. Both are NaN where ``D_p phi``
    has a non-finite entry; ``p_det`` is NaN unless ``n = dof``.
    """
    if lin.known_measures is not None:
        return lin.known_measures.p, lin.known_measures.p_det
    from sccli.kernels.batched import platform_measures as compiled_platform

    fast = compiled_platform(lin)
    if fast is not None:
        return fast
    dp_hat = platform_matrix(lin, row)
    shape = dp_hat.shape[:-2]
    p, p_det = np.full(shape, np.nan), np.full(shape, np.nan)
    finite = np.isfinite(dp_hat).all(axis=(-2, -1))  # NaN where the mechanism breaks down
    if finite.any():
        p[finite] = np.linalg.svd(dp_hat[finite], compute_uv=False)[..., -1]
        if dp_hat.shape[-1] == dp_hat.shape[-2]:
            p_det[finite] = np.linalg.det(dp_hat[finite])
    return p, p_det


def platform_matrix(lin: Linearization, row: np.ndarray | None = None) -> np.ndarray:
    """``D_p phi`` on the weighted twist with unit rows, shape ``(..., n, dof)``.

    Column ``j`` is divided by the twist weight ``w_j`` (so it acts on ``w * twist``, a
    length) and row ``i`` by its norm ``|D_p phi_i|``: the rows of the ``s`` measure.
    ``row``: those norms if already computed.
    """
    rows = lin.d_pose / lin.twist_weights
    if row is None:
        row = np.maximum(np.linalg.norm(rows, axis=-1), 1e-300)
    with np.errstate(invalid="ignore"):  # inf / inf: NaN, reported as such by the callers
        return rows / row[..., None]


@dataclass(frozen=True)
class PlatformDirection:
    """The singular direction of ``D_p phi`` at one point (see :func:`platform_direction`).

    Attributes
    ----------
    twist : ndarray, shape (dof,)
        The twist the platform can make with the motors locked, to first order: the right
        singular vector of the smallest singular value, as a twist (``|w * twist| = 1``),
        its largest component positive.
    chains : tuple of int
        1-based chains whose constraints are dependent there (the left singular vector's
        components above :data:`CHAIN_TOL`): their constraint forces grow without bound
        under a load with a component along ``twist``.
    along_path : float
        ``|cos|`` of the angle between the singular direction and the path tangent (both
        weighted): 1 for the paper's S2 (the direction is the tangent), 0 across the path.
    """

    twist: np.ndarray
    chains: tuple[int, ...]
    along_path: float


def platform_direction(lin: Linearization) -> PlatformDirection:
    """Singular direction of ``D_p phi`` at one point (no batch axis)."""
    u, _, vt = np.linalg.svd(platform_matrix(lin))
    v = vt[-1] if vt.shape[0] <= u.shape[0] else vt[u.shape[0] - 1]
    left = u[:, min(u.shape[0], vt.shape[0]) - 1]
    twist = v / lin.twist_weights
    twist = twist * (1.0 if twist[np.argmax(np.abs(twist))] >= 0 else -1.0)
    tangent = lin.tangent * lin.twist_weights
    along = abs(float(v @ tangent)) / max(float(np.linalg.norm(tangent)), 1e-300)
    chains = tuple(int(i) + 1 for i in np.flatnonzero(np.abs(left) > CHAIN_TOL))
    return PlatformDirection(twist, chains, min(along, 1.0))


def platform_point(lin: Linearization, tol: float = TOL, near_tol: float = NEAR_TOL):
    """The platform-singularity class (kind ``P``) of one point, or None.

    ``P`` when the ``p`` measure is below ``tol`` (near-``P`` below ``near_tol``) while the
    ``nu`` measure is at least ``tol``: ``D_p phi`` loses rank but the velocity relation
    stays Type A (where ``nu = 0`` the point is Type B, reported as S3/S4). The chains are
    those whose constraints are dependent; the direction is the singular one
    (:func:`platform_direction`). Independent of :func:`classify_point`, whose S1-S4 it
    never changes.
    """
    m = measures(lin)
    p = float(m.p)
    if p >= near_tol or float(m.nu) < tol:
        return None
    d = platform_direction(lin)
    values = {
        "theta_min": float(np.min(m.theta)), "s": float(m.s), "nu": float(m.nu), "p": p,
        "along_path": d.along_path,
    }  # fmt: skip
    direction = tuple(float(x) for x in d.twist)
    return PointClass(PLATFORM, RELATION[PLATFORM], p >= tol, p, d.chains, values, direction)
