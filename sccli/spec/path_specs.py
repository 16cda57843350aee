"""Path builders for scenario files: ``line``, ``arc`` and ``spline`` on every platform.

Poses are written as in :mod:`sccli.mechanisms.platforms`: position, then orientation
(none; ``phi``; a rotation vector in radians)::

    path: {type: line, start: [0, 0, -0.704, 0, 0, 0.128], direction: [1, 0, 0]}
    path: {type: line, start: [...], direction: [...],
           orientation: {to: [0, 0, 0.5], at: 0.2, interpolate: axis}}   # or rotvec
    path: {type: line, start: [...], direction: [...],
           orientation: {axis: [0, 0, 1], rate: 2.0}}                    # rad per unit s
    path: {type: arc, center: [0, 0, -0.7], start: [0.1, 0, -0.7, 0, 0, 0], axis: [0, 0, 1]}
    path: {type: spline, waypoints: [[...], [...], [...]]}               # >= 3 poses
    path: {type: spline, waypoints: [A, B, C, A]}           # closed: the last repeats the first

``direction`` is the position direction (normalised); on a point platform a ``line`` is
the foundation's :class:`~sccli.core.paths.Line` (``angle`` for planar lines). ``s`` is
arc length of the position along lines and arcs, and the chord length between
waypoints (``|dp|`` plus ``L`` times the turn angle) along a spline. A spline whose last
waypoint repeats the first is closed: periodic, with ``s`` unbounded (period: the total chord
length) unless ``s_range`` is given; a full-circle arc is periodic too (period ``2 pi r``).
"""

from __future__ import annotations

import numpy as np

from sccli.core import paths, rotations
from sccli.spec.fields import MAX_ANGLE, Field
from sccli.spec.registry import defaults, keys

_ORIENT = keys("orientation")


def build_line(f: Field, mechanism):
    platform = mechanism.platform
    if platform.orientation_size == 0:
        from sccli.spec.scenario import build_line as point_line  # the foundation's

        return point_line(f, mechanism)
    f.mapping(keys("path.line"))
    start = pose(f["start"], platform)
    k = platform.position_size
    if f.has("angle") == f.has("direction"):
        raise f.error("give exactly one of 'angle' (planar) or 'direction'")
    if f.has("angle"):
        if k != 2:
            raise f["angle"].error(f"an angle defines a planar line; give 'direction' ({k} values)")
        a = f["angle"].angle()
        direction = np.array([np.cos(a), np.sin(a)])
    else:
        direction = unit(f["direction"], f["direction"].vector(k), "direction")
    orientation = _orientation(f, platform, start[k:])
    return paths.pose_line(start[:k], direction, orientation, _s_range(f))


def build_arc(f: Field, mechanism):
    platform = mechanism.platform
    k = platform.position_size
    f.mapping(keys("path.arc"))
    center = f["center"].vector(k, kind="coordinate")
    start = pose(f["start"], platform)
    axis = None
    if k == 3:
        a = f.get("axis", defaults("path.arc")["axis"])
        axis = unit(a, a.vector(3), "axis")
    elif f.has("axis"):
        raise f["axis"].error("a planar arc turns about the z axis; omit 'axis'")
    path = paths.arc(center, start[:k], _orientation(f, platform, start[k:]), axis, _s_range(f))
    if path.position.radius < 1e-9:
        raise f["start"].error("the start point lies on the arc's axis: the radius is zero")
    return path


