"""Output-link paths ``p = gamma(s)`` (paper eq. 3, 10).

``s`` is a geometric parameter, not time. Every path gives ``gamma(s)`` (a pose,
shape ``(..., pose_size)``) and ``tangent(s)`` (the twist per unit ``s``, shape
``(..., dof)``), accepts ``s`` as a scalar or an array (a leading batch axis), and
has an ``s_range`` (``(-inf, inf)`` when unbounded) and a ``period`` in ``s`` (``inf``
unless the path is closed: ``gamma(s + period) = gamma(s)`` for a full circle or a closed
spline, with the orientation repeating too).

Pose and twist conventions are those of :mod:`sccli.mechanisms.platforms`: a pose is
the position followed by the orientation coordinates (none; ``phi``; a rotation
vector), the twist is ``(v, omega)`` with ``omega`` in the world frame. So for a
spatial pose ``tangent`` is *not* ``dgamma/ds`` in its orientation part: it is the
angular velocity per unit ``s``.

:class:`Line` moves a point (or a planar pose, whose angle adds) along a straight
line; :class:`PosePath` joins a position curve (line, circular arc, spline) and an
orientation curve (constant, turning about a fixed axis, linear in the rotation
vector, spline) on one parameter ``s`` (arc length of the position, or the chord
length of a spline's waypoints). New path types register in :data:`PATH_TYPES`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import partial

import numpy as np

from sccli.core import rotations
from sccli.core.text import vector

#: Vectors in path descriptions: ``(1, 0.5)``, 4 digits.
_fmt = partial(vector, digits=4, brackets="()")


@dataclass(frozen=True)
class Line:
    """Straight line ``gamma(s) = start + s * direction`` with ``|direction| = 1`` (eq. 10).

    With a unit direction, ``s`` is arc length. For the paper's planar line,
    ``direction = (cos gamma, sin gamma)``.

    Parameters
    ----------
    start : ndarray, shape (dim,)
        ``p_init``, the point at ``s = 0``.
    direction : ndarray, shape (dim,)
        Unit direction of motion for increasing ``s``.
    s_range : (float, float)
        Allowed interval of ``s``.
    """

    start: np.ndarray
    direction: np.ndarray
    s_range: tuple[float, float] = (-np.inf, np.inf)

    kind = "line"
    period = np.inf

    def gamma(self, s) -> np.ndarray:
        return self.start + np.multiply.outer(s, self.direction)

    def tangent(self, s) -> np.ndarray:
        return np.broadcast_to(self.direction, np.shape(s) + self.direction.shape)

    def describe(self) -> str:
        return f"line through {_fmt(self.start)} along {_fmt(self.direction)}"


def line_from_angle(start, angle: float, s_range=(-np.inf, np.inf)) -> Line:
    """The paper's planar line at inclination ``angle`` (rad) through ``start``."""
    return Line(np.asarray(start, float), np.array([np.cos(angle), np.sin(angle)]), s_range)


# -- position curves: value(s) (..., k), rate(s) (..., k) --------------------------------


@dataclass(frozen=True)
class LinePosition:
    """``p(s) = start + s * direction`` with a unit ``direction``: ``s`` is arc length."""

    start: np.ndarray
    direction: np.ndarray
    period = np.inf

    def value(self, s):
        return self.start + np.multiply.outer(s, self.direction)

    def rate(self, s):
        return np.broadcast_to(self.direction, np.shape(s) + self.direction.shape)

    def describe(self) -> str:
        return f"line from {_fmt(self.start)} along {_fmt(self.direction)}"


