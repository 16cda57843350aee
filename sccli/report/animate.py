"""Animations of a run: the mechanism moving along its path, as a GIF (``scp animate``).

Frames are equally spaced in time. While the run passes an event, the event's chains
are highlighted and its kind is written on the frame; a passage lasts as long as the
chain's theta-measure (:func:`sccli.core.sc.measures`) stays below the near tolerance.
The GIF plays in simulated time unless a length is asked for (then it says its speed-up);
frames go to the file as they are drawn (:class:`sccli.report.gif.GifStream`: one frame in
memory, not all), into a temporary file renamed at the end, so a failed run leaves no file.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sccli.core import sc
from sccli.report import style
from sccli.report.figures_mechanism import draw_mechanism, mechanism_limits
from sccli.report.files import temporary_beside


@dataclass
class Animation:
    """What was written.

    Attributes
    ----------
    path : Path
    frames : int
    size : (int, int)
        Width and height in pixels.
    times : ndarray, shape (frames,)
    labels : list of str
        The event text written on each frame ("" when none).
    highlighted : list of tuple of int
        1-based chains highlighted on each frame.
    seconds : float
        How long the GIF plays.
    speed : float
        Simulated seconds per second of playing (1: real time).
    """

    path: Path
    frames: int
    size: tuple
    times: np.ndarray
    labels: list = field(default_factory=list)
    highlighted: list = field(default_factory=list)
    seconds: float = 0.0
    speed: float = 1.0


def frame_times(t, fps: float, frames: int | None = None, duration: float | None = None):
    """Times of the frames: ``frames`` of them, or ``duration * fps``, or one per ``1/fps``
    of run time (the animation then plays in real time)."""
    t0, t1 = float(t[0]), float(t[-1])
    if frames is None:
        frames = int(round((duration if duration else t1 - t0) * fps))
    return np.linspace(t0, t1, max(int(frames), 2))


def playing_time(t, fps: float, frames: int | None = None, duration: float | None = None):
    """How long the GIF plays (s): ``duration``, else ``frames / fps``, else the run's time."""
    if duration:
        return float(duration)
    if frames is not None:
        return frames / fps
    return float(t[-1] - t[0])


def sample(t, q, times) -> np.ndarray:
    """``q`` linearly interpolated at ``times``, shape ``(len(times), n+1)``."""
    return np.stack([np.interp(times, t, q[:, k]) for k in range(q.shape[1])], axis=-1)


def frame_state(mechanism, path, q, events, times, near_tol=sc.NEAR_TOL):
    """Highlighted chains and event labels for each frame.

    ``events`` are dicts or objects with ``kind``, ``t`` (time), ``chains``, ``near``.
    An event is shown (its chains highlighted, its label written) on the frames of its
    *passage*: the contiguous run of frames around its time on which the theta-measure
    of its chains stays below ``near_tol``, and at least the frame nearest its time and
    one frame either side. S2 events (no singular chain) use the ``s`` measure.
    """
    m = sc.measures(sc.linearize(mechanism, path, q))
    hot = [set() for _ in times]
    labels = [[] for _ in times]
    for e in events:
        kind = style._get(e, "kind")
        chains = [int(c) for c in (style._get(e, "chains", ()) or ())] if kind != "S2" else []
        if chains and m.theta_null is None:
            measure = np.min(m.theta[:, [c - 1 for c in chains]], axis=-1)
        elif kind == "S2":
            measure = m.s
        else:
            measure = np.min(m.theta, axis=-1)
        for k in _passage(times, measure, _t(e), near_tol):
            hot[k].update(chains)
            labels[k].append(style.event_label(e))
    return (
        [tuple(sorted(h)) for h in hot],
        [", ".join(dict.fromkeys(text)) for text in labels],
    )


