"""Tracking through a Type B point onto a chosen branch (``run.branch``).

The SC flow ``qdot = b nu`` has a stationary point at a Type B point: a run approaches it
exponentially and never gets past. With ``run.branch`` set to ``continue`` or ``switch`` (or
a list, one choice per encounter) :func:`pass_branches` takes over where ``track`` would
stall:

1. the first sample whose ``nu`` measure is below :data:`PASS_NU` (after the run has come
   down to it) is where the run stops approaching; the Type B point itself is located from
   there (:func:`sccli.curve.events.polish_type_b`) and its branches are found
   (:func:`sccli.branches.local.branch_point`);
2. the half-branch the run arrives along is the one whose tangent points back along the
   last chord; ``continue`` takes the other half of the same branch (the smoothest
   continuation), ``switch`` the half of another branch that turns least;
3. one control period later the state is the point of the chosen half-branch at
   :data:`sccli.branches.local.OFFSET` from the Type B point (on ``eta = 0``): a short step
   along the chosen tangent;
4. the closed-loop SC flow resumes from there with ``b`` multiplied by the sign that makes
   ``b nu`` point away from the point along the chosen half-branch.

No I/O; the integration itself is the caller's (``resume``), so the control loop stays where
it is.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sccli.branches.local import branch_point
from sccli.core import sc
from sccli.curve.events import polish_type_b
from sccli.curve.trace import Curve

#: Choices of ``run.branch``.
CHOICES = ("stall", "continue", "switch")
#: A run whose ``nu`` measure falls below this near a Type B point passes it.
PASS_NU = 1e-3


@dataclass(frozen=True)
class BranchPassage:
    """One passage through a Type B point.

    Attributes
    ----------
    t : float
        Time of the step (from the last sample before it to the first after it).
    choice : str
        ``continue`` or ``switch``.
    kind, structure : str
        Class of the point (``S3``/``S4``) and its branch structure (``crossing``).
    q_point : ndarray, shape (n+1,)
        The located Type B point.
    arrived, taken : tuple (branch, sign)
        Half-branches (1-based branch) the run arrived along and leaves along.
    step : float
        Length of the step in ``(s, theta)`` (plain coordinates).
    eta_before, eta_after : float
        ``|eta|`` at the samples before and after the step.
    step_speed : float
        Largest ``|theta_i|`` change over the step divided by the control period (rad/s).
    modes_before, modes_after : ndarray of int, shape (n,)
    b_sign : int
        Factor applied to ``b`` from the step on.
    note : str
        Set when the choice was not unique (``switch`` with several half-branches turning
        equally little, as at a symmetric point): which one was taken.
    """

    t: float
    choice: str
    kind: str
    structure: str
    q_point: np.ndarray
    arrived: tuple
    taken: tuple
    step: float
    eta_before: float
    eta_after: float
    step_speed: float
    modes_before: np.ndarray
    modes_after: np.ndarray
    b_sign: int
    note: str = ""

    def to_dict(self) -> dict:
        return {
            "t": self.t,
            "choice": self.choice,
            "kind": self.kind,
            "structure": self.structure,
            "s": float(self.q_point[0]),
            "theta": [float(x) for x in self.q_point[1:]],
            "arrived_along": {"branch": self.arrived[0], "sign": self.arrived[1]},
            "taken": {"branch": self.taken[0], "sign": self.taken[1]},
            "step": self.step,
            "eta_before": self.eta_before,
            "eta_after": self.eta_after,
            "step_joint_speed": self.step_speed,
            "modes_before": [int(m) for m in self.modes_before],
            "modes_after": [int(m) for m in self.modes_after],
            "b_sign": self.b_sign,
            "note": self.note,
        }


@dataclass(frozen=True)
class Shifted:
    """The profile ``b`` seen by a resumed integration: ``factor * b(t0 + tau)``."""

    profile: object
    t0: float
    factor: float

    def __call__(self, tau: float) -> float:
        return self.factor * self.profile(self.t0 + tau)

    def describe(self) -> str:
        return f"{self.factor:+g} x ({self.profile.describe()}) from t = {self.t0:g} s"


def pass_index(mechanism, path, q: np.ndarray) -> int | None:
    """First sample where the run, coming down from at least ``10 PASS_NU``, has its ``nu``
    measure below :data:`PASS_NU` (a run just resumed beside a point does not count)."""
    nu = sc.measures(sc.linearize(mechanism, path, q)).nu
    high = np.flatnonzero(nu >= 10 * PASS_NU)
    if not len(high):
        return None
    low = np.flatnonzero((nu < PASS_NU) & (np.arange(len(nu)) > high[0]))
    return int(low[0]) if len(low) else None


#: Two half-branches whose cosines with the incoming direction differ by less than this tie.
TIE = 1e-6


def choose(point, arriving: np.ndarray, choice: str):
    """``(arrived, taken, note)``: half-branches of ``point`` for a run arriving along
    ``arriving`` (scaled direction of motion) and ``choice`` ``continue`` or ``switch``; ``note``
    says so when several half-branches tie for ``switch`` (the lowest branch index is taken)."""
    back = max(point.half, key=lambda h: float(h.tangent_u @ -arriving))
    if choice == "continue":
        taken = next(h for h in point.half if h.branch == back.branch and h.sign != back.sign)
        return back, taken, ""
    others = [h for h in point.half if h.branch != back.branch]
    taken = max(others, key=lambda h: float(h.tangent_u @ arriving))
    best = float(taken.tangent_u @ arriving)
    tied = [h for h in others if float(h.tangent_u @ arriving) > best - TIE]
    note = ""
    if len(tied) > 1:
        taken = min(tied, key=lambda h: (h.branch, -h.sign))
        names = ", ".join(f"{h.branch + 1} ({h.sign:+d})" for h in tied)
        note = (f"switch is not unique here: half-branches {names} turn equally little; took"
                f" the lowest-numbered, branch {taken.branch + 1} ({taken.sign:+d})")  # fmt: skip
    return back, taken, note


def pass_branches(mechanism, path, run, t, q, resume, tol=sc.TOL):
    """Follow ``run.branch`` through every Type B point of the sampled run ``(t, q)``.

    Parameters
    ----------
    mechanism, path
    run : RunSettings
        ``run.branch``: tuple of choices, one per encounter; an encounter beyond the list,
        or a ``stall`` entry, stalls as without passages.
    t, q : ndarray, shapes (N,), (N, n+1)
        The run as integrated without passages.
    resume : callable(q_start, t_start, b_sign) -> (t, q, status, message)
        Integrates the closed loop from ``q_start`` at ``t_start`` to the run's end with
        ``b`` multiplied by ``b_sign``.

    Returns
    -------
    t, q : ndarray
    sign : ndarray, shape (N',)
        The factor on ``b`` at every sample.
    status, message : str or None
        Of the last resumed integration (None when nothing was passed).
    passages : list of BranchPassage
    note : str
        Why the run did not pass a point it met ("" when it passed every one or met none).
    """
    plan = tuple(run.branch)
    sign = np.ones(len(t))
    passages, status, message, note = [], None, None, ""
    curve = Curve(mechanism, path, q[0])
    factor = 1
    while len(passages) < len(plan) and plan[len(passages)] != "stall":
        start = _last_start(t, passages)
        k = pass_index(mechanism, path, q[start:])
        if k is None:
            break
        k += start
        u = polish_type_b(curve, curve.to_u(q[k]), reach=0.05 * curve.length)
        point = branch_point(curve, u, tol)
        if point.kind != "crossing":
            note = f"the Type B point at t = {t[k]:.6g} s is {point.kind}: {point.message}"
            break
        arriving = curve.to_u(q[k]) - curve.to_u(q[k - 1])
        arriving /= max(float(np.linalg.norm(arriving)), 1e-300)
        back, taken, tie = choose(point, arriving, plan[len(passages)])
        if not taken.ok:
            note = (f"the chosen half-branch at t = {t[k]:.6g} s could not be started on the"
                    " curve")  # fmt: skip
            break
        b_now = float(run.b(float(t[k]))) * factor
        factor *= taken.b_sign * (1 if b_now > 0 else -1)
        q_next = curve.to_q(taken.start_u)
        dt = 1.0 / run.rate
        t2, q2, status, message = resume(q_next, float(t[k]) + dt, factor)
        pose = path.gamma(q[k, 0])
        passages.append(BranchPassage(
            float(t[k]), plan[len(passages)], point.point_class.kind, point.kind, point.q,
            (back.branch + 1, back.sign), (taken.branch + 1, taken.sign),
            float(np.linalg.norm(q_next - q[k])),
            float(np.linalg.norm(mechanism.eta(pose, q[k, 1:]))),
            float(np.linalg.norm(mechanism.eta(path.gamma(q_next[0]), q_next[1:]))),
            float(np.abs(q_next[1:] - q[k, 1:]).max() / dt),
            np.asarray(mechanism.modes(pose, q[k, 1:]), dtype=int), taken.modes,
            int(factor), tie,
        ))  # fmt: skip
        t = np.concatenate([t[: k + 1], t2])
        q = np.vstack([q[: k + 1], q2])
        sign = np.concatenate([sign[: k + 1], np.full(len(t2), float(factor))])
    return t, q, sign, status, message, passages, note


def _last_start(t, passages) -> int:
    """First sample after the last passage (a new encounter is searched from there on)."""
    if not passages:
        return 0
    return int(np.searchsorted(t, passages[-1].t, side="right")) + 1


def passage_summary(result, passage: BranchPassage) -> dict:
    """A passage with the run's behaviour through it: ``|eta|`` and joint speeds over the
    transient window ``[t, t + transient]`` after the step (``result``: a TrackResult)."""
    window = (result.t >= passage.t) & (result.t <= passage.t + max(result.transient, 0.0))
    after = result.t > passage.t
    eta = result.eta_norm
    out = passage.to_dict()
    out["max_eta_through"] = float(eta[window].max()) if window.any() else float("nan")
    out["eta_end_of_window"] = float(eta[window][-1]) if window.any() else float("nan")
    speeds = np.abs(result.qdot[window, 1:])
    out["max_joint_speed_through"] = float(np.nanmax(speeds)) if speeds.size else float("nan")
    out["max_eta_after"] = float(eta[after].max()) if after.any() else float("nan")
    return out
