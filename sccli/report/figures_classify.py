"""Figures of a classification (``scp classify --plot``).

* ``classify_path``: the path in the workspace, the part the path-induced curve visits
  drawn bold, every event marked by kind, the mechanism at the start (planar: over the
  reachable region and the locus ``det J_theta = 0``; spatial: a 3-D view).
* ``classify_measures``: the scale-free measures of :func:`sccli.core.sc.measures` along the
  traced curve's arc length (per-chain theta, ``s``, ``nu``) on a log scale, with the
  tolerances ``tol`` and ``near_tol`` drawn and every event marked.

The result object is :class:`sccli.curve.classify.ClassifyResult` (``curve.q``, ``curve.arc``,
``curve.theta``, ``curve.s``, ``curve.nu``, ``events``, ``settings``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sccli.core import workspace
from sccli.report import style
from sccli.report.figures_mechanism import draw_mechanism
from sccli.report.figures_track import Figure, _save, event_dicts
from sccli.report.map_plot import zero_contour


def _pose_xy(path, s, dim):
    return np.asarray(path.gamma(np.asarray(s, float)))[..., :dim]


def plot_classify_path(mechanism, path, result, out, fmt=None, title=None, resolution=160):
    """The path in the workspace with every event marked by kind."""
    plt = style.pyplot()
    dim = mechanism.legs.dim
    curve_q = np.asarray(result.curve.q)
    box = _reach_box(mechanism) if dim == 2 and workspace.supports(mechanism) else None
    aspect = (box[3] - box[2]) / (box[1] - box[0]) if box else 0.8
    height = round(float(np.clip(4.6 * aspect + 1.0, 3.5, 8.0)), 2)
    fig = plt.figure(figsize=style.figsize((5.6, height)))
    ax = fig.add_subplot(111, projection="3d" if dim == 3 else None)
    visited = _pose_xy(path, curve_q[:, 0], dim) if len(curve_q) else np.zeros((0, dim))
    if box is not None:
        wmap = workspace.workspace_map(mechanism, box, resolution)
        reach = np.where(wmap.reachable, 1.0, np.nan)
        ax.contourf(wmap.x, wmap.y, reach, levels=[0.5, 1.5], colors=[style.OKABE_ITO["sky"]],
                    alpha=0.18)  # fmt: skip
        for k, poly in enumerate(zero_contour(wmap.x, wmap.y, wmap.jtheta[0])):
            ax.plot(*poly.T, "-", color=style.KIND_STYLE["S1"][0], lw=1.4, alpha=0.8,
                    label=r"$\det J_\theta = 0$" if k == 0 else None)  # fmt: skip
        bounds = (wmap.x[0], wmap.x[-1], wmap.y[0], wmap.y[-1])
        _, line = workspace.path_polyline(path, bounds)
        if len(line):
            ax.plot(*line.T, "-", color=style.GREY, lw=0.9, label="path")
        ax.set_xlim(bounds[:2])
        ax.set_ylim(bounds[2:])
        ax.set_aspect("equal")
    if len(visited):
        ax.plot(*visited.T, "-", color=style.PATH_COLOR, lw=2.2, label="visited by the curve")
    q0 = np.asarray(result.q_start)
    draw_mechanism(ax, mechanism, path.gamma(q0[0]), q0[1:], labels=True)
    marked = []
    centre = visited.mean(axis=0) if len(visited) else np.zeros(dim)
    for ev in event_dicts(result.events):
        xy = _pose_xy(path, ev["s"], dim)
        label = style.event_label(ev)
        ax.plot(*[[v] for v in xy], **style.kind_style(ev["kind"], ev["near"]), zorder=6)
        again = any(m["label"] == label and np.linalg.norm(m["xy"] - xy) < 1e-2 for m in marked)
        if dim == 2 and not again:  # a closed curve meets the same point again: noted once
            style.chain_note(ax, ev, xy, centre + np.array([0.0, 1e-3]))
        elif dim == 3 and not again and ev["kind"] != "S2":
            ax.text(*xy, " " + ",".join(map(str, ev["chains"])), fontsize=7)
        marked.append({"kind": ev["kind"], "label": label, "s": ev["s"], "arc": ev["arc"],
                       "xy": xy})  # fmt: skip
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    if dim == 3:
        ax.set_zlabel("z (m)")
    _kind_legend(ax, event_dicts(result.events))
    ax.set_title(title or style.title(mechanism, path, "events along the path"), fontsize=9)
    fig.tight_layout()
    return _save(fig, out, fmt, marked)


def _reach_box(mechanism, margin=0.25):
    """The reachable region's bounding box (from a coarse map), with a margin."""
    coarse = workspace.workspace_map(mechanism, resolution=60)
    ys, xs = np.nonzero(coarse.reachable)
    if not len(xs):
        return None
    x0, x1 = coarse.x[xs.min()], coarse.x[xs.max()]
    y0, y1 = coarse.y[ys.min()], coarse.y[ys.max()]
    pad = margin * max(x1 - x0, y1 - y0)
    return (x0 - pad, x1 + pad, y0 - pad, y1 + pad)


def _kind_legend(ax, events) -> None:
    handles, _ = ax.get_legend_handles_labels()
    ax.legend(handles=handles + style.kind_markers(events), loc="upper right", fontsize=7)


