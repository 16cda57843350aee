"""Singularity maps of planar mechanisms: reachable regions and singularity loci on a grid.

For every working-mode combination (one elbow sign per chain) the output point is
placed on each node of an ``(ny, nx)`` grid of the workspace plane, the inverse
kinematics is solved chain by chain, and three fields are evaluated:

* ``gap`` - per chain, how far the node lies outside the chain's reachable set
  (``<= 0`` where it can reach; for rotary arm + rod legs the annulus
  ``|l - m| <= |P - B| <= l + m``);
* ``jtheta`` - a signed field whose zero contour is the locus ``det J_theta = 0``
  (paper eq. 14, S1/S3/S4 candidates): inside the reachable region it is the squared
  smallest theta-measure of :func:`sccli.core.sc.measures` (squared so that it grows
  linearly with the distance from the locus, which makes linear contour interpolation
  accurate), outside it is minus the largest reach gap. For rotary legs
  ``det J_theta = 0`` exactly on the reachable region's boundary (a chain extended or
  folded), so this zero contour is also that boundary;
* ``dp`` - the signed determinant of the row-normalised ``D_p phi`` (NaN where some
  chain cannot reach). Its zero contour is the locus ``det D_p phi = 0`` (rods
  aligned for the five-bar): where a path tangent normal to the aligned rods gives S2.

Pure math: no I/O, no plotting.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from sccli.core import sc


def _rotary_gap(legs, points):
    d = points - legs.base
    rho = np.hypot(d[..., 0], d[..., 1])
    return np.maximum(rho - (legs.arm + legs.rod), np.abs(legs.arm - legs.rod) - rho)


def _rotary_project(legs, points):
    """Points moved radially onto the annulus (unchanged when reachable)."""
    d = points - legs.base
    rho = np.hypot(d[..., 0], d[..., 1])
    lo, hi = np.abs(legs.arm - legs.rod), legs.arm + legs.rod
    target = np.clip(rho, lo * (1 + 1e-12), hi * (1 - 1e-12))  # strictly inside
    unit = np.where(rho[..., None] > 0, d / np.maximum(rho, 1e-300)[..., None], [1.0, 0.0])
    return legs.base + unit * target[..., None]


def _rotary_reach(legs):
    return legs.arm + legs.rod


#: Reach functions by leg kind: ``(gap(legs, P), project(legs, P), max_reach(legs))``.
REACH = {"planar_rotary_rod": (_rotary_gap, _rotary_project, _rotary_reach)}
#: What :func:`workspace_map` supports, in words (for messages).
SUPPORTED = "planar rotary-arm legs (planar_rotary_rod on point2/planar_pose)"


def supports(mechanism) -> bool:
    """Whether :func:`workspace_map` can map this mechanism (a planar leg kind)."""
    return mechanism.kind in REACH and getattr(mechanism.legs, "dim", 0) == 2


@dataclass(frozen=True)
class WorkspaceMap:
    """Fields on a grid of the workspace plane, per working-mode combination.

    Attributes
    ----------
    x : ndarray, shape (nx,)
    y : ndarray, shape (ny,)
    modes : ndarray of int, shape (c, n)
        The ``c = 2**n`` working-mode combinations (``+1``/``-1`` per chain).
    gap : ndarray, shape (ny, nx, n)
        Reach gap of each chain (``<= 0`` reachable); independent of the modes.
    theta : ndarray, shape (c, ny, nx, n)
        Actuator angles from the inverse kinematics (NaN where the chain cannot reach).
    theta_measure : ndarray, shape (c, ny, nx, n)
        Scale-free theta-measures of :func:`sccli.core.sc.measures` (NaN where unreachable).
    jtheta : ndarray, shape (c, ny, nx)
        Signed field, zero on ``det J_theta = 0`` (module docstring).
    dp : ndarray, shape (c, ny, nx)
        Signed det of the row-normalised ``D_p phi``; NaN outside the reachable region.
    fixed : ndarray, shape (pose_size - 2,)
        The pose coordinates held fixed (e.g. a planar platform's orientation).
    length : float
        The mechanism's length scale (mean reach of a chain).
    """

    x: np.ndarray
    y: np.ndarray
    modes: np.ndarray
    gap: np.ndarray
    theta: np.ndarray
    theta_measure: np.ndarray
    jtheta: np.ndarray
    dp: np.ndarray
    fixed: np.ndarray

    @property
    def reachable(self) -> np.ndarray:
        """Nodes every chain can reach, shape ``(ny, nx)``."""
        return np.all(self.gap <= 0, axis=-1)

    length: float = 1.0

    def touch_tol(self, k: float = 50.0) -> float:
        """Threshold for :func:`touching_zeros`: ``k (h / length)^2``, with ``h`` the grid
        step and ``length`` the mechanism's reach (so it is scale-free)."""
        return k * (float(self.x[1] - self.x[0]) / self.length) ** 2

    @property
    def cell(self) -> float:
        """Diagonal of one grid cell: the map's resolution in length units."""
        return float(np.hypot(self.x[1] - self.x[0], self.y[1] - self.y[0]))


def default_bounds(mechanism, margin: float = 0.05):
    """``(xmin, xmax, ymin, ymax)`` enclosing every chain's reachable set, plus a margin."""
    gap, _, reach = REACH[mechanism.kind]
    legs = mechanism.legs
    offset = np.linalg.norm(mechanism.attach, axis=-1)
    r = reach(legs) + offset
    lo = np.min(legs.base - r[:, None], axis=0)
    hi = np.max(legs.base + r[:, None], axis=0)
    pad = margin * float(np.max(hi - lo))
    return (lo[0] - pad, hi[0] + pad, lo[1] - pad, hi[1] + pad)


def workspace_map(mechanism, bounds=None, resolution: int = 200, fixed=()) -> WorkspaceMap:
    """Evaluate the reachable regions and singularity fields on a grid.

    Parameters
    ----------
    mechanism : Mechanism
        A planar mechanism (see :func:`supports`).
    bounds : (xmin, xmax, ymin, ymax), optional
        Default :func:`default_bounds`.
    resolution : int
        Grid nodes along the longer side (the shorter side keeps square cells).
    fixed : sequence of float
        Values of the pose coordinates after ``x, y`` (e.g. the orientation); zeros
        by default.

    Returns
    -------
    WorkspaceMap
    """
    if not supports(mechanism):
        raise ValueError(f"mechanism {mechanism.name!r} ({mechanism.kind}) is not planar")
    xmin, xmax, ymin, ymax = bounds or default_bounds(mechanism)
    step = max(xmax - xmin, ymax - ymin) / max(int(resolution) - 1, 1)
    x = np.linspace(xmin, xmax, max(int(round((xmax - xmin) / step)) + 1, 2))
    y = np.linspace(ymin, ymax, max(int(round((ymax - ymin) / step)) + 1, 2))
    extra = mechanism.platform.pose_size - 2
    fixed = np.zeros(extra) if len(fixed) == 0 else np.asarray(fixed, float).reshape(extra)
    X, Y = np.meshgrid(x, y)
    pose = np.concatenate(
        [np.stack([X, Y], -1), np.broadcast_to(fixed, X.shape + (extra,))], axis=-1
    )
    gap_fn, project, _ = REACH[mechanism.kind]
    legs, n = mechanism.legs, mechanism.n
    points = mechanism.points(pose)
    gap = gap_fn(legs, points)
    inside = gap <= 0
    safe = project(legs, points)
    modes = np.array(list(itertools.product((1, -1), repeat=n)), dtype=int)
    thetas, tms, jts, dps = [], [], [], []
    tangent = np.zeros(mechanism.platform.dof)
    tangent[0] = 1.0
    for combo in modes:
        theta = legs.inverse(safe, combo)
        _, d_pose, d_theta = mechanism.linearize(pose, theta)
        lin = sc.Linearization(
            np.concatenate([np.zeros(X.shape + (1,)), theta], -1),
            np.zeros_like(theta),
            d_pose @ tangent,
            d_theta,
            d_pose,
            np.broadcast_to(tangent, X.shape + tangent.shape),
            mechanism.diagonal,
            mechanism.twist_weights,
            mechanism.actuator_scale,
        )
        tm = sc.measures(lin).theta
        rows = d_pose / mechanism.twist_weights
        rows = rows / np.maximum(np.linalg.norm(rows, axis=-1, keepdims=True), 1e-300)
        all_in = np.all(inside, axis=-1)
        jts.append(np.where(all_in, np.min(tm, axis=-1) ** 2, -np.max(gap, axis=-1)))
        dps.append(np.where(all_in, np.linalg.det(rows), np.nan))
        thetas.append(np.where(inside, theta, np.nan))
        tms.append(np.where(inside, tm, np.nan))
    length = float(np.mean(REACH[mechanism.kind][2](legs)))
    return WorkspaceMap(
        x, y, modes, gap, np.array(thetas), np.array(tms), np.array(jts), np.array(dps), fixed,
        length,
    )  # fmt: skip


def touching_zeros(x, y, field, tau: float) -> np.ndarray:
    """Grid points where ``|field|`` dips towards zero *without* a sign change, ``(k, 2)``.

    A signed field's zero contour misses zeros it only touches (a double root), and
    ``det D_p phi`` has such zeros: for the paper's five-bar (``a = l``) both elbows can
    meet at the origin, where the two rods coincide on the circle ``|p| = m`` and the
    determinant touches zero from one side. A node is returned when ``|field|`` is below
    ``tau`` and a strict local minimum along x or along y, and ``field`` keeps its sign
    over the node's 3 x 3 neighbourhood. Near a double root ``|field|`` grows with the
    square of the distance, so ``tau`` should scale with the squared cell size
    (:meth:`WorkspaceMap.touch_tol`).
    """
    f = np.asarray(field, dtype=float)
    a = np.abs(f)
    c = a[1:-1, 1:-1]
    along_x = (c < a[1:-1, :-2]) & (c < a[1:-1, 2:])
    along_y = (c < a[:-2, 1:-1]) & (c < a[2:, 1:-1])
    window = np.stack([f[1 + dj : f.shape[0] - 1 + dj, 1 + di : f.shape[1] - 1 + di]
                       for dj in (-1, 0, 1) for di in (-1, 0, 1)])  # fmt: skip
    with np.errstate(invalid="ignore"):
        same = np.all(window > 0, axis=0) | np.all(window < 0, axis=0)
        hit = (c < tau) & (along_x | along_y) & same
    j, i = np.nonzero(hit)
    return np.stack([x[i + 1], y[j + 1]], axis=-1)


def path_polyline(path, bounds, samples: int = 400) -> tuple[np.ndarray, np.ndarray]:
    """``(s, xy)`` of the path inside ``bounds`` (its ``s_range`` clipped to the box).

    For a line the visible interval of ``s`` is found in closed form; other paths are
    sampled over their (finite) ``s_range``. Returns shapes ``(k,)`` and ``(k, 2)``.
    """
    lo, hi = path.s_range
    xmin, xmax, ymin, ymax = bounds
    if hasattr(path, "direction") and hasattr(path, "start"):
        start, d = np.asarray(path.start)[:2], np.asarray(path.direction)[:2]
        t_lo, t_hi = -np.inf, np.inf
        for k, (a, b) in enumerate(((xmin, xmax), (ymin, ymax))):
            if abs(d[k]) < 1e-15:
                if not a <= start[k] <= b:
                    return np.zeros(0), np.zeros((0, 2))
                continue
            t1, t2 = sorted(((a - start[k]) / d[k], (b - start[k]) / d[k]))
            t_lo, t_hi = max(t_lo, t1), min(t_hi, t2)
        lo, hi = max(lo, t_lo), min(hi, t_hi)
    if not (np.isfinite(lo) and np.isfinite(hi)) or lo >= hi:
        return np.zeros(0), np.zeros((0, 2))
    s = np.linspace(lo, hi, samples)
    return s, np.asarray(path.gamma(s))[..., :2]
