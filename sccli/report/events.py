"""Rendering ``scp classify`` results: rich table, summary line, CSV and JSON documents."""

from __future__ import annotations

import csv
import io

import numpy as np
from rich import box
from rich.console import Group
from rich.table import Table
from rich.text import Text

from sccli.report.show import MEANING

#: What each event means for tracking along the path, in plain words (``{chains}``: "chain 2").
EVENT_MEANING = {
    "S1": "output link pauses and reverses; {chains} {verb}",
    "S2": "active joints pause while the output link moves",
    "S3": "bifurcation I (path-dependent), nu = 0: tracking stalls here; {chains} at a limit",
    "S4": "bifurcation II (path-independent), nu = 0: tracking stalls here; {chains} at limits",
    "P": (
        "platform singularity (D_p phi loses rank; nu regular, tracking goes on): with the"
        " motors locked the platform can move along {direction}; holding torque unbounded"
        " unless the load is balanced along that direction ({chains} constraints dependent)"
    ),
    "near-P": (
        "D_p phi nearly loses rank (nu regular, tracking goes on): with the motors locked the"
        " platform is held only weakly along {direction}; the torque to hold a load along it"
        " grows like 1/measure"
    ),
}


def event_meaning(event) -> str:
    """Plain-words meaning of an event, e.g. "output link pauses and reverses; chain 2 ...".

    ``event`` has ``kind``, ``chains``, ``near``, ``measure``, ``note`` and, for ``P``,
    ``direction`` (the singular twist).
    """
    chains = list(event.chains)
    words = ("chain " if len(chains) == 1 else "chains ") + ", ".join(map(str, chains))
    verb = "reconfigures" if len(chains) == 1 else "reconfigure"
    direction = "twist (" + ", ".join(f"{x:.4g}" for x in getattr(event, "direction", ())) + ")"
    key = "near-P" if event.kind == "P" and event.near else event.kind
    text = EVENT_MEANING[key].format(chains=words, verb=verb, direction=direction)
    if event.near:
        name = MEANING[event.kind].split(":")[0]
        text = f"close to {name} (measure {event.measure:.3g}): {text}"
    return f"{text}; {event.note}" if event.note else text


def document(result, scenario: str = "", mechanism: str = "", path: str = "") -> dict:
    """The ``sccli.classify/1`` JSON document, with each event's meaning."""
    data = result.to_dict(scenario, mechanism, path)
    for entry, event in zip(data["events"], result.events, strict=True):
        entry["meaning"] = event_meaning(event)
    return data


def summary_line(result) -> str:
    """One line: counts per kind, near-events, relations and how the trace ended."""
    parts = [f"{k} x{c}" for k, c in result.counts().items() if c]
    parts += [f"near-{k} x{c}" for k, c in result.counts(near=True).items() if c]
    found = ", ".join(parts) if parts else "no singularity"
    n = len(result.events)
    typeb = sum(e.relation == "B" and not e.near for e in result.events)
    head = f"{n} event{'s' if n != 1 else ''}: {found}; Type B: {typeb}"
    return f"{head}. Trace {result.status}: {result.message}"


def _theta(x) -> str:
    return " ".join(f"{v:.4f}" for v in x)


def render_table(result, title: str, width: int = 200):
    """The events as a rich table (index, kind, relation, near, s, arc length, theta, chains,
    measure, meaning). Below ``width`` 130 the meanings follow the table as a numbered list."""
    wide = width >= 130
    table = Table(title=title, title_justify="left", box=box.SIMPLE_HEAD, pad_edge=False)
    for col, justify in (
        ("#", "right"),
        ("kind", "left"),
        ("rel.", "center"),
        ("near", "center"),
        ("s", "right"),
        ("arc", "right"),
        ("theta (rad)", "right"),
        ("chains", "left"),
        ("measure", "right"),
    ):
        table.add_column(col, justify=justify, no_wrap=col != "theta (rad)")
    if wide:
        table.add_column("meaning", ratio=1, min_width=30, overflow="fold")
    notes = Text()
    for i, e in enumerate(result.events, start=1):
        style = "yellow" if e.near or e.relation == "A" else "bold red"
        cells = [
            str(i),
            e.kind,
            e.relation,
            "yes" if e.near else "",
            f"{e.s:.10g}",
            f"{e.arc:.4g}",
            _theta(e.theta),
            ", ".join(map(str, e.chains)),
            f"{e.measure:.2g}",
        ]
        table.add_row(*cells, *([event_meaning(e)] if wide else []), style=style)
        if not wide:
            notes.append(f"{i:>3}. {event_meaning(e)}\n", style=style)
    return table if wide or not result.events else Group(table, notes)


def events_csv(result) -> str:
    """CSV text: one row per event; columns index, kind, label, relation, near, s, arc,
    theta_1..theta_n, chains (space separated, 1-based), measure, meaning."""
    n = len(result.q_start) - 1
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    head = ["index", "kind", "label", "relation", "near", "s", "arc"]
    w.writerow(head + [f"theta_{i + 1}" for i in range(n)] + ["chains", "measure", "meaning"])
    for i, e in enumerate(result.events, start=1):
        row = [i, e.kind, e.label, e.relation, str(e.near).lower(), repr(float(e.s))]
        row += [repr(float(e.arc))] + [repr(float(x)) for x in np.asarray(e.theta)]
        row += [" ".join(map(str, e.chains)), repr(float(e.measure)), event_meaning(e)]
        w.writerow(row)
    return buf.getvalue()
