"""Rich rendering of a :class:`~sccli.core.point.PointReport` (``scp show``)."""

from __future__ import annotations

import numpy as np
from rich.console import Group
from rich.text import Text

from sccli.core.text import vector
from sccli.report.tables import Column, Sheet, num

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


def point_sheets(report, title: str, caption: str = ""):
    """The per-chain sheet and the ``[j_s | J_theta]`` / ``nu`` sheet of ``scp show``."""
    n = len(report.eta)
    chains = Sheet(title, [
        Column("chain"),
        Column("theta (rad)", lambda x: num(x, 6)),
        Column("theta (deg)"),
        Column("mode", lambda m: f"{m:+d}"),
        Column("passive (deg)"),
        Column("eta_i", lambda x: num(x, 3)),
        Column("j_s,i"),
        Column("J_theta row" if _coupled(report.jacobian[:, 1:]) else "d_ii", _diag_or_row,
               csv="J_theta"),
    ], caption=caption)  # fmt: skip
    for i in range(n):
        chains.add(i + 1, report.q[i + 1], float(np.degrees(report.q[i + 1])),
                   int(report.modes[i]), float(np.degrees(report.passive[i])),
                   float(report.eta[i]), float(report.jacobian[i, 0]),
                   report.jacobian[i, 1:])  # fmt: skip
    scale = float(np.max(np.abs(report.jacobian))) or 1.0
    jac = Sheet("augmented Jacobian J = [j_s | J_theta] and null space function nu",
                [Column("row", justify="left")]
                + [Column("s" if k == 0 else f"theta_{k}", lambda x: _num(x, scale))
                   for k in range(n + 1)], compact=True)  # fmt: skip
    for i in range(n):
        jac.add(str(i + 1), *map(float, report.jacobian[i]))
    jac.add("nu", *map(float, report.nu), style="bold")
    return chains, jac


def render_point(report, title: str, caption: str = "", width: int = 80):
    """A rich renderable at ``width`` columns: per-chain table, the augmented Jacobian and
    nu, the class."""
    d = report.to_dict()
    chains, jac = point_sheets(report, title, caption)
    summary = Text(
        f"s = {num(report.q[0], 6)}   pose = {vector(report.pose)}   |eta| = {d['eta_norm']:.3g}\n"
    )
    summary.append("classification: ")
    summary.append_text(classification_text(report.point_class))
    summary.append("\nplatform: ")
    if report.platform_class is None:
        summary.append(f"D_p phi regular (p = {report.p:.3g})", style="green")
    else:
        summary.append_text(classification_text(report.platform_class))
        direction = report.platform_class.direction
        summary.append(f"\n  singular direction (twist): {vector(direction)}")
    return Group(chains.render(width), jac.render(width), summary)


def _num(x: float, scale: float = 1.0) -> str:
    """Compact; a value below 1e-12 of the matrix's largest entry shows as 0 (round-off)."""
    return "0" if abs(x) <= 1e-12 * scale else num(x, 3)


def _coupled(j_theta: np.ndarray) -> bool:
    """Whether a row of ``J_theta`` has more than its diagonal entry (coupled actuators)."""
    return bool(np.any(np.count_nonzero(j_theta, axis=1) > 1))


def _diag_or_row(row: np.ndarray) -> str:
    """``d_ii`` when row ``i`` of ``J_theta`` has no other entry (rod-type chains), else the
    row (coupled actuators)."""
    nonzero = row[row != 0]
    if len(nonzero) <= 1:
        return num(nonzero[0] if len(nonzero) else 0.0)
    return "[" + ", ".join(num(x, 3) for x in row) + "]"
