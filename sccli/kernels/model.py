"""Plain arrays that describe a mechanism on a translating path, for the compiled kernels.

Every built-in leg model (planar rotary arm + rod, spatial rotary arm + rod, prismatic) is
written in one three-dimensional form, chain by chain (planar legs lie in ``z = 0`` with the
actuator axis along ``z``). On a path that translates the platform (a line at constant
orientation) the attachment points move as ``P_i(s) = P_i(0) + s u``, so one row of numbers
per chain and the direction ``u`` describe ``eta``, ``j_s`` and ``D_theta phi``:

* rotary: ``r_i = P_i - B_i - l_i e_i``, ``e_i = cos theta e0_i + sin theta w_i``,
  ``eta_i = |r_i|^2 / 2 - m_i^2 / 2``, ``d_ii = -l_i u_i . (e_i x r_i)``;
* prismatic: ``r_i = P_i - B_i``, ``eta_i = (|r_i|^2 - rho_i^2) / 2``, ``d_ii = -rho_i``;

and ``j_s,i = r_i . u``. On a pose platform a row also holds the lever ``R a_i`` (constant
along the path): the row of ``D_p phi`` on the twist is ``(r_i, R a_i x r_i)``.
This module needs no compiler; :func:`model` returns None for whatever it does not cover.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sccli.core.paths import ConstantOrientation, Line, LinePosition, PosePath

#: Columns of a chain row.
OFFSET, ZERO, NORMAL, AXIS = slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12)
LEVER = slice(15, 18)
ARM, HALF_ROD2, PRISMATIC, POSE = 12, 13, 14, 18
WIDTH = 19


@dataclass(frozen=True)
class Model:
    """One mechanism on one translating path, as arrays.

    Attributes
    ----------
    chains : ndarray, shape (n, WIDTH)
        One row per chain (columns :data:`OFFSET` ... :data:`LEVER`; :data:`POSE` is 1 on a
        pose platform).
    u : ndarray, shape (3,)
        Direction of the translation per unit ``s``.
    scale : ndarray, shape (n,)
        Actuator length scales.
    tangent : ndarray, shape (dof,)
        The path's twist per unit ``s`` (constant).
    weights : ndarray, shape (dof,)
        The platform's twist weights.
    """

    chains: np.ndarray
    u: np.ndarray
    scale: np.ndarray
    tangent: np.ndarray
    weights: np.ndarray

    @property
    def n(self) -> int:
        return len(self.chains)


def _pad3(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    return np.concatenate([a, np.zeros(a.shape[:-1] + (3 - a.shape[-1],))], axis=-1)


def _rotary_planar(legs, rows):
    rows[:, ZERO] = [1.0, 0.0, 0.0]
    rows[:, NORMAL] = [0.0, 1.0, 0.0]
    rows[:, AXIS] = [0.0, 0.0, 1.0]
    rows[:, ARM] = legs.arm
    rows[:, HALF_ROD2] = 0.5 * legs.rod**2


def _rotary_spatial(legs, rows):
    rows[:, ZERO] = legs.zero
    rows[:, NORMAL] = legs.normal
    rows[:, AXIS] = legs.axis
    rows[:, ARM] = legs.arm
    rows[:, HALF_ROD2] = 0.5 * legs.rod**2


def _prismatic(legs, rows):
    rows[:, PRISMATIC] = 1.0


#: Leg models the compiled kernels cover, by ``legs.kind``.
LEG_MODELS = {
    "planar_rotary_rod": _rotary_planar,
    "spatial_rotary_rod": _rotary_spatial,
    "prismatic": _prismatic,
}


def translation(path):
    """The unit direction of a straight path at constant orientation, else None."""
    if isinstance(path, Line):
        return path.direction
    translating = isinstance(path, PosePath) and isinstance(path.position, LinePosition)
    if translating and isinstance(path.orientation, ConstantOrientation):
        return path.position.direction
    return None


def model(mechanism, path) -> Model | None:
    """The arrays of ``mechanism`` on ``path``, or None (not covered: use the numpy path)."""
    fill = LEG_MODELS.get(getattr(mechanism, "kind", ""))
    direction = translation(path)
    if fill is None or direction is None or not getattr(mechanism, "diagonal", False):
        return None
    platform = mechanism.platform
    dim = mechanism.legs.dim
    direction = np.asarray(direction, dtype=float)
    if platform.position_size != dim or np.any(direction[dim:] != 0.0):
        return None  # a planar line whose angle changes turns the platform
    pose0 = np.asarray(path.gamma(0.0), dtype=float)
    points = mechanism.points(pose0)
    rows = np.zeros((mechanism.n, WIDTH))
    rows[:, OFFSET] = _pad3(points - mechanism.legs.base)
    pose_platform = platform.orientation_size > 0
    if pose_platform:
        rows[:, LEVER] = _pad3(points - pose0[:dim])
        rows[:, POSE] = 1.0
    fill(mechanism.legs, rows)
    u = _pad3(direction[:dim])
    scale = np.asarray(mechanism.actuator_scale, dtype=float)
    tangent = np.asarray(path.tangent(0.0), dtype=float)
    return Model(rows, u, scale, tangent, np.asarray(mechanism.twist_weights, dtype=float))


def _constant(b) -> np.ndarray:
    return np.array([0.0, b.sign * b.value, 0.0, 0.0, 0.0])


def _quintic(b) -> np.ndarray:
    return np.array([1.0, b.sign * b.value, b.up, b.down, b.duration])


def packed_profile(b) -> np.ndarray | None:
    """``b(t)`` as the array :func:`sccli.kernels.compiled.profile` reads, or None."""
    from sccli.motion.profiles import Constant, Quintic

    pack = {Constant: _constant, Quintic: _quintic}.get(type(b))
    return None if pack is None else pack(b)
