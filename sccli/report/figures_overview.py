"""One-picture summary of a planar run (the README's top figure).

Left: the workspace (reachable region, locus ``det J_theta = 0``), the path, grey
stroboscopic frames of the mechanism and, at every event, the singular chain in the
kind's colour. Right: ``s(t)`` and the diagonal elements ``d_ii(t)`` with the events
marked - the output link pauses and reverses exactly where a ``d_ii`` passes zero.
"""

from __future__ import annotations

import numpy as np

from sccli.core import sc, workspace
from sccli.report import style
from sccli.report.figures_mechanism import draw_mechanism
from sccli.report.figures_track import _kind_lines, _mark_times, _save, event_dicts, title_pad
from sccli.report.map_plot import zero_contour


def plot_overview(mechanism, path, run, out, fmt=None, title=None, count=14, resolution=240):
    """Write the overview figure; returns a :class:`~sccli.report.figures_track.Figure`."""
    if mechanism.legs.dim != 2 or not workspace.supports(mechanism):
        raise ValueError("the overview figure is drawn for planar mechanisms")
    t, q = np.asarray(run.t), np.asarray(run.q)
    fig, axes = style.new_figure(2, 2, size=(11.0, 5.2), gridspec_kw={"width_ratios": [1.0, 1.25]})
    gs = axes[0, 0].get_gridspec()
    for ax in axes[:, 0]:
        ax.remove()
    left = fig.add_subplot(gs[:, 0])
    events = event_dicts(run.events)
    _workspace_panel(left, mechanism, path, t, q, events, count, resolution)
    top, bottom = axes[0, 1], axes[1, 1]
    top.plot(t, q[:, 0], color=style.OKABE_ITO["black"])
    top.set_ylabel("$s$ (m)")
    top.tick_params(labelbottom=False)
    lin = sc.linearize(mechanism, path, q)
    d = lin.d_theta if lin.diagonal else np.diagonal(lin.d_theta, axis1=-2, axis2=-1)
    for i in range(d.shape[1]):
        bottom.plot(
            t, d[:, i], color=style.CYCLE[i % len(style.CYCLE)], label=f"$d_{{{i + 1}{i + 1}}}$"
        )
    bottom.axhline(0.0, color=style.GREY, lw=0.8)
    bottom.set_ylabel("$d_{ii}$ (m$^2$/rad)")
    bottom.set_xlabel("$t$ (s)")
    marked = _mark_times([top, bottom], events)
    bottom.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7)
    top.legend(handles=_kind_lines(events), loc="upper left", bbox_to_anchor=(1.01, 1.0),
               fontsize=7)  # fmt: skip
    top.set_title(r"$s$ and the diagonal of $J_\theta$: $s$ pauses where a $d_{ii} = 0$",
                  fontsize=9, pad=title_pad(top))  # fmt: skip
    fig.suptitle(title or style.title(mechanism, path, "singularity-consistent tracking"))
    fig.tight_layout()
    return _save(fig, out, fmt, marked)


def _workspace_panel(ax, mechanism, path, t, q, events, count, resolution):
    wmap = workspace.workspace_map(mechanism, resolution=resolution)
    reach = np.where(wmap.reachable, 1.0, np.nan)
    ax.contourf(wmap.x, wmap.y, reach, levels=[0.5, 1.5], colors=[style.OKABE_ITO["sky"]],
                alpha=0.18)  # fmt: skip
    for k, poly in enumerate(zero_contour(wmap.x, wmap.y, wmap.jtheta[0])):
        ax.plot(*poly.T, "-", color=style.KIND_STYLE["S1"][0], lw=1.0, alpha=0.7,
                label=r"$\det J_\theta = 0$ (reach boundary)" if k == 0 else None)  # fmt: skip
    for k in np.linspace(0, len(t) - 1, count).round().astype(int):
        draw_mechanism(ax, mechanism, path.gamma(q[k, 0]), q[k, 1:], ghost=True)
    trace = np.asarray(path.gamma(q[:, 0]))[:, :2]
    ax.plot(*trace.T, "-", color=style.PATH_COLOR, lw=2.0, label="path", zorder=5)
    draw_mechanism(ax, mechanism, path.gamma(q[0, 0]), q[0, 1:], labels=True)
    seen = set()
    centre = np.nanmean(trace, axis=0)
    for ev in events:
        eq = np.asarray([ev["s"], *ev["theta"]])
        pose = path.gamma(eq[0])
        color = style.KIND_STYLE.get(ev["kind"], style.KIND_STYLE["S4"])[0]
        draw_mechanism(ax, mechanism, pose, eq[1:], highlight=ev["chains"], chains=ev["chains"],
                       color=color)  # fmt: skip
        xy = np.asarray(pose)[:2]
        label = style.event_label(ev)
        ax.plot(*xy, **style.kind_style(ev["kind"], ev["near"]), zorder=6)
        key = (label, tuple(np.round(xy, 2)))
        if key not in seen:  # the chain beside its marker, once per place
            seen.add(key)
            style.chain_note(ax, ev, xy, centre + np.array([1e-3, 0.0]))
    lo = np.nanmin(trace, axis=0)
    hi = np.nanmax(trace, axis=0)
    box = np.array([[lo[0], hi[0]], [lo[1], hi[1]]])
    base = np.asarray(mechanism.legs.base)
    box[:, 0] = np.minimum(box[:, 0], base.min(axis=0))
    box[:, 1] = np.maximum(box[:, 1], base.max(axis=0))
    pad = 0.35 * float(np.max(box[:, 1] - box[:, 0]))
    ax.set_xlim(box[0, 0] - pad, box[0, 1] + pad)
    ax.set_ylim(box[1, 0] - pad, box[1, 1] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    handles, _ = ax.get_legend_handles_labels()
    ax.legend(handles=handles + style.kind_markers(events), loc="upper center",
              bbox_to_anchor=(0.5, -0.13), ncol=2, fontsize=7)  # fmt: skip
    ax.set_title("motion along the line, singular chains at the events", fontsize=9)
