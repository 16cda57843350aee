"""Atlas figures of a sweep (``scp sweep --out DIR``).

* one varied parameter - ``atlas.png``: above, the ``s`` of every event of every case
  against the parameter (a bifurcation-diagram-like picture: where the curve's topology
  changes, branches of events meet, appear or end), each kind in its colour and marker,
  near-events hollow; below, the smallest measure of each kind along the curve (log scale)
  with ``tol`` and ``near_tol``. Located changes are drawn as vertical lines.
* two varied parameters - ``atlas.png``: heat maps of the counts of each kind met (exact
  events) and of the smallest measures (log10), cell borders drawn where the sequence of
  exact events changes; random draws are drawn as coloured points instead of cells.
* three or more - no atlas (say which two to vary).

Failed cases are marked with grey crosses. matplotlib is imported inside the functions.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from sccli.core import sc
from sccli.curve.classify import KINDS
from sccli.report import style
from sccli.sweep.changes import signature
from sccli.sweep.rows import MEASURES


def axis_values(values) -> np.ndarray | None:
    """Numbers for a parameter axis (angles like ``'120deg'`` in degrees), else None."""
    from sccli.spec.fields import parse_angle

    out = []
    for v in values:
        if isinstance(v, bool):
            return None
        if isinstance(v, (int, float)):
            out.append(float(v))
        elif isinstance(v, str):
            text = v.strip()
            try:
                out.append(float(text[:-3]) if text.endswith("deg") else parse_angle(text))
            except ValueError:
                return None
        else:
            return None
    return np.array(out, dtype=float)


def axis_unit(values) -> str:
    """``deg`` when every value is written like ``'120deg'`` (the axis is in degrees)."""
    ok = all(isinstance(v, str) and v.strip().endswith("deg") for v in values)
    return "deg" if values and ok else ""


def plot_sweep(spec, rows: list[dict], folder: Path, fmt: str = "png", changes=(),
               tolerances=(sc.TOL, sc.NEAR_TOL)) -> list[Path]:  # fmt: skip
    """Write the atlas figure for a sweep of one or two numeric parameters; returns paths."""
    names = spec.columns
    axes = [axis_values([r.get(n) for r in rows]) for n in names]
    if not rows or len(names) > 2 or any(a is None for a in axes):
        return []
    path = Path(folder) / f"atlas.{fmt}"
    if len(names) == 1:
        fig = _one(spec, rows, axes[0], names[0], changes, tolerances)
    else:
        fig = _two(spec, rows, axes, names, tolerances)
    return [style.save_figure(fig, path, fmt)]


def _labels(spec) -> str:
    return f"{spec.name}: {spec.run} sweep of {spec.scenario} ({spec.size} cases)"


def _one(spec, rows, x, name, changes, tolerances):
    fig, axs = style.new_figure(2, 1, size=(7.2, 7.4 if changes else 6.4), sharex=True,
                                gridspec_kw={"height_ratios": [3, 2]})  # fmt: skip
    top, bottom = axs[0, 0], axs[1, 0]
    shown = set()
    for xi, row in zip(x, rows, strict=True):
        for e in row.get("events", []):
            key = (e["kind"], e["near"])
            st = style.kind_style(e["kind"], e["near"])
            st["markersize"] = 3.5
            top.plot([xi], [e["s"]], label=None if key in shown else e["label"], **st)
            shown.add(key)
    bad = np.array([r["status"] != "ok" for r in rows])
    if bad.any():
        lo = top.get_ylim()[0]
        top.plot(x[bad], np.full(bad.sum(), lo), "x", color=style.GREY, ms=4,
                 label="failed case", linestyle="none")  # fmt: skip
    top.set_ylabel("s of each event")
    top.set_title(_labels(spec), fontsize=9, pad=6)
    tol, near_tol = tolerances
    floor = tol * FLOOR
    for k, m in enumerate(MEASURES):
        y = np.array([_num(r.get(f"min_{m}")) for r in rows])
        if np.isfinite(y).any():
            bottom.semilogy(x, np.maximum(y, floor), "-", color=style.CYCLE[k], lw=1.1,
                            label=f"min {m} measure ({MEASURES[m]})")  # fmt: skip
    if bottom.lines:
        bottom.axhline(tol, color=style.GREY, ls=":", lw=1, label=f"tol {tol:g}")
        bottom.axhline(near_tol, color=style.GREY, ls="--", lw=1, label=f"near_tol {near_tol:g}")
        bottom.set_ylim(floor / 2, None)
        bottom.text(0.01, 0.2, f"below {floor:g} drawn at {floor:g}", fontsize=7,
                    color=style.GREY, transform=bottom.transAxes)  # fmt: skip
    bottom.set_ylabel("smallest measure")
    bottom.set_xlabel(name)
    _mark_changes(top, bottom, changes, x)
    for ax in (top, bottom):
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    fig.tight_layout()
    return fig


#: The measure axis starts this far below ``tol`` (exact events' measures go to 1e-16).
FLOOR = 1e-3
#: Located changes closer than this fraction of the parameter range share one label.
LABEL_GAP = 0.015
CHANGE_STYLE = {"topology": ("-", "topology change (located)"),
                "touch": ("-.", "touch of a kind (located)")}  # fmt: skip


def _mark_changes(top, bottom, changes, x) -> None:
    """Vertical lines at the located changes, their values written along the top."""
    color = style.OKABE_ITO["purple"]
    shown = set()
    for c in changes:
        ls, label = CHANGE_STYLE[c.kind]
        for ax in (top, bottom):
            ax.axvline(c.at, color=color, lw=0.8, alpha=0.6, ls=ls,
                       label=label if ax is top and c.kind not in shown else None)  # fmt: skip
        shown.add(c.kind)
    span = float(np.nanmax(x) - np.nanmin(x)) or 1.0
    groups: list[list[float]] = []
    for at in sorted(c.at for c in changes):
        if groups and at - groups[-1][-1] < LABEL_GAP * span:
            groups[-1].append(at)
        else:
            groups.append([at])
    texts = ["/".join(dict.fromkeys(f"{at:.3f}" for at in group)) for group in groups]
    for group, text in zip(groups, texts, strict=True):
        top.text(group[0], 1.01, text, rotation=90, fontsize=6.5, color=color, ha="center",
                 va="bottom", transform=top.get_xaxis_transform())  # fmt: skip
    if texts:  # the title goes above the longest label (about 4.3 points per character)
        top.set_title(top.get_title(), fontsize=9, pad=10 + 4.3 * max(map(len, texts)))


def _two(spec, rows, axes, names, tolerances):
    tol = tolerances[0]
    counts = [k for k in KINDS if any(r.get(f"n_{k}") for r in rows)]
    # a measure below tol everywhere (exact S1 points on every curve) has nothing to show
    measures = [m for m in MEASURES if any(_num(r.get(f"min_{m}")) >= tol for r in rows)]
    panels = [("count", k) for k in counts] + [("measure", m) for m in measures]
    panels = panels or [("count", "S1")]
    ncols = min(3, len(panels))
    nrows = math.ceil(len(panels) / ncols)
    fig, axs = style.new_figure(nrows, ncols, size=(3.6 * ncols + 0.6, 3.2 * nrows + 0.6))
    x, y = axes
    grid = _grid(spec, x, y)
    sig = [signature(r) for r in rows]
    for ax in axs.flat[len(panels) :]:
        ax.set_visible(False)
    for ax, (what, key) in zip(axs.flat, panels, strict=False):
        if what == "count":
            z = np.array([_num(r.get(f"n_{key}")) for r in rows])
            title, cmap, vmin = f"number of {key}", "viridis", 0
        else:
            z = np.array([_num(r.get(f"min_{key}")) for r in rows])
            z = np.log10(np.maximum(z, tol * FLOOR))
            title, cmap, vmin = f"log10 min {key} measure ({MEASURES[key]})", "magma", None
        z = np.where(np.array([r["status"] == "ok" for r in rows]), z, np.nan)
        if grid is not None:
            shape = (len(grid[1]), len(grid[0]))
            mesh = ax.pcolormesh(grid[0], grid[1], z.reshape(shape[::-1]).T, cmap=cmap,
                                 vmin=vmin, shading="nearest")  # fmt: skip
            _borders(ax, grid, np.array(sig, dtype=object).reshape(shape[::-1]).T)
        else:
            mesh = ax.scatter(x, y, c=z, s=10, cmap=cmap, vmin=vmin)
        fig.colorbar(mesh, ax=ax)
        ax.set_title(title, fontsize=9)
        ax.set_xlabel(names[0])
        ax.set_ylabel(names[1])
        ax.grid(False)
    fig.suptitle(_labels(spec) + f"; white lines: the exact events change; measures below"
                 f" {tol * FLOOR:g} drawn at {tol * FLOOR:g}", fontsize=9)  # fmt: skip
    fig.tight_layout()
    return fig


def _grid(spec, x, y):
    """``(xs, ys)`` when the cases fill a grid (no random variable), else None."""
    if any(v.random for v in spec.variables):
        return None
    n0, n1 = (len(v.values) for v in spec.variables)
    xs, ys = x.reshape(n0, n1)[:, 0], y.reshape(n0, n1)[0]
    return xs, ys


def _borders(ax, grid, sig) -> None:
    """White segments between neighbouring cells whose signatures differ (``sig[j, i]`` at
    ``(xs[i], ys[j])``)."""
    xs, ys = grid
    xe = _edges(xs)
    ye = _edges(ys)
    segments = []
    for j in range(sig.shape[0]):
        for i in range(sig.shape[1]):
            if i + 1 < sig.shape[1] and sig[j, i] != sig[j, i + 1]:
                segments.append([(xe[i + 1], ye[j]), (xe[i + 1], ye[j + 1])])
            if j + 1 < sig.shape[0] and sig[j, i] != sig[j + 1, i]:
                segments.append([(xe[i], ye[j + 1]), (xe[i + 1], ye[j + 1])])
    if segments:
        from matplotlib.collections import LineCollection

        ax.add_collection(LineCollection(segments, colors="white", linewidths=1.0))


def _edges(v: np.ndarray) -> np.ndarray:
    if len(v) == 1:
        return np.array([v[0] - 0.5, v[0] + 0.5])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[2 * v[0] - mid[0]], mid, [2 * v[-1] - mid[-1]]])


def _num(v) -> float:
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else math.nan
