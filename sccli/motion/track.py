"""Closed-loop singularity-consistent tracking along a path (paper section 5, eq. 19).

:func:`track` integrates ``qdot = -J^+ Lambda eta + b(t) nu(q)`` (see
:mod:`sccli.motion.controller`) from a start ``q0`` that may lie off the path-induced curve,
samples it at the control rate, finds the singular points passed
(:mod:`sccli.motion.passages`) and returns a :class:`TrackResult` with a status, like
``scipy.integrate.solve_ivp``:

* ``completed`` - the run reached its duration;
* ``stalled`` - it met a Type B point (S3/S4, ``nu = 0``), where ``qdot = b nu`` has a
  stationary point; the trajectory ends there, and the point itself is located as
  ``classify`` locates it (Gauss-Newton on ``[eta; nu] = 0`` from the last sample) and
  classified there, so both commands name it alike;
* ``failed`` - the integration could not go on (non-finite state, ``s`` left the
  path's ``s_range``); ``message`` says why and where.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass, field

import numpy as np

from sccli.core import sc
from sccli.core.text import vector
from sccli.curve.events import polish_type_b
from sccli.curve.trace import Curve
from sccli.kernels.batched import profile_values
from sccli.kernels.integrate import compiled_rk4
from sccli.motion.controller import sc_field, sc_rate
from sccli.motion.integrate import INTEGRATORS
from sccli.motion.kernels import point_kernel
from sccli.motion.passages import Passage, find_passages


@dataclass(frozen=True)
class TrackResult:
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

    @property
    def success(self) -> bool:
        """The run finished: its duration is over, or it reached the end of the path."""
        return self.status in ("completed", "path_end")

    @property
    def eta_norm(self) -> np.ndarray:
        return np.linalg.norm(self.eta, axis=1)

    @property
    def max_eta(self) -> float:
        return float(self.eta_norm.max())

    @property
    def max_eta_after_transient(self) -> float | None:
        """Max ``|eta|`` for ``t >= transient``; None if the run ended before (see
        :attr:`after_transient_reason`)."""
        after = self.t >= self.transient
        return float(self.eta_norm[after].max()) if after.any() else None

    @property
    def after_transient_reason(self) -> str:
        """Why :attr:`max_eta_after_transient` is None (empty when it is a number)."""
        if self.t[-1] >= self.transient:
            return ""
        return (
            f"the run ended at t = {self.t[-1]:.4g} s ({self.status}), before the"
            f" {self.transient:g} s transient was over"
        )

    @property
    def final_eta(self) -> float:
        return float(self.eta_norm[-1])

    @property
    def max_joint_speed(self) -> float:
        """Max ``|thetadot_i|`` over samples and chains (rad/s for rotary actuators)."""
        return float(np.abs(self.qdot[:, 1:]).max())

    def closest_return(self) -> Return:
        """The closest return to the start after the transient (:func:`closest_return`)."""
        return closest_return(self.t, self.q, self.transient, self.periods)


@dataclass(frozen=True)
class StallPoint:
    """The Type B point a stalled run approaches: ``q`` (shape ``(n+1,)``) and its class."""

    q: np.ndarray
    point: sc.PointClass

    def to_dict(self) -> dict:
        p = self.point
        return {
            "kind": p.kind,
            "label": p.label,
            "relation": p.relation,
            "near": p.near,
            "s": float(self.q[0]),
            "theta": self.q[1:].tolist(),
            "chains": list(p.chains),
            "measure": p.measure,
        }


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
    per = np.asarray(periods, dtype=float)
    finite = np.isfinite(per)
    out = np.array(dq, dtype=float)
    out[..., finite] -= per[finite] * np.round(out[..., finite] / per[finite])
    return out


def closest_return(t, q, transient: float, periods=None) -> Return:
    """The closest approach of ``q(t)`` to ``q(0)`` after ``transient``.

    Distances are Euclidean in ``(s, theta)`` with periodic coordinates (angles of rotary
    actuators, ``s`` on a closed path) compared modulo their period. A return is an interior
    local minimum of the distance after the transient; of several the smallest. A distance
    smallest at the edge of the window (the run moves away for good, or was still
    approaching when it ended) is no return.
    """
    after = np.flatnonzero(t >= transient)
    if not len(after):
        return Return(None, None, f"the run ended at t = {t[-1]:.4g} s, before the transient")
    dist = np.linalg.norm(wrapped(q[after] - q[0], periods), axis=1)
    inner = np.flatnonzero((dist[1:-1] < dist[:-2]) & (dist[1:-1] <= dist[2:])) + 1
    if not len(inner):
        return Return(
            None,
            None,
            f"no return: after t = {t[after[0]]:.4g} s the distance to the start has no"
            " local minimum (the run does not come back towards its start)",
        )
    k = int(inner[np.argmin(dist[inner])])
    return Return(float(t[after[k]]), float(dist[k]))


def periods_of(mechanism, path) -> np.ndarray:
    """Period of each augmented coordinate: the path's in ``s``, ``2 pi`` for angles."""
    theta = 2 * np.pi if mechanism.periodic else np.inf
    return np.array([getattr(path, "period", np.inf)] + [theta] * mechanism.n)


