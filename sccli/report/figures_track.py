"""Figures of a tracking run (``scp track --plot``), after the paper's Fig. 3, 4, 5 and 7.

* ``joint_curves`` (Fig. 3): the curve the path induces, in active-joint space
  ``(theta_1, theta_2)`` and passive-joint space ``(psi_1, psi_2)``; planar two-chain
  mechanisms only.
* ``frames`` (Fig. 4): stroboscopic frames of the mechanism moving along the path, the
  configurations at the events drawn solid with the singular chain highlighted
  (3-D axes for spatial mechanisms).
* ``errors`` (Fig. 5): the system errors ``|eta_i(t)|`` on a log scale.
* ``histories`` (Fig. 7): ``s``, the diagonal elements ``d_ii`` of ``J_theta``, the joint
  angles and the joint speeds against time, every event marked and labelled.

Every function takes the mechanism, the path and a run (an object with ``t``, ``q``,
``qdot``, ``eta`` and ``events``, like :class:`sccli.motion.track.TrackResult`), writes one file
and returns a :class:`Figure` listing the events it marked.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sccli.core import sc
from sccli.report import style
from sccli.report.figures_mechanism import draw_mechanism, mechanism_limits


@dataclass
class Figure:
    """A written figure: its file, pixel size and the events marked on it.

    ``events`` holds one dict per marker: ``kind``, ``label``, ``t`` (or ``arc``) and
    the plotted coordinates ``xy``.
    """

    path: Path
    size: tuple
    events: list = field(default_factory=list)


def event_dicts(events) -> list[dict]:
    """Events of a track or classify result as plain dicts (their ``to_dict()``)."""
    return [e if isinstance(e, dict) else e.to_dict() for e in events]


def _size(fig) -> tuple:
    w, h = fig.get_size_inches()
    return (int(round(w * style.DPI)), int(round(h * style.DPI)))


def _save(fig, out, fmt, marked) -> Figure:
    size = _size(fig)
    return Figure(style.save_figure(fig, out, fmt), size, marked)


def _same_branch(value, reference):
    """``value`` shifted by multiples of ``2 pi`` to lie nearest ``reference``."""
    return value + 2 * np.pi * np.round((reference - value) / (2 * np.pi))


def _at(t, series, tau):
    """Rows of ``series`` (shape (m, k)) interpolated at time ``tau``."""
    return np.array([np.interp(tau, t, series[:, j]) for j in range(series.shape[1])])


def actuator_unit(mechanism) -> str:
    return "m" if "prismatic" in mechanism.kind else "rad"


def plot_joint_curves(mechanism, path, run, out, fmt=None, title=None) -> Figure:
    """Fig. 3: the induced curve in active- and passive-joint space (degrees)."""
    if mechanism.n != 2 or mechanism.legs.dim != 2:
        raise ValueError("joint-space curves are drawn for planar two-chain mechanisms")
    t, q = np.asarray(run.t), np.asarray(run.q)
    theta = np.unwrap(q[:, 1:], axis=0)
    psi = np.unwrap(mechanism.passive(path.gamma(q[:, 0]), q[:, 1:]), axis=0)
    fig, axes = style.new_figure(1, 2, size=(10.0, 4.6))
    marked = []
    spaces = (("active", theta, r"\theta"), ("passive", psi, r"\psi"))
    events = event_dicts(run.events)
    for ax, (name, series, sym) in zip(axes[0], spaces, strict=False):
        deg = np.degrees(series)
        ax.plot(deg[:, 0], deg[:, 1], "-", color=style.CYCLE[0])
        ax.plot(*deg[0], "k>", ms=6, label="start")
        for ev in events:
            eq = np.asarray([ev["s"], *ev["theta"]])
            val = eq[1:] if name == "active" else mechanism.passive(path.gamma(eq[0]), eq[1:])
            xy = np.degrees(_same_branch(val, _at(t, series, ev["t"])))
            ax.plot(*xy, **style.kind_style(ev["kind"], ev["near"]), zorder=5)
            label = style.event_label(ev)
            style.chain_note(ax, ev, xy, deg.mean(axis=0))
            marked.append({"kind": ev["kind"], "label": label, "t": ev["t"], "xy": xy,
                           "space": name})  # fmt: skip
        for p in run.extra.get("branch_passages", []):  # the choice at a Type B point
            k = int(np.searchsorted(t, p.t))
            ax.annotate(
                f"{p.choice}",
                np.degrees(series[k]),
                xytext=(6, -10),
                textcoords="offset points",
                fontsize=7,
                arrowprops={"arrowstyle": "-"},
            )
            marked.append({"kind": "passage", "label": p.choice, "t": p.t, "space": name,
                           "xy": np.degrees(series[k])})  # fmt: skip
        ax.set_xlabel(f"${sym}_1$ (deg)")
        ax.set_ylabel(f"${sym}_2$ (deg)")
        ax.set_title(f"{name}-joint space")
        ax.set_aspect("equal", adjustable="datalim")
    handles, _ = axes[0, 0].get_legend_handles_labels()
    handles += style.kind_markers(events)
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=8)
    fig.suptitle(title or style.title(mechanism, path, "path-induced curve (Fig. 3)"))
    fig.tight_layout(rect=(0, 0.08, 1, 1))  # room for the legend below
    return _save(fig, out, fmt, marked)


def plot_frames(mechanism, path, run, out, fmt=None, title=None, count=12) -> Figure:
    """Fig. 4: stroboscopic frames along the path (grey), the start (in colour) and, for
    every event, the singular chain(s) at the event in the kind's colour."""
    plt = style.pyplot()
    t, q = np.asarray(run.t), np.asarray(run.q)
    dim = mechanism.legs.dim
    fig = plt.figure(figsize=style.figsize((6.4, 5.2) if dim == 2 else (6.4, 6.0)))
    ax = fig.add_subplot(111, projection="3d" if dim == 3 else None)
    picks = np.linspace(0, len(t) - 1, count).round().astype(int)
    for k in picks:
        draw_mechanism(ax, mechanism, path.gamma(q[k, 0]), q[k, 1:], ghost=True)
    trace = np.asarray(path.gamma(q[:, 0]))[:, :dim]
    ax.plot(*trace.T, "-", color=style.PATH_COLOR, lw=2.4 if dim == 3 else 1.8,
            label="path (visited part)", zorder=5)  # fmt: skip
    ax.plot(*[[v] for v in trace[0]], ">", color=style.PATH_COLOR, ms=7, zorder=6,
            label="start of the path")  # fmt: skip
    draw_mechanism(ax, mechanism, path.gamma(q[0, 0]), q[0, 1:], labels=True)
    marked = []
    for ev in event_dicts(run.events):
        eq = np.asarray([ev["s"], *ev["theta"]])
        pose = path.gamma(eq[0])
        color = style.KIND_STYLE.get(ev["kind"], style.KIND_STYLE["S4"])[0]
        # only the singular chain(s) of the event's configuration, in the kind's colour
        draw_mechanism(ax, mechanism, pose, eq[1:], highlight=ev["chains"], chains=ev["chains"],
                       color=color)  # fmt: skip
        xy = np.asarray(mechanism.points(pose)).mean(axis=0)[:dim]
        ax.plot(*[[v] for v in xy], **style.kind_style(ev["kind"], ev["near"]), zorder=6)
        marked.append({"kind": ev["kind"], "label": style.event_label(ev), "t": ev["t"],
                       "xy": xy})  # fmt: skip
    poses = path.gamma(q[picks, 0])
    limits = mechanism_limits(mechanism, poses, q[picks, 1:])
    style.workspace_axes(ax, limits)
    handles, _ = ax.get_legend_handles_labels()
    ax.legend(handles=handles + _group_handles(marked), loc="upper center", fontsize=7,
              bbox_to_anchor=(0.5, -0.12 if dim == 2 else -0.02), ncol=2)  # fmt: skip
    ax.set_title(title or style.title(mechanism, path, f"motion, {count} frames (Fig. 4)"),
                 fontsize=9)  # fmt: skip
    fig.tight_layout()
    return _save(fig, out, fmt, marked)


