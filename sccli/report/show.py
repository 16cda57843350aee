"""Rich rendering of a :class:`~sccli.core.point.PointReport` (``scp show``)."""

from __future__ import annotations

import numpy as np
from rich import box
from rich.console import Group
from rich.markup import escape
from rich.table import Table
from rich.text import Text

MEANING = {
    "regular": "regular point: the path can be tracked in both directions",
    "S1": "instantaneous self-motion: the output link pauses; the chain(s) {chains} reconfigure",
    "S2": "dual instantaneous self-motion: the active joints pause while the output link moves",
    "S3": "bifurcation I (path-dependent): nu = 0, tracking stalls or needs a branch decision",
    "S4": "bifurcation II (path-independent): nu = 0, tracking stalls or needs a branch decision",
    "P": "platform singularity: D_p phi loses rank, the locked motors do not hold the platform",
}


def meaning(kind: str, chains=(), near: bool = False) -> str:
    """A plain-words meaning of a point kind."""
    text = MEANING[kind].format(chains=", ".join(map(str, chains)) or "-")
    return f"close to {text}" if near else text


def classification_text(pc) -> Text:
    label = pc.label if pc.kind != "regular" else "regular"
    relation = f", Type {pc.relation}" if pc.relation else ""
    chains = f", chains {list(pc.chains)}" if pc.chains else ""
    if pc.kind == "regular":
        style = "green"
    else:
        style = "yellow" if pc.near or pc.relation == "A" else "red"
    out = Text()
    out.append(f"{label}{relation}{chains}", style=f"bold {style}")
    out.append(f"  (measure {pc.measure:.3g})  ")
    out.append(meaning(pc.kind, pc.chains, pc.near), style="italic")
    return out


def render_point(report, title: str, caption: str = ""):
    """A rich renderable: per-chain table, the augmented Jacobian and nu, the class."""
    n = len(report.eta)
    d = report.to_dict()
    chains = Table(title=title, caption=caption or None, title_justify="left")
    for col in (
        "chain",
        "theta (rad)",
        "theta (deg)",
        "mode",
        "passive (deg)",
        "eta_i",
        "j_s,i",
        "d_ii",
    ):
        chains.add_column(col, justify="right", overflow="fold")
    for i in range(n):
        chains.add_row(
            str(i + 1),
            f"{report.q[i + 1]:.6f}",
            f"{np.degrees(report.q[i + 1]):.3f}",
            f"{report.modes[i]:+d}",
            f"{np.degrees(report.passive[i]):.3f}",
            f"{report.eta[i]:.6g}",
            f"{report.jacobian[i, 0]:.6g}",
            _diag_or_row(report.jacobian[i, 1:], i),
        )
    jac = Table(
        title=escape("augmented Jacobian J = [j_s | J_theta] and null space function nu"),
        title_justify="left",
        box=box.SIMPLE_HEAD if n > 3 else box.HEAVY_HEAD,  # narrower for many chains
        collapse_padding=n > 3,
    )
    jac.add_column("row", no_wrap=True)
    for k in range(n + 1):
        jac.add_column("s" if k == 0 else f"theta_{k}", justify="right", no_wrap=True)
    for i in range(n):
        jac.add_row(f"{i + 1}", *(_num(x) for x in report.jacobian[i]))
    jac.add_row("nu", *(_num(x) for x in report.nu), style="bold")
    summary = Text(
        f"s = {report.q[0]:.6g}   pose = {np.round(report.pose, 6).tolist()}   "
        f"|eta| = {d['eta_norm']:.3g}\n"
    )
    summary.append("classification: ")
    summary.append_text(classification_text(report.point_class))
    return Group(chains, jac, summary)


def _num(x: float) -> str:
    return "0" if x == 0 else f"{x:.3g}"


def _diag_or_row(row: np.ndarray, i: int) -> str:
    off = np.delete(row, i)
    if np.all(off == 0):
        return f"{row[i]:.6g}"
    return "[" + ", ".join(f"{x:.3g}" for x in row) + "]"
