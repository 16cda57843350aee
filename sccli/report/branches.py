"""Rendering the branch graph of ``scp classify --branches``: table and JSON section."""

from __future__ import annotations

from rich import box
from rich.table import Table

from sccli.report.events import event_meaning

#: Schema of a classify document that carries a ``branches`` section (``/1`` plus it).
SCHEMA_BRANCHES = "sccli.classify/2"


def add_to_document(data: dict, graph) -> dict:
    """The classify document with the graph as ``branches`` and the schema ``/2``."""
    section = graph.to_dict()
    for entry, edge in zip(section["edges"], graph.edges, strict=True):
        for ev, event in zip(entry["events"], edge.events, strict=True):
            ev["meaning"] = event_meaning(event)
    return {**data, "schema": SCHEMA_BRANCHES, "branches": section}


def _modes(m) -> str:
    return " ".join(f"{int(x):+d}" for x in m)


def render_points(graph, width: int = 200) -> Table:
    """One row per Type B node: class, structure, branches, tangents, mode changes."""
    table = Table(title="Type B points and their branches", title_justify="left",
                  box=box.SIMPLE_HEAD, pad_edge=False)  # fmt: skip
    for col in (
        "node",
        "class",
        "s",
        "structure",
        "branches",
        "unit tangents (s, theta)",
        "chains changing mode",
    ):
        table.add_column(col, overflow="fold")
    for node in graph.points:
        bp = node.point
        tangents = "; ".join("(" + ", ".join(f"{x:.4f}" for x in t) + ")" for t in bp.tangents)
        changes = "; ".join(f"branch {i + 1}: {list(c)}" for i, c in enumerate(bp.changes))
        table.add_row(str(node.index + 1), bp.point_class.kind, f"{bp.q[0]:.10g}", bp.kind,
                      str(bp.branches), tangents or "-", changes or "-")  # fmt: skip
    return table


def render_edges(graph, width: int = 200) -> Table:
    """One row per edge: from, to, how it leaves and ends, modes, events on it."""
    table = Table(title="Branches (curve pieces between nodes) and their events",
                  title_justify="left", box=box.SIMPLE_HEAD, pad_edge=False)  # fmt: skip
    for col in ("edge", "from", "to", "leaves along", "modes", "arc", "end", "events"):
        table.add_column(col, overflow="fold")
    kinds = {n.index: n.kind for n in graph.nodes}
    for e in graph.edges:
        half = (
            "-" if e.start_half is None else f"branch {e.start_half[0] + 1} ({e.start_half[1]:+d})"
        )
        events = "; ".join(f"{ev.label} at s = {ev.s:.6g} (chains {list(ev.chains)})"
                           for ev in e.events) or "none"  # fmt: skip
        table.add_row(str(e.index + 1), f"{e.start + 1} {kinds[e.start]}",
                      f"{e.end + 1} {kinds[e.end]}", half,
                      f"{_modes(e.modes[0])} -> {_modes(e.modes[1])}", f"{e.arc[-1]:.4g}",
                      e.status, events)  # fmt: skip
    return table
