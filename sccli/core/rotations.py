"""Rotation vectors: the orientation coordinates of the spatial pose platform.

A rotation vector ``r`` (axis times angle, radians) stands for ``R = exp([r]x)``.
Angular velocities are in the world frame: ``[omega]x = Rdot R^T``. When ``r`` moves
with ``rdot``, ``omega = J_l(r) rdot`` with the left Jacobian ``J_l`` below.

All functions accept leading batch axes.
"""

from __future__ import annotations

import numpy as np


def hat(w: np.ndarray) -> np.ndarray:
    """Skew matrix ``[w]x``, shape ``(..., 3, 3)``, with ``[w]x v = w x v``."""
    w = np.asarray(w, dtype=float)
    z = np.zeros_like(w[..., 0])
    return np.stack(
        [
            np.stack([z, -w[..., 2], w[..., 1]], axis=-1),
            np.stack([w[..., 2], z, -w[..., 0]], axis=-1),
            np.stack([-w[..., 1], w[..., 0], z], axis=-1),
        ],
        axis=-2,
    )


def matrix(r: np.ndarray) -> np.ndarray:
    """Rotation matrices ``exp([r]x)``, shape ``(..., 3, 3)``, of rotation vectors ``(..., 3)``."""
    r = np.asarray(r, dtype=float)
    a = np.linalg.norm(r, axis=-1)
    small = a < 1e-4
    a_safe = np.where(small, 1.0, a)
    # Rodrigues: R = I + sin(a)/a [r]x + (1 - cos a)/a^2 [r]x^2 (series for small a)
    c1 = np.where(small, 1 - a**2 / 6, np.sin(a_safe) / a_safe)
    c2 = np.where(small, 0.5 - a**2 / 24, (1 - np.cos(a_safe)) / a_safe**2)
    K = hat(r)
    return np.eye(3) + c1[..., None, None] * K + c2[..., None, None] * (K @ K)


def rotvec(R: np.ndarray) -> np.ndarray:
    """Rotation vectors (angle in ``[0, pi]``) of rotation matrices ``(..., 3, 3)``."""
    from scipy.spatial.transform import Rotation  # scipy.spatial is slow to import

    R = np.asarray(R, dtype=float)
    flat = Rotation.from_matrix(R.reshape(-1, 3, 3)).as_rotvec()
    return flat.reshape(R.shape[:-2] + (3,))


def left_jacobian(r: np.ndarray) -> np.ndarray:
    """``J_l(r)`` with ``omega = J_l(r) rdot`` for ``R = exp([r]x)``, shape ``(..., 3, 3)``.

    ``J_l = I + (1 - cos a)/a^2 [r]x + (a - sin a)/a^3 [r]x^2``, ``a = |r|`` (series
    for small ``a``).
    """
    r = np.asarray(r, dtype=float)
    a = np.linalg.norm(r, axis=-1)
    small = a < 1e-4
    a_safe = np.where(small, 1.0, a)
    c1 = np.where(small, 0.5 - a**2 / 24, (1 - np.cos(a_safe)) / a_safe**2)
    c2 = np.where(small, 1 / 6 - a**2 / 120, (a_safe - np.sin(a_safe)) / a_safe**3)
    K = hat(r)
    return np.eye(3) + c1[..., None, None] * K + c2[..., None, None] * (K @ K)
