"""What a tracking run returns: :class:`TrackResult` (the samples and their summary),
:class:`TrackRun` (a streamed run: everything but the samples) and :class:`StallPoint` (where a
stalled run stopped). Both results share their summary figures (:class:`_Figures`: status,
errors, joint speeds, closest return), computed by :class:`sccli.motion.samples.RunStats`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from sccli.core import sc
from sccli.motion.passages import Passage
from sccli.motion.samples import Return, RunStats, Samples


class _Figures:
    """The summary figures of a run, from its :class:`RunStats` ``stats``."""

    @property
    def success(self) -> bool:
        """The run finished: its duration is over, or it reached the end of the path."""
        return self.status in ("completed", "path_end")

    @property
    def max_eta(self) -> float:
        return self.stats.max_eta

    @property
    def max_eta_after_transient(self) -> float | None:
        """Max ``|eta|`` for ``t >= transient``; None if the run ended before (see
        :attr:`after_transient_reason`)."""
        return self.stats.max_eta_after_transient

    @property
    def after_transient_reason(self) -> str:
        """Why :attr:`max_eta_after_transient` is None (empty when it is a number)."""
        if self.stats.t_end >= self.transient:
            return ""
        return (
            f"the run ended at t = {self.stats.t_end:.4g} s ({self.status}), before the"
            f" {self.transient:g} s transient was over"
        )

    @property
    def final_eta(self) -> float:
        return self.stats.final_eta

    @property
    def max_joint_speed(self) -> float:
        """Max ``|thetadot_i|`` over samples and chains (rad/s for rotary actuators)."""
        return self.stats.max_joint_speed

    def closest_return(self) -> Return:
        """The closest return to the start after the transient (:meth:`RunStats.closest_return`)."""
        return self.stats.closest_return()


@dataclass(frozen=True)
class TrackResult(_Figures):
    """A sampled tracking run (SC or a baseline).

    Attributes
    ----------
    method : str
    t : ndarray, shape (N,)
    q, qdot : ndarray, shape (N, n+1)
        ``(s, theta)`` and its rate at the samples.
    eta : ndarray, shape (N, n)
    nu : ndarray, shape (N, n+1)
    b : ndarray, shape (N,)
        The commanded scale factor (SC) or path speed (baselines).
    status, message : str
        ``completed``, ``path_end`` (``s`` reached an end of the path's ``s_range`` before
        the duration was over), ``stalled`` (Type B) or ``failed``.
    events : list of Passage
        Singular points passed, in time order.
    transient : float
        ``|eta|`` from this time on is the tracking error.
    extra : dict
        Method-specific facts (e.g. a baseline's failure).
    periods : ndarray, shape (n+1,) or None
        Period of each coordinate of ``q`` (the path's period in ``s``, ``2 pi`` for angles,
        ``inf`` otherwise); ``None``: none is periodic.
    stall : StallPoint or None
        Where a ``stalled`` run stopped: the located Type B point.
    """

    method: str
    t: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    eta: np.ndarray
    nu: np.ndarray
    b: np.ndarray
    status: str
    message: str
    events: list[Passage]
    transient: float
    extra: dict = field(default_factory=dict)
    periods: np.ndarray | None = None
    stall: StallPoint | None = None

    @classmethod
    def join(cls, run: TrackRun, got: Samples) -> TrackResult:
        """The result of a streamed ``run`` whose samples ``got`` were kept."""
        return cls(run.method, got.t, got.q, got.qdot, got.eta, got.nu, got.b, run.status,
                   run.message, run.events, run.transient, run.extra, periods=run.periods,
                   stall=run.stall)  # fmt: skip

    @cached_property
    def stats(self) -> RunStats:
        """The run's summary figures (the same as a streamed run gathers)."""
        stats = RunStats(self.transient, self.periods)
        stats.update(self.t, self.q, self.qdot, self.eta)
        return stats

    @property
    def eta_norm(self) -> np.ndarray:
        return np.linalg.norm(self.eta, axis=1)


@dataclass(frozen=True)
class TrackRun(_Figures):
    """A run streamed to a sink (:func:`track_stream`): everything but the samples.

    Attributes
    ----------
    method, status, message, events, transient, periods, stall
        As :class:`TrackResult`.
    stats : RunStats
        The summary figures, gathered chunk by chunk.
    """

    method: str
    status: str
    message: str
    events: list[Passage]
    transient: float
    stats: RunStats
    periods: np.ndarray | None = None
    stall: StallPoint | None = None
    extra: dict = field(default_factory=dict)


@dataclass(frozen=True)
class StallPoint:
    """The Type B point a stalled run approaches: ``q`` (shape ``(n+1,)``) and its class."""

    q: np.ndarray
    point: sc.PointClass

    def to_dict(self) -> dict:
        return sc.point_fields(self.point, self.q)
