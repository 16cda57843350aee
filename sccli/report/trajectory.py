"""Outputs of ``scp track`` and ``scp compare``: ``trajectory.csv``, ``summary.json``, tables.

``trajectory.csv`` (DESIGN section 6): a header row, then one row per sample with the
columns ``t, s, theta_1..theta_n, sdot, thetadot_1..thetadot_n, eta_1..eta_n,
nu_0..nu_n, b``. ``summary.json`` has ``"schema": "sccli.track/1"``. Both are written
atomically (temporary file and rename), the CSV first.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
from rich.console import Group
from rich.markup import escape
from rich.table import Table

from sccli.report.files import to_json, write_set

TRACK_SCHEMA = "sccli.track/1"
COMPARE_SCHEMA = "sccli.compare/1"


def csv_columns(n: int) -> list[str]:
    """Column names of ``trajectory.csv`` for ``n`` chains."""
    chain = range(1, n + 1)
    return (
        ["t", "s"]
        + [f"theta_{i}" for i in chain]
        + ["sdot"]
        + [f"thetadot_{i}" for i in chain]
        + [f"eta_{i}" for i in chain]
        + [f"nu_{k}" for k in range(n + 1)]
        + ["b"]
    )


def trajectory_csv(result) -> str:
    """The CSV text of a :class:`~sccli.motion.track.TrackResult`."""
    n = result.eta.shape[1]
    data = np.column_stack([result.t, result.q, result.qdot, result.eta, result.nu, result.b])
    buffer = io.StringIO()
    np.savetxt(buffer, data, fmt="%.15g", delimiter=",", header=",".join(csv_columns(n)),
               comments="")  # fmt: skip
    return buffer.getvalue()


def track_summary(result, scenario, settings) -> dict:
    """The ``summary.json`` object. Every null carries its reason in the same object."""
    eta = {
        "initial": float(result.eta_norm[0]),
        "max": result.max_eta,
        "max_after_transient": result.max_eta_after_transient,
        "final": result.final_eta,
        "transient": result.transient,
    }
    if eta["max_after_transient"] is None:
        eta["max_after_transient_reason"] = result.after_transient_reason
    summary = {
        "schema": TRACK_SCHEMA,
        "scenario": scenario.name,
        "mechanism": scenario.mechanism.name,
        "path": scenario.path.describe(),
        "start": scenario.start_note,
        "settings": settings.to_dict(),
        "status": result.status,
        "message": result.message,
        "samples": len(result.t),
        "t_end": float(result.t[-1]),
        "events": [e.to_dict() for e in result.events],
        "eta": eta,
        "max_joint_speed": result.max_joint_speed,
        "max_sdot": float(np.abs(result.qdot[:, 0]).max()),
        "closest_return_to_start": result.closest_return().to_dict(),
    }
    if result.stall is not None:
        summary["stall"] = result.stall.to_dict()
    return summary


def write_track(out: Path, result, summary: dict) -> list[Path]:
    """Write ``trajectory.csv`` and ``summary.json`` into ``out`` as one set; returns the paths."""
    out = Path(out)
    paths = [out / "trajectory.csv", out / "summary.json"]
    write_set({paths[0]: trajectory_csv(result), paths[1]: to_json(summary)})
    return paths


def track_tables(summary: dict):
    """Rich renderable: the run's figures and the singular points passed."""
    eta = summary["eta"]
    head = Table(title=f"{escape(summary['scenario'])}: SC tracking", title_justify="left",
                 caption=escape(summary["path"]))  # fmt: skip
    head.add_column("quantity")
    head.add_column("value", justify="right", overflow="fold")
    status = summary["status"]
    style = {"completed": "green", "path_end": "green", "stalled": "yellow"}.get(status, "red")
    head.add_row("status", f"[{style}]{status}[/]")
    if status != "completed":
        head.add_row("message", escape(summary["message"]))
    s = summary["settings"]
    head.add_row("simulated", f"{summary['t_end']:g} s, {summary['samples']} samples")
    head.add_row("integrator", f"{s['integrator']} at {s['rate']:g} Hz")
    head.add_row("b(t)", escape(s["b"]))
    head.add_row("|eta| initial / max", f"{eta['initial']:.3g} / {eta['max']:.3g}")
    after = eta["max_after_transient"]
    head.add_row(
        f"max |eta| after {eta['transient']:g} s",
        f"{after:.3g}" if after is not None else f"none: {eta['max_after_transient_reason']}",
    )
    head.add_row("final |eta|", f"{eta['final']:.3g}")
    head.add_row("max |thetadot|", f"{summary['max_joint_speed']:.4g}")
    head.add_row("max |sdot|", f"{summary['max_sdot']:.4g}")
    back = summary["closest_return_to_start"]
    if back["t"] is None:
        head.add_row("closest return to start", escape(back["reason"]))
    else:
        head.add_row(
            "closest return to start", f"t = {back['t']:.4g} s, |dq| = {back['distance']:.3g}"
        )
    events = Table(title="singular points passed", title_justify="left")
    for col in ("t (s)", "kind", "s", "chains", "sdot", "max |thetadot|", "measure"):
        events.add_column(col, justify="right", overflow="fold")
    for e in summary["events"]:
        events.add_row(
            f"{e['t']:.6f}",
            e["label"],
            f"{e['s']:.6f}",
            ", ".join(map(str, e["chains"])),
            f"{e['sdot']:.2e}",
            f"{max(abs(x) for x in e['thetadot']):.4g}",
            f"{e['measure']:.2e}",
        )
    return Group(head, events) if summary["events"] else head


