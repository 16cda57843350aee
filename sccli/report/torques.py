"""Torque outputs of ``scp track --dynamics``: CSV columns, the summary block, a table, checks.

``trajectory.csv`` gains ``tau_1..tau_n`` (N m for rotary actuators, N for prismatic ones;
motor effort on the arm, positive along increasing ``theta_i``) and ``power_1..power_n``
(``tau_i thetadot_i``, W). ``summary.json`` gains a ``dynamics`` object: per actuator the peak
``|tau|`` with its time, place and nearest event, the RMS, the energy balance, and a verdict
for every event (:mod:`sccli.dynamics.verdict`).
"""

from __future__ import annotations

import numpy as np
from rich.markup import escape
from rich.table import Table

#: An event within this fraction of the run's duration of a peak is named with it.
NEAR_EVENT = 0.01


def torque_columns(n: int) -> list[str]:
    return [f"tau_{i}" for i in range(1, n + 1)] + [f"power_{i}" for i in range(1, n + 1)]


def torque_data(torques) -> np.ndarray:
    """The CSV block, shape ``(N, 2n)``: ``tau`` then ``power``."""
    return np.column_stack([torques.tau, torques.power])


def unit(mechanism) -> str:
    return "N" if mechanism.kind == "prismatic" else "N m"


def _integral(y, x) -> float:
    """Simpson's rule on the samples (error O(h^4) for the smooth power of a run)."""
    from scipy.integrate import simpson

    return float(simpson(y, x=x))


def energy_balance(torques) -> dict:
    """Work of the actuators against the change of energy (Simpson's rule on the samples)."""
    t = torques.t
    work = _integral(torques.power.sum(axis=1), t)
    external = _integral(torques.external_power, t)
    drift = _integral(torques.drift_power, t)
    change = float(torques.energy[-1] - torques.energy[0])
    scale = _integral(np.abs(torques.power).sum(axis=1), t) or 1.0
    return {
        "actuator_work": work,
        "energy_change": change,
        "external_work": external,
        "constraint_error_work": drift,
        "relative_residual": abs(work - (change - external - drift)) / scale,
    }


def dynamics_summary(mechanism, path, result, torques, verdicts) -> dict:
    """The ``dynamics`` object of ``summary.json``."""
    t, tau = torques.t, torques.tau
    span = float(t[-1] - t[0]) or 1.0
    peaks = []
    for i in range(tau.shape[1]):
        finite = np.isfinite(tau[:, i])
        if not finite.any():  # e.g. a run that stalled at its first sample
            peaks.append({"actuator": i + 1, "value": None, "t": None, "s": None, "pose": None,
                          "event": None})  # fmt: skip
            continue
        k = int(np.argmax(np.where(finite, np.abs(tau[:, i]), -1.0)))
        near = [e for e in verdicts if abs(e.t - t[k]) <= NEAR_EVENT * span]
        peaks.append({
            "actuator": i + 1,
            "value": float(tau[k, i]),
            "t": float(t[k]),
            "s": float(result.q[k, 0]),
            "pose": np.asarray(path.gamma(result.q[k, 0])).tolist(),
            "event": near[0].label if near else None,
        })  # fmt: skip
    balance = energy_balance(torques)
    steps = result.extra.get("branch_passages", []) if hasattr(result, "extra") else []
    if steps:  # run.branch steps over a Type B point: no motion there, the samples jump
        balance["note"] = (
            f"the run steps over {len(steps)} Type B point(s) (run.branch); the quadrature"
            " spans those jumps, so the balance holds only between them"
        )
    return {
        "unit": unit(mechanism),
        "sign": "motor effort on the arm, positive along increasing theta_i",
        "peak": peaks,
        "rms": np.sqrt(np.nanmean(tau**2, axis=0)).tolist(),
        "peak_static": np.nanmax(np.abs(torques.static), axis=0).tolist(),
        "energy_balance": balance,
        "events": [v.to_dict() for v in verdicts],
    }


def compute(scenario, run, result, tol):
    """``(torques, verdicts, summary block)`` of a tracked run of ``scenario``."""
    from sccli.dynamics import torques as tq
    from sccli.dynamics.verdict import verdicts as judge_all

    mech, path, model = scenario.mechanism, scenario.path, scenario.dynamics
    torques = tq.along(mech, path, model, run, result)
    verdicts = judge_all(mech, path, model, run, result, tol)
    return torques, verdicts, dynamics_summary(mech, path, result, torques, verdicts)


def over_limit(dynamics: dict, limits: np.ndarray) -> str | None:
    """The first actuator whose peak exceeds its limit, as a message; None when all hold."""
    for peak, limit in zip(dynamics["peak"], limits, strict=True):
        if peak["value"] is not None and abs(peak["value"]) > limit:
            where = f" at {peak['event']}" if peak["event"] else ""
            return (
                f"actuator {peak['actuator']} needs |tau| = {abs(peak['value']):.4g}"
                f" {dynamics['unit']} > --max-torque {limit:g} at t = {peak['t']:.6g} s"
                f" (s = {peak['s']:.6g}){where}"
            )
    return None


def torque_table(dynamics: dict) -> Table:
    u = dynamics["unit"]
    table = Table(title=f"actuator efforts ({u})", title_justify="left",
                  caption=escape(dynamics["sign"]))  # fmt: skip
    for col in ("actuator", "peak", "at t (s)", "event", "RMS", "peak static"):
        table.add_column(col, justify="right")
    for p, rms, st in zip(dynamics["peak"], dynamics["rms"], dynamics["peak_static"], strict=True):
        if p["value"] is None:
            table.add_row(str(p["actuator"]), "-", "-", "-", "-", "-")
            continue
        table.add_row(str(p["actuator"]), f"{p['value']:.4g}", f"{p['t']:.4f}",
                      escape(p["event"] or "-"), f"{rms:.4g}", f"{st:.4g}")  # fmt: skip
    return table


def verdict_table(dynamics: dict) -> Table:
    table = Table(title="what each passage demands (summary.json: dynamics.events)",
                  title_justify="left")  # fmt: skip
    for col in ("t (s)", "event", "max |tau|", "platform measure", "feasible", "verdict"):
        table.add_column(col, justify="right" if col != "verdict" else "left", overflow="fold")
    for e in dynamics["events"]:
        table.add_row(f"{e['t']:.6f}", e["label"], f"{max(abs(x) for x in e['tau']):.4g}",
                      f"{e['platform_measure']:.3g}",
                      "[green]yes[/]" if e["feasible"] else "[red]no[/]",
                      escape(e["short"]))  # fmt: skip
    return table