def track(mechanism, path, q0, run, tol=sc.TOL, near_tol=sc.NEAR_TOL, progress=None, fast=True):
    """Simulate SC tracking (eq. 19) from ``q0`` with the settings ``run``.

    Parameters
    ----------
    mechanism, path
        A :class:`~sccli.mechanisms.Mechanism` and a path of :mod:`sccli.core.paths`.
    q0 : array_like, shape (n+1,)
        Start ``(s, theta)``; may lie off ``eta = 0``.
    run : sccli.spec.run.RunSettings
    tol, near_tol : float
        Classification tolerances for the events (see :mod:`sccli.core.sc`).
    progress : callable(fraction) or None
    fast : bool
        Use the compiled RK4 of :mod:`sccli.kernels` where it covers the mechanism and wins,
        else a float kernel from :data:`sccli.motion.kernels.KERNELS` when one fits.

    Returns
    -------
    TrackResult
    """
    kernel = point_kernel(mechanism, path, fast)  # also what a branch passage resumes with
    integrate = INTEGRATORS[run.integrator]
    sol = compiled_rk4(mechanism, path, q0, run, _range_stop(path), progress) if fast else None
    if sol is None:
        f = sc_field(kernel, run.b, run.gain, run.normalize, mechanism.diagonal)
        sol = integrate(
            f, q0, run.duration, run.rate, _range_stop(path), progress, rtol=run.rtol, atol=run.atol
        )
    # "stopped" is the s_range stop: the path ends there, which ends the run normally
    status = {"completed": "completed", "stopped": "path_end"}.get(sol.status, "failed")
    t, q, message = sol.t, sol.q, sol.message
    if status == "failed":
        message += FAILED_HINT
    sign, passages, note = np.ones(len(t)), [], ""
    if any(c != "stall" for c in getattr(run, "branch", ("stall",))):
        from sccli.branches.passage import pass_branches

        resume = _resumer(kernel, path, run, integrate, mechanism.diagonal)
        t, q, sign, end, text, passages, note = pass_branches(mechanism, path, run, t, q, resume,
                                                              tol)  # fmt: skip
        if end is not None:
            status, message = end, text
    lin = sc.linearize(mechanism, path, q)
    k = _stall(lin, tol, near_tol)
    stall = None
    if k is not None:
        t, q, sign = t[: k + 1], q[: k + 1], sign[: k + 1]
        lin = sc.linearize(mechanism, path, q)
        stall = stall_point(mechanism, path, q[-1], tol, near_tol)
        status = "stalled"
        p = stall.point
        message = (
            f"stalled at a Type B point ({p.label}, chains {list(p.chains)}) at"
            f" s = {stall.q[0]:.6g}, theta = {vector(stall.q[1:])}, approached by"
            f" t = {t[-1]:.6g} s: nu -> 0, qdot = b nu has a stationary point"
        ) + (f"; {note}" if note else "")
    b = profile_values(run.b, t)
    if b is None:
        b = np.array([run.b(float(x)) for x in t])
    b = b * sign
    qdot = _record_rate(lin, b, run.gain, run.normalize)
    events = find_passages(mechanism, path, t, q, qdot, tol, near_tol)
    if passages:  # a branch passage is one step, not motion: what interpolation sees inside
        # it (an S1 where a chain's mode flips across the step) is the passage itself
        steps = [(p.t, p.t + 1.0 / run.rate) for p in passages]
        events = [e for e in events if not any(a < e.t < b for a, b in steps)]
    extra = {"branch_passages": passages} if passages else {}
    return TrackResult(
        "SC", t, q, qdot, lin.eta, lin.nu(), b, status, message, events, run.transient,
        extra, periods=periods_of(mechanism, path), stall=stall,
    )  # fmt: skip