def compare_dict(comparison, scenario) -> dict:
    law, lim = comparison.law, comparison.limits
    data = {
        "schema": COMPARE_SCHEMA,
        "scenario": scenario.name,
        "first_singular_s": comparison.first_s,
        "time_law": {"speed": law.speed, "ramp": law.ramp, "direction": law.sign},
        "limits": {
            "joint_speed": lim.joint_speed,
            "path_tol": lim.path_tol,
            "damping": lim.damping,
            "damping_region": lim.damping_region,
        },
        "methods": comparison.rows,
    }
    if comparison.first_s is None:
        data["first_singular_s_reason"] = "the SC run passed no S1 point"
    return data


SHORT = {"joint speed limit exceeded": "speed limit", "integration failure": "integration"}


def compare_table(data: dict) -> Table:
    law, lim = data["time_law"], data["limits"]
    caption = (
        f"baselines: constant path speed {law['speed']:.4g} (SC mean |sdot|), quintic ramp"
        f" {law['ramp']:g} s; joint speed limit {lim['joint_speed']:g}, path left when"
        f" |eta| > {lim['path_tol']:g}; DLS damping {lim['damping']:g}"
        f" below {lim['damping_region']:g}"
    )
    first = data["first_singular_s"]
    table = Table(title=f"{escape(data['scenario'])}: SC against resolved rate and DLS",
                  title_justify="left", caption=escape(caption))  # fmt: skip
    table.add_column("method", no_wrap=True)
    for col in ("max |thetadot|", "max |eta|", "after transient"):
        table.add_column(col, justify="right", overflow="fold")
    table.add_column("passed S1" if first is None else f"passed S1 (s={first:.4g})")
    table.add_column("failure")
    for row in data["methods"]:
        f = row["failure"]
        how = "-" if f is None else f"{SHORT.get(f['kind'], f['kind'])} at {f['t']:.4g} s"
        after = row["max_eta_after_transient"]
        table.add_row(
            row["method"],
            f"{row['max_joint_speed']:.4g}",
            f"{row['max_eta']:.3g}",
            "-" if after is None else f"{after:.3g}",
            "[green]yes[/]" if row["passed_first_singular_point"] else "[red]no[/]",
            escape(how),
        )
    return table