def _group_handles(marked) -> list:
    """One legend entry per kind and chain: the singular chain's colour and the kind's marker,
    with the times: ``S1 (chain 6): t = 1.21, 3.38 s`` or ``..., 8 passes, t = ... s``."""
    from matplotlib.lines import Line2D

    groups: dict = {}
    for m in marked:
        groups.setdefault(m["label"], []).append(m)
    handles = []
    for label, items in groups.items():
        times = [m["t"] for m in items]
        if len(times) <= 3:
            text = f"{label}: t = " + ", ".join(f"{x:.2f}" for x in times) + " s"
        else:
            text = f"{label}: {len(times)} passes, t = {times[0]:.2f} ... {times[-1]:.2f} s"
        kind, near = items[0]["kind"], items[0]["label"].startswith("near-")
        marker = style.kind_style(kind, near)
        handles.append(Line2D([], [], lw=3.0, label=text, **{**marker, "linestyle": "-"}))
    return handles


def _mark_times(axes, events, label_axis=0) -> list:
    """A vertical line per event on every axes, and above the top axes (outside the data)
    the chains of each cluster of events closer than 1 % of the time axis (e.g. an S1 and
    the near-S3 next to it); the legend (:func:`_kind_lines`) names the kinds."""
    marked, clusters = [], []
    span = max((ax.dataLim.x1 - ax.dataLim.x0 for ax in axes), default=1.0) or 1.0
    for ev in sorted(events, key=lambda e: e["t"]):
        color = style.KIND_STYLE.get(ev["kind"], style.KIND_STYLE["S4"])[0]
        ls = ":" if ev["near"] else "--"
        for ax in axes:
            ax.axvline(ev["t"], color=color, ls=ls, lw=1.0)
        label = style.event_label(ev)
        kind = f"near-{ev['kind']}" if ev["near"] else ev["kind"]  # as the legend writes it
        chains = ",".join(map(str, ev["chains"])) if ev["kind"] in style.CHAIN_KINDS else kind
        if clusters and ev["t"] - clusters[-1][0] < 0.01 * span:
            clusters[-1][1].append(chains)
        else:
            clusters.append((ev["t"], [chains], color))
        marked.append({"kind": ev["kind"], "label": label, "t": ev["t"]})
    ax = axes[label_axis]
    levels = _levels(ax, [(t, "+".join(dict.fromkeys(chains))) for t, chains, _ in clusters])
    for (t, chains, color), level in zip(clusters, levels, strict=True):
        ax.annotate("+".join(dict.fromkeys(chains)), (t, 1.0), xycoords=("data", "axes fraction"),
                    xytext=(0, 2 + LABEL_STEP * level), textcoords="offset points",
                    ha="center", va="bottom", fontsize=LABEL_SIZE, color=color)  # fmt: skip
    return marked