def stall_point(mechanism, path, q_end, tol, near_tol) -> StallPoint:
    """The Type B point a run stalled towards, located from its last sample ``q_end`` as
    ``classify`` locates one (:func:`sccli.curve.events.polish_type_b`) and classified at
    the located point; the last sample itself if the refinement does not converge."""
    curve = Curve(mechanism, path, q_end)
    u = polish_type_b(curve, curve.to_u(q_end), reach=0.1 * curve.length, iters=30)
    q = curve.to_q(u)
    return StallPoint(q, sc.classify_point(sc.linearize(mechanism, path, q), tol, near_tol))


def _resumer(kernel, path, run, integrate, diagonal):
    """``resume(q_start, t_start, factor)`` for :func:`sccli.branches.passage.pass_branches`:
    the same closed loop from ``q_start`` at ``t_start`` to the end, ``b`` times ``factor``."""
    from sccli.branches.passage import Shifted

    def resume(q_start, t_start, factor):
        rest = run.duration - t_start
        if rest <= 0:
            return np.zeros(0), np.zeros((0, len(q_start))), "completed", "the run's end"
        f = sc_field(kernel, Shifted(run.b, t_start, factor), run.gain, run.normalize, diagonal)
        sol = integrate(f, q_start, rest, run.rate, _range_stop(path), None, rtol=run.rtol,
                        atol=run.atol)  # fmt: skip
        status = {"completed": "completed", "stopped": "path_end"}.get(sol.status, "failed")
        return t_start + sol.t, sol.q, status, sol.message

    return resume


#: Added to the message of a run whose integration broke down.
FAILED_HINT = (
    "; |nu| sets the speed (qdot = b nu), so a large b or a large mechanism can make the"
    " motion explode: try a smaller b, run.normalize: true (then b is the speed along the"
    " curve), or a smaller gain"
)

#: A run ending with ``|nu|`` below this fraction of its largest value has slowed to a stop.
STALL_RATIO = 1e-2


def _stall(lin: sc.Linearization, tol: float, near_tol: float) -> int | None:
    """Sample index where the run stalls at a Type B point, or None.

    Stalled: the scale-free ``nu`` measure drops below ``tol`` (the point is reached), or
    the run ends near a Type B point (classified S3/S4 with ``near_tol``) with ``|nu|``
    below :data:`STALL_RATIO` of its largest value along the run: ``qdot = b nu`` decays
    towards the stationary point, which the flow approaches without reaching it.
    """
    low = np.flatnonzero(sc.measures(lin).nu < tol)
    if len(low):
        return int(low[0])
    norm = np.linalg.norm(lin.nu(), axis=-1)
    if norm[-1] < STALL_RATIO * norm.max():
        end = sc.classify_point(_take(lin, len(norm) - 1), tol, near_tol)
        if end.kind in ("S3", "S4"):
            return len(norm) - 1
    return None


def _record_rate(lin, b, gain, normalize) -> np.ndarray:
    """Eq. 19 at every sample (batched); NaN where ``nu = 0`` exactly."""
    try:
        with np.errstate(all="ignore"):
            return sc_rate(lin, b, gain, normalize)
    except np.linalg.LinAlgError:
        out = np.full(lin.q.shape, np.nan)
        for k in range(len(b)):
            with contextlib.suppress(np.linalg.LinAlgError):
                out[k] = sc_rate(_take(lin, k), b[k], gain, normalize)
        return out


def _take(lin: sc.Linearization, k: int) -> sc.Linearization:
    return sc.Linearization(
        lin.q[k], lin.eta[k], lin.j_s[k], lin.d_theta[k], lin.d_pose[k], lin.tangent[k],
        lin.diagonal, lin.twist_weights, lin.actuator_scale,
    )  # fmt: skip


def _range_stop(path):
    """A ``stop`` callback that ends the run when ``s`` leaves ``path.s_range``."""
    lo, hi = path.s_range
    if not (np.isfinite(lo) or np.isfinite(hi)):
        return None

    def stop(t, q, qdot):
        if not lo <= q[0] <= hi:
            return f"s = {q[0]:.6g} left the path's s_range [{lo:g}, {hi:g}] at t = {t:.6g} s"
        return None

    stop.bounds = (lo, hi)
    return stop
