"""SC against resolved rate and DLS on the same path (``scp compare``).

The baselines get the time law a user would command: constant path speed equal to
the SC run's mean ``|sdot|``, reached by a quintic ramp, in the direction the SC run
first moves (towards its first singular point); same duration, rate, gain and
integrator. Each method is then judged by the same rules (:func:`assess`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sccli.core import sc
from sccli.motion.baselines import BASELINES, Limits, TimeLaw, baseline
from sccli.motion.track import TrackResult, track


@dataclass(frozen=True)
class Comparison:
    """SC run, baseline runs and one assessment row per method (SC first)."""

    runs: list[TrackResult]
    rows: list[dict]
    law: TimeLaw
    limits: Limits
    first_s: float | None


def compare(mechanism, path, q0, run, limits=None, tol=sc.TOL, near_tol=sc.NEAR_TOL,
            progress=None) -> Comparison:  # fmt: skip
    """Run SC, then every baseline in :data:`sccli.motion.baselines.BASELINES`, and assess them."""
    limits = limits or Limits()
    parts = 1 + len(BASELINES)

    def part(i):
        return None if progress is None else (lambda x: progress((i + x) / parts))

    sc_run = track(mechanism, path, q0, run, tol, near_tol, part(0))
    first = next((e for e in sc_run.events if e.point.kind == "S1"), None)
    first_s = float(first.q[0]) if first else None
    end = first.t if first else sc_run.t[-1]
    moved = np.interp(end, sc_run.t, sc_run.q[:, 0]) - q0[0]
    law = TimeLaw(
        float(q0[0]),
        float(np.mean(np.abs(sc_run.qdot[:, 0]))),
        min(limits.ramp, run.duration),
        1 if moved >= 0 else -1,
    )
    runs = [sc_run] + [
        baseline(name, mechanism, path, q0, run, law, limits, part(i + 1))
        for i, name in enumerate(BASELINES)
    ]
    rows = [assess(r, limits, first_s, law.sign) for r in runs]
    return Comparison(runs, rows, law, limits, first_s)


def assess(r: TrackResult, limits: Limits, first_s, sign: int) -> dict:
    """One method's facts: speeds, errors, whether it passed the first S1 and how it failed.

    Failures, earliest first: the run's own end (joint speed limit, integration failure,
    Type B stall), the joint speed limit exceeded at a sample, the path left (see
    :func:`_path_left`).
    """
    speeds = np.abs(r.qdot[:, 1:]).max(axis=1)
    peak = r.extra.get("peak", {}).get("speed", 0.0)
    failures = []
    if r.status == "stopped":
        failures.append(("joint speed limit exceeded", r.t[-1], r.message))
    elif r.status in ("failed", "stalled"):
        kind = "integration failure" if r.status == "failed" else "stalled (Type B)"
        failures.append((kind, r.t[-1], r.message))
    over = np.flatnonzero(~(speeds <= limits.joint_speed))
    if len(over):
        k = int(over[0])
        failures.append(("joint speed limit exceeded", r.t[k], f"|thetadot| = {speeds[k]:.4g}"))
    k = _path_left(r, limits.path_tol)
    if k is not None:
        failures.append(("path left", r.t[k], f"|eta| = {r.eta_norm[k]:.3g} > {limits.path_tol:g}"))
    failure = min(failures, key=lambda f: f[1]) if failures else None
    reached = first_s is not None and bool(np.any(sign * (r.q[:, 0] - first_s) >= -1e-9))
    if r.method == "SC":
        reached = first_s is not None
    row = {
        "method": r.method,
        "status": r.status,
        "max_joint_speed": max(float(np.nanmax(speeds)), float(peak)),
        "max_eta": r.max_eta,
        "max_eta_after_transient": r.max_eta_after_transient,
        "passed_first_singular_point": bool(reached and failure is None),
        "failure": None,
    }
    if row["max_eta_after_transient"] is None:
        row["max_eta_after_transient_reason"] = r.after_transient_reason
    passages = r.extra.get("branch_passages", [])
    if passages:  # SC with run.branch: the choice made at each Type B point
        row["branch_passages"] = [{k: p.to_dict()[k] for k in ("t", "choice", "kind", "taken",
                                   "modes_before", "modes_after")} for p in passages]  # fmt: skip
    if failure is None:
        row["failure_reason"] = (
            "none: no joint speed limit exceeded, no integration failure or stall, path kept"
        )
    else:
        kind, t, detail = failure
        s = float(np.interp(t, r.t, r.q[:, 0]))
        row["failure"] = {"kind": kind, "t": float(t), "s": s, "detail": detail}
    return row


def _path_left(r: TrackResult, path_tol: float) -> int | None:
    """First sample where ``|eta| > path_tol`` once the method was on the path.

    On the path means ``|eta| <= path_tol`` at an earlier sample; a run that never gets
    there has left the path at the end of the transient.
    """
    bad = ~(r.eta_norm <= path_tol)
    on = np.flatnonzero(~bad)
    if not len(on):
        after = np.flatnonzero(r.t >= r.transient)
        return int(after[0]) if len(after) else None
    later = np.flatnonzero(bad[on[0] :])
    return int(on[0] + later[0]) if len(later) else None