@dataclass(frozen=True)
class ArcPosition:
    """Circle through ``start`` about an axis through ``center``; ``s`` is arc length.

    ``p(s) = c + Rot(n, s / rho) (start - c)`` with ``rho`` the distance of ``start``
    from the axis; planar (``axis`` None) arcs turn counter-clockwise for ``s > 0``.
    """

    center: np.ndarray
    start: np.ndarray
    axis: np.ndarray | None = None

    @property
    def radius(self) -> float:
        d = self.start - self.center
        if self.axis is not None:
            d = d - (d @ self.axis) * self.axis
        return float(np.linalg.norm(d))

    @property
    def period(self) -> float:
        """One full turn: ``2 pi`` times the radius."""
        return 2 * np.pi * self.radius

    def _turn(self, s):
        a = np.asarray(s, dtype=float) / self.radius
        d = self.start - self.center
        if self.axis is None:
            c, sn = np.cos(a)[..., None], np.sin(a)[..., None]
            return np.stack(
                [c[..., 0] * d[0] - sn[..., 0] * d[1], sn[..., 0] * d[0] + c[..., 0] * d[1]], -1
            )
        return np.einsum("...ij,j->...i", rotations.matrix(np.multiply.outer(a, self.axis)), d)

    def value(self, s):
        return self.center + self._turn(s)

    def rate(self, s):
        d = self._turn(s) / self.radius
        if self.axis is None:
            return np.stack([-d[..., 1], d[..., 0]], axis=-1)
        return np.cross(self.axis, d)

    def describe(self) -> str:
        about = "" if self.axis is None else f" about axis {_fmt(self.axis)}"
        return f"arc of radius {self.radius:.4g} centred at {_fmt(self.center)}{about}"


@dataclass(frozen=True)
class SplinePosition:
    """Cubic spline through waypoints at chord-length knots ``s_k``: not-a-knot, or
    periodic when ``closed`` (the last waypoint repeats the first; ``s`` wraps around)."""

    knots: np.ndarray
    points: np.ndarray
    closed: bool = False
    _spline: object = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        from scipy.interpolate import CubicSpline

        bc = "periodic" if self.closed else "not-a-knot"
        object.__setattr__(self, "_spline", CubicSpline(self.knots, self.points, 0, bc))

    @property
    def period(self) -> float:
        return float(self.knots[-1] - self.knots[0]) if self.closed else np.inf

    def value(self, s):
        return self._spline(s)

    def rate(self, s):
        return self._spline(s, 1)

    def describe(self) -> str:
        closed = "closed " if self.closed else ""
        return f"{closed}spline through {len(self.knots)} waypoints"


# -- orientation curves: value(s) (..., k), rate(s) (..., k_twist) ---------------------


@dataclass(frozen=True)
class ConstantOrientation:
    """A fixed orientation (``phi`` or a rotation vector; empty for point platforms)."""

    start: np.ndarray

    def value(self, s):
        return np.broadcast_to(self.start, np.shape(s) + self.start.shape)

    def rate(self, s):
        return np.zeros(np.shape(s) + self.start.shape)

    def describe(self) -> str:
        return f"constant orientation {_fmt(self.start)}" if self.start.size else ""


@dataclass(frozen=True)
class AxisTurn:
    """Turning at a constant rate about one fixed world axis.

    Planar: ``phi(s) = phi0 + s * omega``. Spatial: ``R(s) = exp(s [omega]x) R0``, pose
    part ``rotvec(R(s))``, twist part ``omega`` (constant).
    """

    start: np.ndarray
    omega: np.ndarray

    def value(self, s):
        if self.start.size == 1:
            return self.start + np.multiply.outer(s, self.omega)
        R = rotations.matrix(np.multiply.outer(s, self.omega)) @ rotations.matrix(self.start)
        return rotations.rotvec(R)

    def rate(self, s):
        return np.broadcast_to(self.omega, np.shape(s) + self.omega.shape)

    def describe(self) -> str:
        if self.start.size == 1:  # planar: phi
            return f"phi turning {self.omega[0]:.4g} rad per unit s from {self.start[0]:.4g} rad"
        rate = float(np.linalg.norm(self.omega))
        axis = _fmt(self.omega / rate) if rate else "(none)"
        return f"turning {rate:.4g} rad per unit s about {axis} from rotation {_fmt(self.start)}"


@dataclass(frozen=True)
class RotvecLinear:
    """Rotation vector linear in ``s``: ``r(s) = r0 + s * rdot``; ``omega = J_l(r) rdot``."""

    start: np.ndarray
    rdot: np.ndarray

    def value(self, s):
        return self.start + np.multiply.outer(s, self.rdot)

    def rate(self, s):
        return rotations.left_jacobian(self.value(s)) @ self.rdot

    def describe(self) -> str:
        return f"rotation vector {_fmt(self.start)} + s {_fmt(self.rdot)}"


