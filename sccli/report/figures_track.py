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
    spaces = (("active", theta, "theta"), ("passive", psi, "psi"))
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
            ax.annotate(label, xy, textcoords="offset points", xytext=(5, 4), fontsize=7)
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
        ax.set_xlabel(f"{sym}_1 (deg)")
        ax.set_ylabel(f"{sym}_2 (deg)")
        ax.set_title(f"{name}-joint space")
        ax.set_aspect("equal", adjustable="datalim")
    handles, _ = axes[0, 0].get_legend_handles_labels()
    axes[0, 0].legend(handles=handles + style.kind_handles(e["kind"] for e in events), loc="best")
    fig.suptitle(title or style.title(mechanism, path, "path-induced curve (Fig. 3)"))
    fig.tight_layout()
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
    ax.plot(*trace.T, "-", color=style.PATH_COLOR, lw=1.8, label="path (visited part)", zorder=5)
    draw_mechanism(ax, mechanism, path.gamma(q[0, 0]), q[0, 1:], labels=dim == 2)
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
    _label_groups(ax, marked, dim)
    poses = path.gamma(q[picks, 0])
    limits = mechanism_limits(mechanism, poses, q[picks, 1:])
    style.workspace_axes(ax, limits)
    handles, _ = ax.get_legend_handles_labels()
    ax.legend(handles=handles + style.kind_handles(m["kind"] for m in marked), loc="upper right")
    ax.set_title(title or style.title(mechanism, path, f"motion, {count} frames (Fig. 4)"),
                 fontsize=9)  # fmt: skip
    fig.tight_layout()
    return _save(fig, out, fmt, marked)


def _label_groups(ax, marked, dim) -> None:
    """One label per place and kind: ``S1 (chain 6), t = 1.21, 3.38 s`` or ``..., 8 passes``."""
    groups: dict = {}
    for m in marked:
        key = (m["label"], tuple(np.round(m["xy"], 2)))
        groups.setdefault(key, []).append(m)
    for row, ((label, _), items) in enumerate(groups.items()):
        times = [m["t"] for m in items]
        if len(times) <= 3:
            text = f"{label}, t = " + ", ".join(f"{x:.2f}" for x in times) + " s"
        else:
            text = f"{label}, {len(times)} passes, t = {times[0]:.2f} ... {times[-1]:.2f} s"
        xy = items[0]["xy"]
        if dim == 2:
            ax.annotate(text, xy, textcoords="offset points", xytext=(8, -12), fontsize=7,
                        bbox={"fc": "white", "ec": "none", "alpha": 0.7, "pad": 0.5})  # fmt: skip
        else:
            ax.text2D(
                0.0,
                0.93 - 0.035 * row,
                text,
                transform=ax.transAxes,
                fontsize=7,
                color=style.KIND_STYLE.get(items[0]["kind"], style.KIND_STYLE["S4"])[0],
            )


def _mark_times(axes, events, label_axis=0) -> list:
    """A vertical line per event on every axes; one label per cluster of events closer
    than 1 % of the time axis (e.g. an S1 and the near-S3 next to it)."""
    marked, clusters = [], []
    span = max((ax.dataLim.x1 - ax.dataLim.x0 for ax in axes), default=1.0) or 1.0
    for ev in sorted(events, key=lambda e: e["t"]):
        color = style.KIND_STYLE.get(ev["kind"], style.KIND_STYLE["S4"])[0]
        ls = ":" if ev["near"] else "--"
        for ax in axes:
            ax.axvline(ev["t"], color=color, ls=ls, lw=1.0)
        label = style.event_label(ev)
        if clusters and ev["t"] - clusters[-1][0] < 0.01 * span:
            clusters[-1][1].append(label)
        else:
            clusters.append((ev["t"], [label], color))
        marked.append({"kind": ev["kind"], "label": label, "t": ev["t"]})
    for t, labels, color in clusters:
        axes[label_axis].annotate(" + ".join(dict.fromkeys(labels)), (t, 1.0),
                                  xycoords=("data", "axes fraction"), xytext=(2, -2),
                                  textcoords="offset points", rotation=90, va="top", fontsize=7,
                                  color=color)  # fmt: skip
    return marked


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
        ax.semilogy(t, np.maximum(eta[:, i], floor), label=f"|eta_{i + 1}|")
    positive = eta[eta > 0]
    if positive.size:
        ax.set_ylim(max(positive.min() * 0.5, 1e-18), positive.max() * 3)
    marked = _mark_times([ax], event_dicts(run.events)) + _mark_passages([ax], run)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("|eta_i| (m^2)")
    ax.legend(loc="best", ncol=2)
    ax.set_title(title or style.title(mechanism, path, "system errors (Fig. 5)"), fontsize=9)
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
    axes[0].plot(t, q[:, 0], color=style.OKABE_ITO["black"])
    axes[0].set_ylabel("s (m)")
    rows = ((axes[1], d, "d_{i}{i}", "d_ii"), (axes[2], q[:, 1:], "theta_{i}", f"theta_i ({unit})"),
            (axes[3], qdot[:, 1:], "thetadot_{i}", f"thetadot_i ({unit}/s)"))  # fmt: skip
    for ax, series, name, ylabel in rows:
        for i in range(series.shape[1]):
            ax.plot(t, series[:, i], label=name.format(i=i + 1))
        ax.set_ylabel(ylabel)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7)
    axes[1].axhline(0.0, color=style.GREY, lw=0.8)
    marked = _mark_times(axes, event_dicts(run.events)) + _mark_passages(axes, run, 2)
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title(title or style.title(mechanism, path, "time histories (Fig. 7)"),
                      fontsize=9)  # fmt: skip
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
