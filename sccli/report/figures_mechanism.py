"""Drawing a mechanism at one configuration (planar or spatial), for figures and frames.

Each chain is drawn as its polyline base -> elbow -> attachment point. Leg models that
provide ``segments(points, theta)`` (shape ``(..., n, k, dim)``) are drawn from it;
otherwise the polyline is built from ``base``, ``elbow(theta)`` and the attachment
points. Highlighted chains (1-based, e.g. the singular chain at an S1 passage) are
drawn thicker in the highlight colour.
"""

from __future__ import annotations

import numpy as np

from sccli.report.style import CYCLE, GREY, HIGHLIGHT, OKABE_ITO


def chain_polylines(mechanism, pose, theta) -> np.ndarray:
    """Polylines of every chain, shape ``(n, k, dim)`` (``k`` = 3 for arm + rod legs)."""
    pose = np.asarray(pose, dtype=float)
    theta = np.asarray(theta, dtype=float)
    points = mechanism.points(pose)
    legs = mechanism.legs
    if hasattr(legs, "segments"):
        return np.asarray(legs.segments(points, theta))
    base = np.broadcast_to(legs.base, points.shape)
    return np.stack([base, legs.elbow(theta), points], axis=-2)


def _platform_outline(mechanism, pose) -> np.ndarray | None:
    attach = np.asarray(mechanism.attach)
    if attach.size == 0 or np.allclose(attach, 0):
        return None
    pts = np.asarray(mechanism.points(np.asarray(pose, float)))
    centre = pts.mean(axis=0)
    if pts.shape[-1] == 2:
        order = np.argsort(np.arctan2(*(pts - centre)[:, ::-1].T))
    else:
        order = np.argsort(np.arctan2(pts[:, 1] - centre[1], pts[:, 0] - centre[0]))
    ring = pts[order]
    return np.concatenate([ring, ring[:1]])


def draw_mechanism(
    ax, mechanism, pose, theta, highlight=(), ghost=False, labels=False, chains=None, color=None
):
    """Draw the mechanism on ``ax`` (a 2-D axes, or a 3-D axes for spatial legs).

    Parameters
    ----------
    pose : ndarray, shape (pose_size,)
    theta : ndarray, shape (n,)
    highlight : iterable of int
        1-based chains to highlight.
    ghost : bool
        Thin grey drawing (stroboscopic frames in the background).
    labels : bool
        Write the chain numbers at the base joints.
    chains : iterable of int, optional
        1-based chains to draw (default all; the platform is drawn only with all).
    color : str, optional
        One colour for the highlighted chains (default the highlight colour).

    Returns
    -------
    list of matplotlib artists
    """
    lines = chain_polylines(mechanism, pose, theta)
    dim = lines.shape[-1]
    highlight = {int(c) for c in highlight}
    shown = set(range(1, len(lines) + 1)) if chains is None else {int(c) for c in chains}
    artists = []
    for i, poly in enumerate(lines):
        if (i + 1) not in shown:
            continue
        hot = (i + 1) in highlight
        if ghost:
            tint, lw, alpha = GREY, 0.7, 0.6
        elif hot:
            tint, lw, alpha = color or HIGHLIGHT, 3.0, 1.0
        else:
            tint, lw, alpha = CYCLE[i % len(CYCLE)], 1.8, 1.0
        coords = [poly[:, k] for k in range(dim)]
        artists += ax.plot(*coords, "-", color=tint, lw=lw, alpha=alpha, zorder=3)
        if not ghost:
            artists += ax.plot(*coords[:dim], "o", color=tint, ms=3.5, mfc="white", zorder=4)
            base = [[poly[0, k]] for k in range(dim)]
            artists += ax.plot(*base, "s", color=OKABE_ITO["black"], ms=5, zorder=4)
            if labels and dim == 3:  # the chain's number beside its base joint
                artists.append(ax.text(*poly[0], f" {i + 1}", fontsize=8, zorder=7))
            elif labels:  # outside the base, away from the other bases: off the links
                away = poly[0] - lines[:, 0].mean(axis=0)
                norm = float(np.linalg.norm(away))
                dx, dy = (11 * away / norm) if norm > 1e-12 else (0.0, -11.0)
                artists.append(ax.annotate(str(i + 1), poly[0], textcoords="offset points",
                                           xytext=(dx, dy), ha="center", va="center",
                                           fontsize=8))  # fmt: skip
    outline = _platform_outline(mechanism, pose) if chains is None else None
    if outline is not None:
        color = GREY if ghost else OKABE_ITO["black"]
        artists += ax.plot(*[outline[:, k] for k in range(dim)], "-", color=color, lw=1.2)
    return artists


def mechanism_limits(mechanism, poses, thetas, pad: float = 0.08):
    """Axis limits ``[(lo, hi)] * dim`` enclosing the mechanism over many configurations."""
    pts = np.concatenate(
        [
            chain_polylines(mechanism, p, t).reshape(-1, mechanism.legs.dim)
            for p, t in zip(poses, thetas, strict=False)
        ]
    )
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    span = float(np.max(hi - lo)) or 1.0
    return [(a - pad * span, b + pad * span) for a, b in zip(lo, hi, strict=False)]
