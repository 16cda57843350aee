"""The singularity map figure (``scp map``): one panel per working-mode combination.

Each panel shades the reachable region, draws every chain's reach boundary (thin,
dashed, chain colour), the locus ``det J_theta = 0`` (thick, S1 colour) and the locus
``det D_p phi = 0`` (S2 colour; platform singularities P lie on it), and overlays an
optional path with its events.
The loci are extracted with contourpy (matplotlib's own contouring engine) and
returned, together with the events as marked, so callers and tests can check them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sccli.report import style
from sccli.report.figures_mechanism import draw_mechanism


@dataclass
class MapFigure:
    """What a map figure shows.

    Attributes
    ----------
    path : Path
        The file written.
    jtheta_loci, dp_loci : list of list of ndarray
        Per mode combination, the polylines (``(k, 2)`` arrays) of ``det J_theta = 0``
        and of ``det D_p phi = 0`` as drawn; the last entry of ``dp_loci[k]`` may be the
        cloud of points where the determinant only touches zero (drawn dotted, see
        :func:`sccli.core.workspace.touching_zeros`).
    events : list of dict
        Every event marker drawn: ``kind``, ``label``, ``xy``, ``panel``.
    size : (int, int)
        Width and height in pixels.
    branches : list of dict
        Every branch piece drawn (``edge``, ``modes``, ``xy``, ``panel``).
    """

    path: object
    size: tuple = (0, 0)
    jtheta_loci: list = field(default_factory=list)
    dp_loci: list = field(default_factory=list)
    events: list = field(default_factory=list)
    branches: list = field(default_factory=list)


def zero_contour(x, y, z) -> list[np.ndarray]:
    """Polylines of ``z = 0`` on the grid ``(x, y)``; NaN nodes are left out."""
    import contourpy

    z = np.ma.masked_invalid(np.asarray(z, dtype=float))
    if z.count() == 0:
        return []
    gen = contourpy.contour_generator(x, y, z, line_type=contourpy.LineType.Separate)
    return [np.asarray(p) for p in gen.lines(0.0) if len(p) > 1]


def _modes_text(combo) -> str:
    return "modes (" + ", ".join(f"{int(m):+d}" for m in combo) + ")"


def _matches(event_modes, singular, combo) -> bool:
    """An event belongs to a panel when its non-singular chains' modes agree."""
    if event_modes is None:
        return True
    pairs = enumerate(zip(event_modes, combo, strict=True))
    return all(int(m) == int(c) for i, (m, c) in pairs if i + 1 not in singular)