def build_spline(f: Field, mechanism):
    platform = mechanism.platform
    k = platform.position_size
    f.mapping(keys("path.spline"))
    points = f["waypoints"].items()
    if len(points) < 3:
        raise f["waypoints"].error(
            f"a spline needs at least 3 waypoints, got {len(points)}; for two use a line"
        )
    poses = np.array([pose(p, platform) for p in points])
    steps = np.linalg.norm(np.diff(poses[:, :k], axis=0), axis=1)
    if platform.orientation_size == 1:
        steps = np.hypot(steps, platform.length * np.diff(poses[:, k]))
    elif platform.orientation_size == 3:
        R = rotations.matrix(poses[:, k:])
        turn = np.linalg.norm(rotations.rotvec(R[1:] @ np.swapaxes(R[:-1], -1, -2)), axis=1)
        steps = np.hypot(steps, platform.length * turn)
    scale = max(float(np.max(np.abs(poses[:, :k]))), 1.0)
    for i, step in enumerate(steps):
        if step <= 1e-9 * scale:
            raise points[i + 1].error(f"waypoint {i + 2} repeats waypoint {i + 1}")
    knots = np.concatenate([[0.0], np.cumsum(steps)])
    for i in np.flatnonzero(np.diff(knots) <= 0):  # a step lost against a long chord
        raise points[i + 1].error(
            f"waypoint {i + 2} is too close to waypoint {i + 1} for the spline's length"
            f" ({knots[-1]:.3g}): the chord lengths cannot tell them apart"
        )
    rng = _s_range(f) if f.has("s_range") else None
    closed = bool(np.linalg.norm(poses[-1] - poses[0]) <= 1e-9 * scale)
    if closed:
        if len(points) < 4:
            raise f["waypoints"].error(
                "a closed spline (last waypoint = first) needs at least 3 distinct waypoints"
            )
        poses[-1] = poses[0]  # a periodic spline needs the end values equal exactly
        turning = not np.allclose(poses[:, k:], poses[0, k:], rtol=0, atol=1e-12)
        if platform.orientation_size == 3 and turning:
            raise points[-1].error(
                "a closed spline of spatial poses must keep a constant orientation (a periodic"
                " rotation spline is not supported); use equal orientations or end elsewhere"
            )
    return paths.spline(knots, poses[:, :k], poses[:, k:], rng, closed)


def _orientation(f: Field, platform, start: np.ndarray):
    """The orientation curve of a ``line`` or ``arc`` (default: constant)."""
    if not f.has("orientation"):
        return paths.ConstantOrientation(start)
    o = f["orientation"].mapping(_ORIENT)
    if platform.orientation_size == 0:
        raise o.error(f"platform {platform.name} has no orientation")
    if o.has("to") == o.has("rate"):
        raise o.error("give exactly one of 'to' (with 'at') or 'rate' (with 'axis')")
    planar = platform.orientation_size == 1
    if o.has("rate"):
        rate = o["rate"].angle()  # rad per unit s
        if planar:
            if o.has("axis"):
                raise o["axis"].error("a planar pose turns about the z axis; omit 'axis'")
            return paths.AxisTurn(start, np.array([rate]))
        axis = unit(o["axis"], o["axis"].vector(3), "axis")
        return paths.AxisTurn(start, rate * axis)
    at = o.get("at", defaults("orientation")["at"]).positive()
    if planar:
        t = o["to"]
        to = t.vector(1, kind="angle") if isinstance(t.value, list) else np.array([t.angle()])
        return paths.AxisTurn(start, _rate(o, (to - start) / at))
    to = o["to"].vector(3, kind="angle")
    how = o.get("interpolate", defaults("orientation")["interpolate"]).choice(("axis", "rotvec"))
    if how == "rotvec":
        return paths.RotvecLinear(start, _rate(o, (to - start) / at))
    turn = rotations.rotvec(rotations.matrix(to) @ rotations.matrix(start).T)
    return paths.AxisTurn(start, _rate(o, turn / at))


def _rate(o: Field, rate: np.ndarray) -> np.ndarray:
    """An orientation rate (rad per unit s) from ``to`` and ``at``, bounded like an angle."""
    if not np.max(np.abs(rate)) <= MAX_ANGLE:
        raise o["at"].error(
            f"turning to 'to' by s = 'at' needs {np.max(np.abs(rate)):.3g} rad per unit s;"
            f" at most {MAX_ANGLE:g}"
        )
    return rate


def pose(f: Field, platform) -> np.ndarray:
    """A pose: position coordinates (m), then orientation angles (rad), each bounded."""
    values = f.vector(platform.pose_size)  # the length and the numbers
    k = platform.position_size
    for i in range(platform.pose_size):
        f[i].coordinate() if i < k else f[i].angle()
    return values


def unit(f: Field, v: np.ndarray, what: str) -> np.ndarray:
    """``v / |v|``; refuses the zero vector (scaled first: ``|v|`` may overflow)."""
    big = float(np.max(np.abs(v))) if v.size else 0.0
    if not big > 0:
        raise f.error(f"{what} must not be the zero vector")
    v = v / big
    norm = np.linalg.norm(v)
    if big * norm < 1e-12:
        raise f.error(f"{what} must not be the zero vector")
    return v / norm


def _s_range(f: Field):
    from sccli.spec.scenario import s_range

    return s_range(f)
