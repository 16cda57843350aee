"""A run's samples in chunks, and the figures of a run gathered as its chunks go by.

A long run never holds its whole trajectory: :func:`sccli.motion.track.track_stream` hands
each chunk of :class:`Samples` to a sink (a file writer, or :class:`Collect`, which keeps
them) and folds it into :class:`RunStats`, the summary figures ``scp track`` reports. The
same :class:`RunStats` computes those figures of a whole :class:`~sccli.motion.track.TrackResult`,
so a streamed run and an in-memory one report the same numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

#: Names of the sampled arrays, in the order of ``trajectory.csv``'s columns.
ARRAYS = ("t", "q", "qdot", "eta", "nu", "b")


@dataclass(frozen=True)
class Samples:
    """Consecutive samples of a run.

    Attributes
    ----------
    t : ndarray, shape (m,)
    q, qdot : ndarray, shape (m, n+1)
    eta : ndarray, shape (m, n)
    nu : ndarray, shape (m, n+1)
    b : ndarray, shape (m,)
    """

    t: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    eta: np.ndarray
    nu: np.ndarray
    b: np.ndarray

    def __len__(self) -> int:
        return len(self.t)

    @staticmethod
    def concatenate(parts: list[Samples]) -> Samples:
        return Samples(*(np.concatenate([getattr(p, name) for p in parts]) for name in ARRAYS))


@dataclass(frozen=True)
class Return:
    """The closest return of a run to its start: ``t`` and ``distance``, or both None and
    ``reason`` saying why there is none."""

    t: float | None
    distance: float | None
    reason: str = ""

    def to_dict(self) -> dict:
        if self.t is None:
            return {"t": None, "distance": None, "reason": self.reason}
        return {"t": self.t, "distance": self.distance}


def wrapped(dq: np.ndarray, periods: np.ndarray | None) -> np.ndarray:
    """Differences ``dq`` (shape ``(..., n+1)``) with each periodic coordinate taken modulo
    its period into ``[-P/2, P/2)``."""
    if periods is None:
        return dq
    return _wrap(np.array(dq, dtype=float), periods)


def _wrap(out: np.ndarray, periods) -> np.ndarray:
    """:func:`wrapped` in place on the float array ``out``, column by column (no copies by a
    boolean index; whole rows with a mask were 3x slower)."""
    per = np.asarray(periods, dtype=float)
    for j in np.flatnonzero(np.isfinite(per)):
        column = out[..., j]
        column -= per[j] * np.round(column / per[j])
    return out


#: Fewest columns for which :func:`row_norms` leaves the sum to numpy (which sums longer rows
#: pairwise, in blocks of 8).
PAIRWISE = 8


def row_norms(x: np.ndarray) -> np.ndarray:
    """``np.linalg.norm(x, axis=-1)`` of ``x (m, k)``, the same bits: for fewer than
    :data:`PAIRWISE` columns numpy adds a row's squares in order, as the column sums here do
    (without its per-row loop over a short axis: 5x faster for two columns)."""
    if x.ndim != 2 or not 0 < x.shape[1] < PAIRWISE:
        return np.linalg.norm(x, axis=-1)
    squares = x * x
    total = squares[:, 0].copy()
    for j in range(1, x.shape[1]):
        total += squares[:, j]
    return np.sqrt(total)


@dataclass
class RunStats:
    """Summary figures of a run, updated chunk by chunk (:meth:`update`).

    Attributes
    ----------
    transient : float
        ``|eta|`` from this time on is the tracking error.
    periods : ndarray, shape (n+1,) or None
        Period of each coordinate of ``q`` (``inf``: not periodic), for the closest return.
    samples : int
    t_first, t_end : float
    initial_eta, max_eta, final_eta : float
        ``|eta|`` at the first sample, its maximum, at the last sample.
    max_after : float
        Max ``|eta|`` for ``t >= transient`` (``-inf`` while no sample is that late).
    max_joint_speed, max_sdot : float
        Max ``|thetadot_i|`` over samples and chains; max ``|sdot|``.
    """

    transient: float
    periods: np.ndarray | None = field(default=None, compare=False)
    samples: int = 0
    t_first: float = math.nan
    t_end: float = math.nan
    initial_eta: float = math.nan
    max_eta: float = -math.inf
    final_eta: float = math.nan
    max_after: float = -math.inf
    max_joint_speed: float = -math.inf
    max_sdot: float = -math.inf
    #: The closest return so far, ``(t, distance)``; the first sample after the transient,
    #: and the last two ``(t, distance)`` after it (a minimum needs both neighbours).
    closest: tuple = (None, math.inf)
    t_after: float | None = None
    q_first: np.ndarray | None = field(default=None, compare=False, repr=False)
    tail: tuple = field(default=(np.empty(0), np.empty(0)), compare=False, repr=False)

    def update(self, t: np.ndarray, q: np.ndarray, qdot: np.ndarray, eta: np.ndarray) -> None:
        """Fold in the next samples (arrays as in :class:`Samples`)."""
        if not len(t):
            return
        norm = row_norms(eta)
        if self.samples == 0:
            self.t_first, self.q_first, self.initial_eta = float(t[0]), q[0].copy(), float(norm[0])
        self.samples += len(t)
        self.t_end, self.final_eta = float(t[-1]), float(norm[-1])
        self.max_eta = _max(self.max_eta, norm)
        self.max_joint_speed = _max(self.max_joint_speed, np.abs(qdot[:, 1:]))
        self.max_sdot = _max(self.max_sdot, np.abs(qdot[:, 0]))
        after = np.flatnonzero(t >= self.transient)
        if len(after):
            if after[-1] - after[0] + 1 == len(after):  # sorted times: a slice, no copies
                after = slice(int(after[0]), int(after[-1]) + 1)
            self.max_after = _max(self.max_after, norm[after])
            if self.t_after is None:
                self.t_after = float(t[after][0])
            self._returns(t[after], q[after])

    def _returns(self, t: np.ndarray, q: np.ndarray) -> None:
        """Interior local minima of the distance to the start (after the transient)."""
        dq = q - self.q_first  # a new array: wrapped in place
        dist = row_norms(dq if self.periods is None else _wrap(dq, self.periods))
        t, dist = np.concatenate([self.tail[0], t]), np.concatenate([self.tail[1], dist])
        inner = np.flatnonzero((dist[1:-1] < dist[:-2]) & (dist[1:-1] <= dist[2:])) + 1
        if len(inner):
            k = int(inner[np.argmin(dist[inner])])
            if dist[k] < self.closest[1]:  # strictly closer than an earlier one
                self.closest = (float(t[k]), float(dist[k]))
        self.tail = (t[-2:], dist[-2:])

    @property
    def max_eta_after_transient(self) -> float | None:
        """Max ``|eta|`` for ``t >= transient``; None if the run ended before."""
        return None if self.max_after == -math.inf else self.max_after

    def closest_return(self) -> Return:
        """The closest approach of ``q(t)`` to ``q(0)`` after the transient.

        Distances are Euclidean in ``(s, theta)`` with periodic coordinates (angles of rotary
        actuators, ``s`` on a closed path) compared modulo their period. A return is an
        interior local minimum of the distance after the transient; of several the smallest.
        A distance smallest at the edge of the window (the run moves away for good, or was
        still approaching when it ended) is no return.
        """
        if self.t_after is None:
            return Return(
                None, None, f"the run ended at t = {self.t_end:.4g} s, before the transient"
            )
        if self.closest[0] is None:
            return Return(
                None,
                None,
                f"no return: after t = {self.t_after:.4g} s the distance to the start has no"
                " local minimum (the run does not come back towards its start)",
            )
        return Return(*self.closest)


def _max(running: float, values: np.ndarray) -> float:
    """``max(running, values.max())``, NaN if either is (as numpy's ``max`` of all of them)."""
    top = float(values.max())
    return math.nan if math.isnan(running) or math.isnan(top) else max(running, top)


class Collect:
    """A sink that keeps every chunk; :meth:`samples` joins them."""

    def __init__(self):
        self.parts: list[Samples] = []

    def write(self, samples: Samples) -> None:
        self.parts.append(samples)

    def samples(self) -> Samples:
        return Samples.concatenate(self.parts)