#: Font size (pt) of the texts above event lines, the rise (pt) of each further row of them,
#: and the most rows.
LABEL_SIZE, LABEL_STEP, LABEL_ROWS = 7, 9, 3


def _levels(ax, labels) -> list[int]:
    """Row (``0 .. LABEL_ROWS - 1``) of each ``(t, text)`` label above ``ax``, in time order:
    the lowest row where it does not overlap the row's last label (widths estimated at 0.6 of
    the font size per character), else the row whose last label ends first."""
    fig = ax.figure
    width_pt = ax.get_position().width * fig.get_figwidth() * 72
    x0, x1 = ax.dataLim.x0, ax.dataLim.x1  # the lines' time span (limits are not set yet)
    per_pt = (x1 - x0) / width_pt if width_pt > 0 and x1 > x0 else 0.0
    right, levels = [-np.inf] * LABEL_ROWS, []
    for t, text in labels:
        half = 0.5 * len(text) * 0.6 * LABEL_SIZE * per_pt
        free = [row for row in range(LABEL_ROWS) if t - half > right[row]]
        level = free[0] if free else int(np.argmin(right))
        right[level] = t + half + 2 * per_pt
        levels.append(level)
    return levels


def title_pad(ax) -> float:
    """Title padding (pt) that clears the rows of texts above ``ax``'s event lines."""
    above = ("data", "axes fraction")
    rows = [
        t.xyann[1]
        for t in ax.texts
        if getattr(t, "xycoords", None) == above and getattr(t, "xy", (0, 0))[1] == 1.0
    ]
    return 12.0 if not rows else max(12.0, max(rows) + LABEL_SIZE + 4)


def _kind_lines(events) -> list:
    """Legend handles of the event lines: one per kind (number above the line: its chain)."""
    from matplotlib.lines import Line2D

    handles = {}
    for ev in events:
        label = f"near-{ev['kind']}" if ev["near"] else ev["kind"]
        if label not in handles:
            color = style.KIND_STYLE.get(ev["kind"], style.KIND_STYLE["S4"])[0]
            text = style.KIND_LEGEND.get(label, label)
            if ev["kind"] in style.CHAIN_KINDS:
                text += " (chain above the line)"
            handles[label] = Line2D([], [], color=color, ls=":" if ev["near"] else "--",
                                    lw=1.0, label=text)  # fmt: skip
    return list(handles.values())


def _mark_passages(axes, run, label_axis=0) -> list:
    """A dash-dot line per branch passage (``run.branch``) on every axes, labelled with the
    choice and the working modes before and after; returns the markers."""
    marked = []
    for p in run.extra.get("branch_passages", []):
        modes = " ".join(
            f"{int(a):+d}>{int(b):+d}" for a, b in zip(p.modes_before, p.modes_after, strict=True)
        )
        text = f"{p.choice}: modes {modes}"
        for ax in axes:
            ax.axvline(p.t, color=style.OKABE_ITO["black"], ls="-.", lw=1.0)
        note = axes[label_axis].annotate(text, (p.t, 0.03), xycoords=("data", "axes fraction"),
                                         xytext=(-3, 0), textcoords="offset points", ha="right",
                                         fontsize=7)  # fmt: skip
        note.set_in_layout(False)
        marked.append({"kind": "passage", "label": text, "t": p.t})
    return marked


