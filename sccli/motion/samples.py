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


@dataclass
class RunStats:
    """Summary figures of a run, updated chunk by chunk (:meth:`update`).

    Attributes
    ----------
    transient : float
        ``|eta|`` from this time on is the tracking error.
    samples : int
    t_first, t_end : float
    q_first : ndarray, shape (n+1,) or None
    initial_eta, max_eta, final_eta : float
        ``|eta|`` at the first sample, its maximum, at the last sample.
    max_after : float
        Max ``|eta|`` for ``t >= transient`` (``-inf`` while no sample is that late).
    max_joint_speed, max_sdot : float
        Max ``|thetadot_i|`` over samples and chains; max ``|sdot|``.
    closest : tuple of float
        ``(t, |q(t) - q(0)|)`` at the closest approach to the start after the transient.
    """

    transient: float
    samples: int = 0
    t_first: float = math.nan
    t_end: float = math.nan
    q_first: np.ndarray | None = field(default=None, compare=False)
    initial_eta: float = math.nan
    max_eta: float = -math.inf
    final_eta: float = math.nan
    max_after: float = -math.inf
    max_joint_speed: float = -math.inf
    max_sdot: float = -math.inf
    closest: tuple = field(default=(math.nan, math.nan))

    def update(self, t: np.ndarray, q: np.ndarray, qdot: np.ndarray, eta: np.ndarray) -> None:
        """Fold in the next samples (arrays as in :class:`Samples`)."""
        if not len(t):
            return
        norm = np.linalg.norm(eta, axis=1)
        if self.samples == 0:
            self.t_first, self.q_first, self.initial_eta = float(t[0]), q[0].copy(), float(norm[0])
        self.samples += len(t)
        self.t_end, self.final_eta = float(t[-1]), float(norm[-1])
        self.max_eta = _max(self.max_eta, norm)
        self.max_joint_speed = _max(self.max_joint_speed, np.abs(qdot[:, 1:]))
        self.max_sdot = _max(self.max_sdot, np.abs(qdot[:, 0]))
        after = np.flatnonzero(t >= self.transient)
        if len(after):
            self.max_after = _max(self.max_after, norm[after])
            dist = np.linalg.norm(q[after] - self.q_first, axis=1)
            k = int(np.argmin(dist))
            if not dist[k] >= self.closest[1]:  # strictly closer, or the first one
                self.closest = (float(t[after[k]]), float(dist[k]))

    @property
    def max_eta_after_transient(self) -> float:
        """Max ``|eta|`` for ``t >= transient`` (the last sample's if the run was shorter)."""
        return self.final_eta if self.max_after == -math.inf else self.max_after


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