@dataclass(frozen=True)
class SplineOrientation:
    """Spline of orientations through waypoints: ``phi`` (cubic; periodic when ``closed``)
    or rotations (scipy's rotation spline, never closed)."""

    knots: np.ndarray
    values: np.ndarray
    closed: bool = False
    _spline: object = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        from scipy.interpolate import CubicSpline
        from scipy.spatial.transform import Rotation, RotationSpline

        if self.values.shape[-1] == 1:
            bc = "periodic" if self.closed else "not-a-knot"
            made = CubicSpline(self.knots, self.values, 0, bc)
        else:
            made = RotationSpline(self.knots, Rotation.from_rotvec(self.values))
        object.__setattr__(self, "_spline", made)

    def value(self, s):
        if self.values.shape[-1] == 1:
            return self._spline(s)
        out = self._spline(np.ravel(s)).as_rotvec()
        return out.reshape(np.shape(s) + (3,))

    def rate(self, s):
        if self.values.shape[-1] == 1:
            return self._spline(s, 1)
        flat = np.ravel(s)
        body = self._spline(flat, 1).reshape(-1, 3)  # scipy's angular rate: body frame
        world = np.einsum("kij,kj->ki", self._spline(flat).as_matrix(), body)
        return world.reshape(np.shape(s) + (3,))

    def describe(self) -> str:
        return "orientation spline"


@dataclass(frozen=True)
class PosePath:
    """A position curve and an orientation curve on one parameter ``s``.

    ``gamma(s) = (position(s), orientation(s))``, ``tangent(s) = (dposition/ds, omega)``.
    """

    kind: str
    position: object
    orientation: object
    s_range: tuple[float, float] = (-np.inf, np.inf)

    def gamma(self, s) -> np.ndarray:
        return np.concatenate([self.position.value(s), self.orientation.value(s)], axis=-1)

    def tangent(self, s) -> np.ndarray:
        return np.concatenate([self.position.rate(s), self.orientation.rate(s)], axis=-1)

    def describe(self) -> str:
        parts = [self.position.describe(), self.orientation.describe()]
        return ", ".join(p for p in parts if p)

    @property
    def period(self) -> float:
        """The smallest ``P > 0`` with ``gamma(s + P) = gamma(s)``, or ``inf``.

        A closed position curve repeats after its own period ``P0``; the pose repeats after
        the first multiple ``k P0`` (``k <= MAX_TURNS``) over which the orientation returns.
        """
        base = getattr(self.position, "period", np.inf)
        if not np.isfinite(base):
            return np.inf
        o = self.orientation
        if isinstance(o, ConstantOrientation) or (isinstance(o, SplineOrientation) and o.closed):
            return base
        if isinstance(o, AxisTurn):
            turns = float(np.linalg.norm(o.omega)) * base / (2 * np.pi)  # per position period
            for k in range(1, MAX_TURNS + 1):
                if abs(k * turns - round(k * turns)) <= 1e-9 * max(1.0, k * turns):
                    return k * base
        return np.inf


def pose_line(start, direction, orientation, s_range=(-np.inf, np.inf)) -> PosePath:
    """A straight line in position (unit ``direction``) with an orientation curve."""
    return PosePath("line", LinePosition(start, direction), orientation, s_range)


def arc(center, start, orientation, axis=None, s_range=(-np.inf, np.inf)) -> PosePath:
    """A circular arc through ``start`` (position) about ``center``, ``s`` = arc length."""
    return PosePath("arc", ArcPosition(center, start, axis), orientation, s_range)


def spline(knots, positions, orientations, s_range=None, closed=False) -> PosePath:
    """A smooth spline through waypoint poses at knots ``s_k`` (strictly increasing).

    ``closed``: the last waypoint repeats the first; the spline is periodic, ``s`` is
    unbounded unless ``s_range`` is given, and spatial orientations must be constant.
    """
    if not orientations.shape[-1]:
        orient = ConstantOrientation(np.zeros(0))
    elif closed and np.allclose(orientations, orientations[0], rtol=0, atol=1e-12):
        orient = ConstantOrientation(orientations[0])
    else:
        orient = SplineOrientation(knots, orientations, closed)
    ends = (-np.inf, np.inf) if closed else (float(knots[0]), float(knots[-1]))
    rng = s_range or ends
    return PosePath("spline", SplinePosition(knots, positions, closed), orient, rng)


#: Largest number of position periods over which a turning orientation must return
#: for a closed position curve to make a closed path.
MAX_TURNS = 12

#: Path types by the name used in scenario files (``line`` is :class:`Line` on point
#: platforms and :func:`pose_line` on pose platforms).
PATH_TYPES = {"line": Line, "pose_line": pose_line, "arc": arc, "spline": spline}