def plot_map(wmap, mechanism, out, path=None, events=(), start=None, fmt=None, title=None,
             branches=()):  # fmt: skip
    """Draw and save the singularity map.

    Parameters
    ----------
    wmap : sccli.core.workspace.WorkspaceMap
    mechanism : Mechanism
    out : path-like
        Output file (format from ``fmt`` or the suffix).
    path : path object, optional
        Drawn over the reachable range of the map's box.
    events : sequence of dict
        Each with ``kind``, ``near``, ``chains``, ``xy`` (pose x, y) and optionally
        ``modes`` (working modes at the event, to pick the panels it is drawn on).
    start : (pose, theta), optional
        The mechanism is drawn at this configuration in the panel of its modes.
    branches : sequence of dict
        Pieces of branches (``edge``, ``modes``, ``xy``), each drawn in the panel of its modes
        (:func:`sccli.report.figures_branches.map_pieces`).

    Returns
    -------
    MapFigure
    """
    from sccli.core import workspace
    from sccli.core.workspace import path_polyline

    c = len(wmap.modes)
    ncols = 2 if c > 1 else 1
    nrows = int(np.ceil(c / ncols))
    span = (wmap.x[-1] - wmap.x[0], wmap.y[-1] - wmap.y[0])
    width = 5.0 * ncols
    fig, axes = style.new_figure(
        nrows, ncols, size=(width, 0.55 + nrows * 5.0 * span[1] / span[0]), sharex=True, sharey=True
    )
    result = MapFigure(out)
    bounds = (wmap.x[0], wmap.x[-1], wmap.y[0], wmap.y[-1])
    s_line, xy_line = path_polyline(path, bounds) if path is not None else ((), np.zeros((0, 2)))
    centre = np.array([(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2])
    start_modes = None
    if start is not None:
        start_modes = tuple(int(m) for m in mechanism.modes(*start))
    for k, combo in enumerate(wmap.modes):
        ax = axes.flat[k]
        ax.set_aspect("equal")
        reach = np.where(wmap.jtheta[k] >= 0, 1.0, np.nan)
        ax.contourf(
            wmap.x, wmap.y, reach, levels=[0.5, 1.5], colors=[style.OKABE_ITO["sky"]], alpha=0.18
        )
        for i in range(mechanism.n):
            for poly in zero_contour(wmap.x, wmap.y, -wmap.gap[..., i]):
                ax.plot(
                    poly[:, 0],
                    poly[:, 1],
                    "--",
                    color=style.CYCLE[i % len(style.CYCLE)],
                    lw=0.8,
                    alpha=0.8,
                )
        jt = zero_contour(wmap.x, wmap.y, wmap.jtheta[k])
        dp = zero_contour(wmap.x, wmap.y, wmap.dp[k])
        for poly in jt:
            ax.plot(poly[:, 0], poly[:, 1], "-", color=style.KIND_STYLE["S1"][0], lw=2.0)
        for poly in dp:
            ax.plot(poly[:, 0], poly[:, 1], "-", color=style.KIND_STYLE["S2"][0], lw=1.6)
        touch = workspace.touching_zeros(wmap.x, wmap.y, wmap.dp[k], wmap.touch_tol())
        if len(touch):
            ax.plot(touch[:, 0], touch[:, 1], ".", color=style.KIND_STYLE["S2"][0], ms=2.0)
            dp = dp + [touch]
        result.jtheta_loci.append(jt)
        result.dp_loci.append(dp)
        if len(xy_line):
            ax.plot(xy_line[:, 0], xy_line[:, 1], "-", color=style.PATH_COLOR, lw=1.0)
        for piece in branches:
            if tuple(piece["modes"]) == tuple(combo):
                colour = style.CYCLE[(piece["edge"] - 1) % len(style.CYCLE)]
                ax.plot(*piece["xy"].T, "-", color=colour, lw=3.0, alpha=0.6, zorder=4)
                ax.annotate(f"edge {piece['edge']}", piece["xy"][len(piece["xy"]) // 2],
                            fontsize=6, color=colour, zorder=7)  # fmt: skip
                result.branches.append({**piece, "panel": k})
        if start is not None and start_modes == tuple(combo):
            draw_mechanism(ax, mechanism, *start, labels=True)
        for ev in events:
            # S2 and P leave every chain in its working mode: the point lies in one panel
            singular = set(ev.get("chains", ())) if ev["kind"] not in ("S2", "P") else set()
            if not _matches(ev.get("modes"), singular, combo):
                continue
            label = style.event_label(ev)
            ax.plot(*ev["xy"][:2], **style.kind_style(ev["kind"], ev.get("near", False)), zorder=6)
            if not any(m["label"] == label and m["panel"] == k
                       and np.linalg.norm(m["xy"] - ev["xy"][:2]) < 1e-2
                       for m in result.events):  # fmt: skip
                style.chain_note(ax, ev, ev["xy"][:2], centre)
            result.events.append(
                {
                    "kind": ev["kind"],
                    "label": label,
                    "xy": np.asarray(ev["xy"][:2], float),
                    "panel": k,
                }
            )
        ax.set_title(_modes_text(combo) + (" (start)" if start_modes == tuple(combo) else ""))
        ax.set_xlim(bounds[0], bounds[1])
        ax.set_ylim(bounds[2], bounds[3])
    for ax in axes.flat[c:]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("x (m)")
    for ax in axes[:, 0]:
        ax.set_ylabel("y (m)")
    _legend(fig, axes.flat[0], path is not None, events)
    text = title or style.title(mechanism, path, "singularity map")
    if len(wmap.fixed):
        text += "\nplatform orientation fixed at " + ", ".join(f"{v:.4g}" for v in wmap.fixed)
        text += " rad"
    fig.suptitle(text)
    height = fig.get_size_inches()[1]
    top = 1 - (0.35 + 0.2 * len(wmap.fixed)) / height
    fig.tight_layout(rect=(0, 0.55 / height, 1, top), h_pad=1.5)
    w, h = fig.get_size_inches()
    result.size = (int(round(w * style.DPI)), int(round(h * style.DPI)))
    result.path = style.save_figure(fig, out, fmt)
    return result


def _legend(fig, ax, with_path: bool, events=()) -> None:
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [
        Patch(color=style.OKABE_ITO["sky"], alpha=0.35, label="reachable"),
        Line2D(
            [], [], color=style.KIND_STYLE["S1"][0], lw=2.0, label=r"$\det J_\theta = 0$ (S1/S3/S4)"
        ),  # fmt: skip
        Line2D(
            [],
            [],
            color=style.KIND_STYLE["S2"][0],
            lw=1.6,
            marker=".",
            markersize=3,
            label=r"$\det D_p\phi = 0$, dotted where it only touches 0 (P where the path meets"
            " it; S2 if the path is normal to the rods there)",
        ),
        Line2D([], [], color=style.GREY, ls="--", lw=0.8, label="reach of one chain"),
    ]
    if with_path:
        handles.append(Line2D([], [], color=style.PATH_COLOR, lw=1.0, label="path"))
    handles += style.kind_markers(events)
    fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=7, frameon=False)