def _passage(times, measure, t_event, near_tol) -> range:
    """Frames of the contiguous run below ``near_tol`` around ``t_event`` (at least 3)."""
    k = int(np.argmin(np.abs(times - t_event)))
    lo = hi = k
    while lo > 0 and measure[lo - 1] < near_tol:
        lo -= 1
    while hi < len(times) - 1 and measure[hi + 1] < near_tol:
        hi += 1
    return range(max(min(lo, k - 1), 0), min(max(hi, k + 1), len(times) - 1) + 1)


def _t(event) -> float:
    return float(style._get(event, "t"))


def animate(
    mechanism,
    path,
    t,
    q,
    out,
    events=(),
    fps=15.0,
    frames=None,
    duration=None,
    progress=None,
    title=None,
    near_tol=sc.NEAR_TOL,
    size=(5.6, 4.6),
):
    """Render the run ``(t, q)`` as a GIF.

    Parameters
    ----------
    t : ndarray, shape (m,)
    q : ndarray, shape (m, n+1)
        Augmented coordinates ``(s, theta)`` along the run.
    out : path-like
        The GIF file.
    events : sequence
        Events passed, each with ``kind``, ``t``, ``chains``, ``near``.
    fps, frames, duration
        Frame rate; number of frames, or length in seconds (default: real time).
    progress : callable(done, total), optional

    Returns
    -------
    Animation
    """
    from sccli.report.gif import GifStream

    plt = style.pyplot()
    t, q = np.asarray(t, float), np.asarray(q, float)
    times = frame_times(t, fps, frames, duration)
    seconds = playing_time(t, fps, frames, duration)
    qs = sample(t, q, times)
    poses = path.gamma(qs[:, 0])
    hot, labels = frame_state(mechanism, path, qs, events, times, near_tol)
    dim = mechanism.legs.dim
    fig = plt.figure(figsize=style.figsize(size), dpi=style.DPI)
    ax = fig.add_subplot(111, projection="3d" if dim == 3 else None)
    limits = mechanism_limits(mechanism, poses, qs[:, 1:])
    trace = np.asarray(path.gamma(q[:, 0]))[:, :dim]
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = temporary_beside(out, ".gif")
    try:
        with os.fdopen(fd, "wb") as handle:
            gif = GifStream(handle, np.linspace(0.0, seconds, len(times) + 1))
            for k in range(len(times)):
                ax.clear()
                _frame(ax, mechanism, poses[k], qs[k, 1:], trace, limits, hot[k])
                ax.set_title(title or style.title(mechanism, path), fontsize=9)
                note = f"t = {times[k]:5.2f} s   s = {qs[k, 0]:+.3f}"
                ax_text(ax, dim, note, labels[k])
                fig.canvas.draw()
                pixels = np.asarray(fig.canvas.buffer_rgba())
                gif.add(pixels)
                if progress:
                    progress(k + 1, len(times))
            gif.close()
        h, w = pixels.shape[:2]
        os.chmod(tmp, style.public_mode())
        os.replace(tmp, out)
    finally:
        Path(tmp).unlink(missing_ok=True)
        plt.close(fig)
    run = float(t[-1] - t[0])
    return Animation(out, len(times), (w, h), times, labels, hot, gif.seconds,
                     run / gif.seconds if gif.seconds else 1.0)  # fmt: skip


def _frame(ax, mechanism, pose, theta, trace, limits, hot):
    dim = len(limits)
    ax.plot(*[trace[:, k] for k in range(dim)], "-", color=style.PATH_COLOR, lw=0.9, alpha=0.7)
    draw_mechanism(ax, mechanism, pose, theta, highlight=hot, labels=True)
    style.workspace_axes(ax, limits)


def ax_text(ax, dim, note, label):
    """Time and the event label in the frame's corner."""
    put = ax.text if dim == 2 else ax.text2D  # 3-D axes place 2-D text with text2D
    font = {"family": "monospace"} if dim == 2 else {}
    put(0.02, 0.97, note, transform=ax.transAxes, va="top", fontsize=8, **font)
    if label:
        put(0.02, 0.90, label, transform=ax.transAxes, va="top", fontsize=10,
            color=style.HIGHLIGHT, weight="bold")  # fmt: skip
