"""One look for every figure: palette, sizes, axes helpers, headless saving.

matplotlib is imported only inside these functions, always with the Agg backend, so
``import sccli`` stays fast and no display is ever needed.

Colours are the Okabe-Ito palette (safe for the common colour-vision deficiencies);
singularity kinds keep one colour *and* one marker shape everywhere, so a figure
printed in grey still tells S1 from S2.
"""

from __future__ import annotations

import io
import os
from pathlib import Path

#: Okabe-Ito colours by name.
OKABE_ITO = {
    "black": "#000000",
    "orange": "#E69F00",
    "sky": "#56B4E9",
    "green": "#009E73",
    "yellow": "#F0E442",
    "blue": "#0072B2",
    "vermillion": "#D55E00",
    "purple": "#CC79A7",
}
#: Colour cycle for series (chains, joints): chain i uses ``CYCLE[i % len(CYCLE)]``; it
#: avoids the S1 and S2 colours (vermillion, blue) so that events stand out.
CYCLE = [OKABE_ITO[k] for k in ("green", "orange", "sky", "purple", "yellow", "black")]
#: Colour and marker of each singularity kind (near-kinds use the same, hollow).
KIND_STYLE = {
    "S1": (OKABE_ITO["vermillion"], "o"),
    "S2": (OKABE_ITO["blue"], "s"),
    "S3": (OKABE_ITO["purple"], "D"),
    "S4": (OKABE_ITO["black"], "X"),
    "P": (OKABE_ITO["sky"], "^"),
    "regular": (OKABE_ITO["green"], "."),
}
#: The colour of the path and of highlighted (singular) chains.
PATH_COLOR = OKABE_ITO["black"]
HIGHLIGHT = OKABE_ITO["vermillion"]
GREY = "#999999"

FORMATS = ("png", "svg", "pdf")
DPI = 100

_RC = {
    "font.size": 9,
    "axes.titlesize": 10,
    "axes.labelsize": 9,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "legend.fontsize": 8,
    "legend.framealpha": 0.85,
    "lines.linewidth": 1.4,
    "figure.dpi": DPI,
    "savefig.dpi": DPI,
    "svg.hashsalt": "sccli",  # fixed ids in SVG files: the same figure gives the same bytes
}

#: Metadata that would make two renderings of one figure differ (creation dates) is left out.
REPRODUCIBLE = {"svg": {"Date": None}, "pdf": {"CreationDate": None, "ModDate": None}}


def pyplot():
    """``matplotlib.pyplot`` on the Agg backend with the package style applied."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    plt.rcParams.update(_RC)
    plt.rcParams["axes.prop_cycle"] = matplotlib.cycler(color=CYCLE)
    return plt


def new_figure(nrows: int = 1, ncols: int = 1, size=(6.4, 4.8), **kw):
    """A figure and its axes (always a 2-D array of axes, ``squeeze=False``).

    ``size`` is in inches; at :data:`DPI` the saved PNG is ``size * DPI`` pixels.
    """
    plt = pyplot()
    fig, axes = plt.subplots(nrows, ncols, figsize=figsize(size), squeeze=False, **kw)
    return fig, axes


def figsize(size) -> tuple:
    """Inches that render to whole pixels at :data:`DPI` in every matplotlib version.

    ``4.6 * 100`` is ``459.99999999999994`` in floating point: older matplotlib truncates
    that to 459 px, newer rounds to 460. A quarter pixel more makes both give 460.
    """
    return tuple((round(v * DPI) + 0.25) / DPI for v in size)


def kind_style(kind: str, near: bool = False) -> dict:
    """Keyword arguments for ``ax.plot``/``scatter`` marking an event of ``kind``."""
    color, marker = KIND_STYLE.get(kind, KIND_STYLE["S4"])
    face = "none" if near else color
    return {
        "color": color,
        "marker": marker,
        "markerfacecolor": face,
        "markeredgecolor": color,
        "linestyle": "none",
        "markersize": 8,
    }


#: Legend text of each kind's marker (hollow markers are the near-kinds).
KIND_LEGEND = {"P": "P (platform singularity)"}


def event_label(event) -> str:
    """``S1 (chain 1)``, ``near-S2`` ...: how an event is written on a figure."""
    kind = _get(event, "kind")
    near = bool(_get(event, "near", False))
    chains = list(_get(event, "chains", ()) or ())
    label = f"near-{kind}" if near else str(kind)
    if chains and kind != "S2":
        label += " (chain " + ", ".join(map(str, chains)) + ")"
    return label


def _get(event, key, default=None):
    if isinstance(event, dict):
        return event.get(key, default)
    return getattr(event, key, default)


def drawable(mechanism) -> bool:
    """The mechanism has legs with geometry to draw (equation mechanisms have none)."""
    return hasattr(getattr(mechanism, "legs", None), "segments")


def workspace_axes(ax, limits) -> None:
    """Limits, metre labels and true aspect for a planar (2 limits) or 3-D (3 limits) view."""
    dim = len(limits)
    for k, setter in enumerate((ax.set_xlim, ax.set_ylim, getattr(ax, "set_zlim", None))[:dim]):
        setter(*limits[k])
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    if dim == 2:
        ax.set_aspect("equal")
    else:
        ax.set_zlabel("z (m)")
        ax.set_box_aspect([hi - lo for lo, hi in limits])


def plot_format(path: Path, fmt: str | None = None) -> str:
    """The output format: ``fmt`` if given, else the file's suffix, else PNG."""
    fmt = fmt.lower() if fmt else Path(path).suffix.lower().lstrip(".") or "png"
    if fmt not in FORMATS:
        raise ValueError(
            f"{path}: unknown image format {fmt!r}; expected one of {', '.join(FORMATS)}"
        )
    return fmt


