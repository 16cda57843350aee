"""The branch graph figure (``scp classify --branches --plot``): ``classify_branches``.

Left: the branches in joint space (``theta_1``, ``theta_2``; for more chains the projection on
the first two), each edge in its own colour, the Type B nodes as large markers, the events on
the edges marked by kind. Right: the same edges over ``s`` against the actuator angle of the
first chain that bifurcates, where a turning of ``s`` at an S4 point shows. Angles are
unwrapped along each edge from its first sample.
"""

from __future__ import annotations

import numpy as np

from sccli.report import style
from sccli.report.figures_track import _same_branch, _save, event_dicts

PALETTE = ("blue", "orange", "green", "vermillion", "purple", "sky", "yellow", "black")


def _unwrap(q: np.ndarray, periodic: bool) -> np.ndarray:
    q = np.array(q, dtype=float)
    if periodic and len(q):
        q[:, 1:] = np.unwrap(q[:, 1:], axis=0)
    return q


def plot_branches(mechanism, path, graph, out, fmt=None, title=None):
    """Both panels of the branch graph; returns a :class:`Figure` with the nodes as markers."""
    fig, axes = style.new_figure(1, 2, size=(10.0, 4.6))
    joint, side = axes[0, 0], axes[0, 1]
    n = mechanism.n
    chains = [p.point.point_class.chains for p in graph.points if p.point.point_class.chains]
    chain = chains[0][0] if chains else 1
    colours = [style.OKABE_ITO.get(c, c) for c in PALETTE]
    ref, at = None, {}  # at: node index -> its place as drawn (on the first edge touching it)
    for e in graph.edges:
        q = _unwrap(e.q, mechanism.periodic)
        if ref is None:
            ref = q[0, 1:]
        if mechanism.periodic:  # the edge's whole turn nearest the first edge's start
            q[:, 1:] = q[:, 1:] + (_same_branch(q[0, 1:], ref) - q[0, 1:])
        at.setdefault(e.start, q[0])
        at.setdefault(e.end, q[-1])
        colour = colours[e.index % len(colours)]
        label = f"edge {e.index + 1}: {e.start + 1} -> {e.end + 1}"
        joint.plot(q[:, 1], q[:, 2 if n > 1 else 1], "-", color=colour, lw=1.6, label=label)
        side.plot(q[:, 0], q[:, chain], "-", color=colour, lw=1.6)
        for ev in event_dicts(e.events):
            th = _same_branch(np.asarray(ev["theta"]), q[np.argmin(np.abs(q[:, 0] - ev["s"])), 1:])
            kw = style.kind_style(ev["kind"], ev["near"])
            joint.plot([th[0]], [th[1 if n > 1 else 0]], **kw, zorder=6)
            side.plot([ev["s"]], [th[chain - 1]], **kw, zorder=6)
    marked = []
    for node in graph.nodes:
        th = at[node.index][1:] if node.index in at else node.q[1:]
        kind = node.point.point_class.kind if node.point is not None else None
        kw = style.kind_style(kind) if kind else {"color": style.GREY, "marker": "s"}
        kw = {**kw, "markersize": 10 if kind else 6, "linestyle": "none"}
        xy = np.array([th[0], th[1 if n > 1 else 0]])
        joint.plot(*xy, **kw, zorder=7)
        side.plot([node.q[0]], [th[chain - 1]], **kw, zorder=7)
        text = f"{node.index + 1}" + (f" {kind} ({node.point.kind})" if kind else f" {node.kind}")
        joint.annotate(text, xy, textcoords="offset points", xytext=(6, 6), fontsize=7)
        marked.append({"kind": kind or node.kind, "label": text, "s": float(node.q[0]), "xy": xy})
    joint.set_xlabel("theta_1 (rad)")
    joint.set_ylabel("theta_2 (rad)" if n > 1 else "theta_1 (rad)")
    if n > 2:
        joint.set_title("joint space (projection on theta_1, theta_2)", fontsize=8)
    side.set_xlabel("s (path parameter)")
    side.set_ylabel(f"theta_{chain} (rad)")
    joint.legend(loc="best", fontsize=6)
    fig.suptitle(title or style.title(mechanism, path, f"branch graph: {graph.message}"),
                 fontsize=9)  # fmt: skip
    fig.tight_layout()
    return _save(fig, out, fmt, marked)


def map_pieces(mechanism, path, graph) -> list[dict]:
    """The graph's edges cut where the working modes change, as ``scp map`` overlays: one
    dict per piece with ``edge`` (1-based), ``modes`` and ``xy`` (pose x, y, shape (N, 2))."""
    out = []
    for e in graph.edges:
        poses = np.asarray(path.gamma(e.q[:, 0]))
        modes = np.asarray(mechanism.modes(poses, e.q[:, 1:]), dtype=int)
        if len(modes) > 1:  # at a Type B end a chain sits at its limit: take its neighbour's
            modes[0], modes[-1] = modes[1], modes[-2]
        cut = np.flatnonzero(np.any(modes[1:] != modes[:-1], axis=1)) + 1
        for part in np.split(np.arange(len(e.q)), cut):
            if len(part) == 0:
                continue
            take = np.r_[max(part[0] - 1, 0), part]  # join up with the piece before
            out.append({"edge": e.index + 1, "modes": tuple(int(m) for m in modes[part[-1]]),
                        "xy": poses[take, :2]})  # fmt: skip
    return out
