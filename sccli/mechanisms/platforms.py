"""Platforms: how the output link's pose is stored and how it moves.

Conventions, stated once for the whole package
-----------------------------------------------
* A *pose* is a flat array, shape ``(..., pose_size)``; leading axes are a batch.
* A *twist* is the pose's velocity in the coordinates ``D_p phi`` acts on, shape
  ``(..., dof)``. For point platforms the twist is simply ``pdot``.
* Every leg constrains one world point of the platform, its *attachment point*
  ``P_i``. A leg returns ``dphi_i/dP_i``; the platform turns that point gradient
  into the row ``i`` of ``D_p phi`` acting on the twist.
* ``twist_weights`` make twists scale-free: the weighted twist ``w * twist`` has
  units of length (angular parts are multiplied by a characteristic length).

The platforms (``name``: pose; twist):

* ``point2``, ``point3`` (:class:`PointPlatform`): pose ``p`` = the origin's position;
  twist ``pdot``. Attachment points are the origin plus fixed offsets (a translating
  platform: the Delta's moving plate is ``point3`` with offsets).
* ``planar_pose`` (:class:`PlanarPosePlatform`): pose ``(x, y, phi)``, ``phi`` the
  counter-clockwise angle of the platform frame; twist ``(vx, vy, omega)`` with
  ``v`` the velocity of the platform origin and ``omega = phidot``.
* ``spatial_pose`` (:class:`SpatialPosePlatform`): pose ``(x, y, z, r_x, r_y, r_z)``,
  position of the platform origin and rotation vector ``r`` of its orientation
  (``R = exp([r]x)``, see :mod:`sccli.core.rotations`); twist ``(v, omega)`` in the world
  frame, ``v`` the velocity of the platform origin, ``[omega]x = Rdot R^T``.

With ``P_i = p + R a_i`` and ``g_i = dphi_i/dP_i`` the row of ``D_p phi`` on the twist
is ``[g_i, (R a_i) x g_i]`` (planar: the scalar cross product).

Every platform also states ``position_size`` and ``orientation_size`` (pose
coordinates after the position; 0, 1 or 3), which the path builders use.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sccli.core import rotations


@dataclass(frozen=True)
class PointPlatform:
    """A platform that is a single point in ``dim`` dimensions (five-bar, Delta).

    Pose and twist are both the point's coordinates, shape ``(..., dim)``.
    """

    dim: int

    @property
    def name(self) -> str:
        return f"point{self.dim}"

    @property
    def dof(self) -> int:
        return self.dim

    @property
    def pose_size(self) -> int:
        return self.dim

    @property
    def position_size(self) -> int:
        return self.dim

    orientation_size = 0

    @property
    def twist_weights(self) -> np.ndarray:
        return np.ones(self.dim)

    def attach(self, pose: np.ndarray, local: np.ndarray) -> np.ndarray:
        """World attachment points, shape ``(..., n, dim)``, of local offsets ``(n, dim)``."""
        return np.asarray(pose)[..., None, :] + local

    def gradient_on_twist(self, pose: np.ndarray, points: np.ndarray, grad: np.ndarray):
        """Rows of ``D_p phi``: point gradients ``(..., n, dim)`` on the twist ``(..., n, dof)``."""
        return grad


def _cross2(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


@dataclass(frozen=True)
class PlanarPosePlatform:
    """A rigid body in the plane: pose ``(x, y, phi)``, twist ``(vx, vy, omega)``.

    Parameters
    ----------
    length : float
        Characteristic length ``L`` (m) that weighs ``omega`` in scale-free measures;
        builders use the platform's largest attachment radius.
    """

    length: float = 1.0

    name = "planar_pose"
    dof = 3
    pose_size = 3
    position_size = 2
    orientation_size = 1

    @property
    def twist_weights(self) -> np.ndarray:
        return np.array([1.0, 1.0, self.length])

    def attach(self, pose: np.ndarray, local: np.ndarray) -> np.ndarray:
        """World points ``p + R(phi) a_i``, shape ``(..., n, 2)``, of local points ``(n, 2)``."""
        pose = np.asarray(pose, dtype=float)
        c, s = np.cos(pose[..., 2])[..., None], np.sin(pose[..., 2])[..., None]
        x = pose[..., None, 0] + c * local[:, 0] - s * local[:, 1]
        y = pose[..., None, 1] + s * local[:, 0] + c * local[:, 1]
        return np.stack([x, y], axis=-1)

    def gradient_on_twist(self, pose, points, grad):
        """Rows ``[g_i, (R a_i) x g_i]`` of ``D_p phi``, shape ``(..., n, 3)``."""
        arm = points - np.asarray(pose, dtype=float)[..., None, :2]
        return np.concatenate([grad, _cross2(arm, grad)[..., None]], axis=-1)


@dataclass(frozen=True)
class SpatialPosePlatform:
    """A rigid body in space: pose ``(position, rotation vector)``, twist ``(v, omega)``.

    Parameters
    ----------
    length : float
        Characteristic length ``L`` (m) that weighs ``omega`` in scale-free measures;
        builders use the platform's largest attachment radius.
    """

    length: float = 1.0

    name = "spatial_pose"
    dof = 6
    pose_size = 6
    position_size = 3
    orientation_size = 3

    @property
    def twist_weights(self) -> np.ndarray:
        return np.array([1.0, 1.0, 1.0, self.length, self.length, self.length])

    def attach(self, pose: np.ndarray, local: np.ndarray) -> np.ndarray:
        """World points ``p + R a_i``, shape ``(..., n, 3)``, of local points ``(n, 3)``."""
        pose = np.asarray(pose, dtype=float)
        R = rotations.matrix(pose[..., 3:])
        return pose[..., None, :3] + np.einsum("...jk,nk->...nj", R, local)

    def gradient_on_twist(self, pose, points, grad):
        """Rows ``[g_i, (R a_i) x g_i]`` of ``D_p phi``, shape ``(..., n, 6)``."""
        arm = points - np.asarray(pose, dtype=float)[..., None, :3]
        return np.concatenate([grad, np.cross(arm, grad)], axis=-1)