def save_figure(fig, path, fmt: str | None = None) -> Path:
    """Render ``fig`` to ``path`` atomically (temp file + rename) and close it.

    The figure is rendered to memory first, so a failure never leaves a partial file; no
    date is embedded, so the same figure always gives the same bytes.
    """
    plt = pyplot()
    path = Path(path)
    fmt = plot_format(path, fmt)
    buffer = io.BytesIO()
    try:
        fig.savefig(buffer, format=fmt, dpi=DPI, metadata=REPRODUCIBLE.get(fmt))
    finally:
        plt.close(fig)
    write_bytes_atomic(path, buffer.getvalue())
    return path


def write_bytes_atomic(path: Path, data: bytes) -> None:
    """Binary twin of :func:`sccli.report.files.write_atomic`."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    from sccli.report.files import temporary_beside

    fd, tmp = temporary_beside(path)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        os.chmod(tmp, public_mode())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def public_mode() -> int:
    """``0o666`` minus the umask: the mode a plain ``open(..., "w")`` would give
    (``mkstemp`` creates files readable by the owner only)."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def title(mechanism, path=None, what: str = "", width: int = 72) -> str:
    """A one-line figure title: what it shows and the mechanism, and the path when the whole
    fits in ``width`` characters (titles never wrap)."""
    name = getattr(mechanism, "name", str(mechanism))
    text = f"{what}: {name}" if what else name
    if path is not None and hasattr(path, "describe"):
        longer = f"{text}, {path.describe()}"
        if len(longer) <= width:
            return longer
    return text


def kind_markers(events) -> list:
    """Legend handles of event markers: one per kind and nearness, in order (a number beside
    a marker names its chain; see :func:`chain_note`)."""
    from matplotlib.lines import Line2D

    handles: dict = {}
    for ev in events:
        kind, near = _get(ev, "kind"), bool(_get(ev, "near", False))
        label = f"near-{kind}" if near else str(kind)
        text = KIND_LEGEND.get(label, label)
        if kind in CHAIN_KINDS:
            text += " (number beside it: chain)"
        handles.setdefault(label, Line2D([], [], label=text, **kind_style(kind, near)))
    return list(handles.values())


#: Kinds whose chains are written beside their markers (the chains that reconfigure).
CHAIN_KINDS = ("S1", "S3", "S4")


def chain_note(ax, event, xy, centre, size: float = 10.0) -> None:
    """Write the event's chain(s) beside its marker at ``xy``, ``size`` points away from
    ``centre`` (the middle of what is drawn), so the number sits off the curve."""
    import numpy as np

    if _get(event, "kind") not in CHAIN_KINDS:
        return
    away = np.asarray(xy, float) - np.asarray(centre, float)
    away = size * away / (float(np.linalg.norm(away)) or 1.0)
    ax.annotate(",".join(map(str, _get(event, "chains", ()))), tuple(xy),
                textcoords="offset points", xytext=tuple(away), ha="center", va="center",
                fontsize=7)  # fmt: skip


def eta_unit(mechanism) -> str:
    """The unit of ``eta_i`` in mathtext: m² for leg models (``eta = (|r|^2 - m^2) / 2``),
    none for equation mechanisms (their constraints carry the user's units)."""
    return "" if getattr(mechanism, "kind", "") == "equations" else "m$^2$"