def plot_errors(mechanism, path, run, out, fmt=None, title=None) -> Figure:
    """Fig. 5: ``|eta_i(t)|`` per chain on a log scale, events marked."""
    t, eta = np.asarray(run.t), np.abs(np.asarray(run.eta))
    fig, axes = style.new_figure(1, 1, size=(6.4, 4.0))
    ax = axes[0, 0]
    floor = np.finfo(float).tiny
    for i in range(eta.shape[1]):
        ax.semilogy(t, np.maximum(eta[:, i], floor), label=rf"$|\eta_{{{i + 1}}}|$")
    positive = eta[eta > 0]
    if positive.size:
        ax.set_ylim(max(positive.min() * 0.5, 1e-18), positive.max() * 3)
    events = event_dicts(run.events)
    marked = _mark_times([ax], events) + _mark_passages([ax], run)
    ax.set_xlabel("$t$ (s)")
    unit = style.eta_unit(mechanism)
    ax.set_ylabel(r"$|\eta_i|$" + (f" ({unit})" if unit else ""))
    handles, _ = ax.get_legend_handles_labels()
    ax.legend(handles=handles + _kind_lines(events), loc="upper left", bbox_to_anchor=(1.01, 1.0),
              fontsize=7)  # fmt: skip
    ax.set_title(title or style.title(mechanism, path, "system errors (Fig. 5)"), fontsize=9,
                 pad=title_pad(ax))  # fmt: skip
    fig.tight_layout()
    return _save(fig, out, fmt, marked)


def plot_histories(mechanism, path, run, out, fmt=None, title=None) -> Figure:
    """Fig. 7: ``s``, ``d_ii``, joint angles and joint speeds against time."""
    t, q, qdot = np.asarray(run.t), np.asarray(run.q), np.asarray(run.qdot)
    lin = sc.linearize(mechanism, path, q)
    d = lin.d_theta if lin.diagonal else np.diagonal(lin.d_theta, axis1=-2, axis2=-1)
    unit = actuator_unit(mechanism)
    fig, axes = style.new_figure(4, 1, size=(8.0, 8.4), sharex=True)
    axes = axes[:, 0]
    axes[0].plot(t, q[:, 0], color=style.OKABE_ITO["black"], label="$s$")
    axes[0].set_ylabel("$s$ (m)")
    eta = style.eta_unit(mechanism)
    d_unit = f" ({eta}/{unit})" if eta and unit == "rad" else (" (m)" if eta else "")
    rows = ((axes[1], d, "$d_{{{i}{i}}}$", "$d_{ii}$" + d_unit),
            (axes[2], q[:, 1:], r"$\theta_{{{i}}}$", rf"$\theta_i$ ({unit})"),
            (axes[3], qdot[:, 1:], r"$\dot\theta_{{{i}}}$",
             rf"$\dot\theta_i$ ({unit}/s)"))  # fmt: skip
    for ax, series, name, ylabel in rows:
        for i in range(series.shape[1]):
            ax.plot(t, series[:, i], label=name.format(i=i + 1))
        ax.set_ylabel(ylabel)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7)
    axes[1].axhline(0.0, color=style.GREY, lw=0.8)
    events = event_dicts(run.events)
    marked = _mark_times(axes, events) + _mark_passages(axes, run, 2)
    axes[0].legend(handles=_kind_lines(events), loc="upper left", bbox_to_anchor=(1.01, 1.0),
                   fontsize=7)  # fmt: skip
    axes[-1].set_xlabel("$t$ (s)")
    axes[0].set_title(title or style.title(mechanism, path, "time histories (Fig. 7)"),
                      fontsize=9, pad=title_pad(axes[0]))  # fmt: skip
    fig.tight_layout()
    return _save(fig, out, fmt, marked)


#: Track figures by file stem; ``planar2`` marks those drawn only for planar two-chain mechanisms.
TRACK_FIGURES = {
    "joint_curves": (plot_joint_curves, "planar2"),
    "frames": (plot_frames, "drawable"),
    "errors": (plot_errors, "any"),
    "histories": (plot_histories, "any"),
}


def plot_track(mechanism, path, run, out_dir, fmt="png", name="") -> dict[str, Figure]:
    """Every track figure that applies to the mechanism, into ``out_dir/<stem>.<fmt>``.

    Figures that draw the legs (``frames``, ``joint_curves``) need a mechanism with leg
    geometry; for equation mechanisms only the time histories are made.
    """
    fmt = style.plot_format(Path("x." + (fmt or "png")))
    drawable = style.drawable(mechanism)
    applies = {
        "any": True,
        "drawable": drawable,
        "planar2": drawable and mechanism.n == 2 and mechanism.legs.dim == 2,
    }
    made = {}
    for stem, (func, scope) in TRACK_FIGURES.items():
        if not applies[scope]:
            continue
        made[stem] = func(mechanism, path, run, Path(out_dir) / f"{stem}.{fmt}", fmt)
    return made