def plot_classify_measures(mechanism, path, result, out, fmt=None, title=None):
    """Scale-free measures along arc length, tolerances drawn, events marked."""
    c = result.curve
    fig, axes = style.new_figure(1, 1, size=(8.6, 4.4))
    ax = axes[0, 0]
    floor = 1e-17
    events = event_dicts(result.events)
    arc = np.asarray(c.arc, float)
    theta = np.asarray(c.theta, float)
    series = [(rf"$\theta$-measure, chain {i + 1}", theta[:, i], {})
              for i in range(theta.shape[1])]  # fmt: skip
    # the chains use the colour cycle; s and nu are told apart by dark grey line styles
    series += [("$s$-measure", np.asarray(c.s, float), {"color": "#444444", "ls": "--",
                                                        "lw": 1.1}),
               (r"$\nu$-measure", np.asarray(c.nu, float), {"color": "#444444", "ls": ":",
                                                            "lw": 1.3})]  # fmt: skip
    if c.p is not None:  # the platform measure, in the P colour
        series.append((r"$p$-measure ($D_p\phi$)", np.asarray(c.p, float),
                       {"color": style.KIND_STYLE["P"][0], "ls": "-.", "lw": 1.1}))  # fmt: skip
    lowest = 1.0
    for k, (label, values, kw) in enumerate(series):
        x, y = _with_events(arc, values, events, k, theta.shape[1])
        y = np.maximum(y, floor)
        lowest = min(lowest, float(np.min(y)) if y.size else 1.0)
        ax.semilogy(x, y, label=label, **kw)
    st = result.settings
    ax.axhline(st.tol, color=style.OKABE_ITO["vermillion"], ls="--", lw=0.9,
               label=f"tol = {st.tol:g} (singular below)")  # fmt: skip
    ax.axhline(st.near_tol, color=style.OKABE_ITO["orange"], ls=":", lw=0.9,
               label=f"near_tol = {st.near_tol:g} (near below)")  # fmt: skip
    marked = []
    for ev in events:
        y = max(float(ev["measure"]), floor)
        ax.plot([ev["arc"]], [y], **style.kind_style(ev["kind"], ev["near"]), zorder=6)
        label = style.event_label(ev)
        if ev["kind"] != "S2":  # the chain's number right of the dip's marker
            ax.annotate(",".join(map(str, ev["chains"])), (ev["arc"], y),
                        textcoords="offset points", xytext=(8, 0), va="center",
                        fontsize=7)  # fmt: skip
        marked.append({"kind": ev["kind"], "label": label, "arc": ev["arc"], "s": ev["s"],
                       "xy": np.array([ev["arc"], y])})  # fmt: skip
    ax.set_ylim(max(min(st.tol * 1e-2, lowest / 5), floor / 5), 2.0)
    ax.set_xlabel("arc length along the path-induced curve (scaled, m)")
    ax.set_ylabel("scale-free measure")
    handles, _ = ax.get_legend_handles_labels()
    ax.legend(handles=handles + style.kind_markers(events), loc="upper left",
              bbox_to_anchor=(1.01, 1.0), fontsize=7)  # fmt: skip
    ax.set_title(title or style.title(mechanism, path, "singularity measures"), fontsize=9)
    fig.tight_layout()
    return _save(fig, out, fmt, marked)


def _with_events(arc, values, events, k, n):
    """Series ``k`` (chains ``0..n-1``, then ``s``, ``nu``, ``p``) with the events' located
    values inserted, so each dip reaches the event it belongs to."""
    x, y = list(arc), list(values)
    for ev in events:
        m = ev.get("measures", {})
        if k < n and ev["kind"] in ("S1", "S3", "S4") and (k + 1) in ev["chains"]:
            value = m.get("theta_min", ev["measure"])
        elif k == n and ev["kind"] == "S2":
            value = m.get("s", ev["measure"])
        elif k == n + 1 and ev["kind"] in ("S3", "S4"):
            value = m.get("nu", ev["measure"])
        elif k == n + 2 and ev["kind"] == "P":
            value = m.get("p", ev["measure"])
        else:
            continue
        x.append(ev["arc"])
        y.append(value)
    order = np.argsort(x, kind="stable")
    return np.asarray(x)[order], np.asarray(y)[order]


#: Classify figures by file stem.
CLASSIFY_FIGURES = {
    "classify_path": plot_classify_path,
    "classify_measures": plot_classify_measures,
}


def plot_classify(mechanism, path, result, out_dir, fmt="png", graph=None) -> dict[str, Figure]:
    """Both classify figures into ``out_dir/<stem>.<fmt>`` (the path in the workspace only
    for mechanisms with leg geometry); with a branch graph also ``classify_branches``."""
    fmt = style.plot_format(Path("x." + (fmt or "png")))
    figures = {
        stem: func(mechanism, path, result, Path(out_dir) / f"{stem}.{fmt}", fmt)
        for stem, func in CLASSIFY_FIGURES.items()
        if stem != "classify_path" or style.drawable(mechanism)
    }
    if graph is not None:
        from sccli.report.figures_branches import plot_branches

        out = Path(out_dir) / f"classify_branches.{fmt}"
        figures["classify_branches"] = plot_branches(mechanism, path, graph, out, fmt)
    return figures


def events_for_map(mechanism, path, result) -> list[dict]:
    """A classification's events as :func:`sccli.report.map_plot.plot_map` markers."""
    marks = []
    for e in event_dicts(result.events):
        q = np.asarray([e["s"], *e["theta"]])
        pose = path.gamma(q[0])
        marks.append({**e, "xy": np.asarray(pose)[:2],
                      "modes": [int(m) for m in mechanism.modes(pose, q[1:])]})  # fmt: skip
    return marks
