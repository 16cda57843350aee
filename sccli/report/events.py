"""Rendering ``scp classify`` results: rich table, summary line, CSV, event meanings.

The JSON document is :meth:`sccli.api.Classification.to_dict`.
"""

from __future__ import annotations

import csv
import io

import numpy as np
from rich.console import Group
from rich.text import Text

from sccli.report.show import MEANING
from sccli.report.tables import Column, Sheet, num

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


def summary_counts(result) -> str:
    """``5 events: S1 x4, near-S2 x1; Type B: 0``: counts per kind, near-events, Type B."""
    parts = [f"{k} x{c}" for k, c in result.counts().items() if c]
    parts += [f"near-{k} x{c}" for k, c in result.counts(near=True).items() if c]
    found = ", ".join(parts) if parts else "no singularity"
    n = len(result.events)
    typeb = sum(e.relation == "B" and not e.near for e in result.events)
    return f"{n} event{'s' if n != 1 else ''}: {found}; Type B: {typeb}"


def summary_line(result) -> str:
    """One line: :func:`summary_counts` and how the trace ended."""
    return f"{summary_counts(result)}. Trace {result.status}: {result.message}"


def events_sheet(result, title: str, meanings: bool = True) -> Sheet:
    """The events as a :class:`~sccli.report.tables.Sheet`: index, label (``S1``,
    ``near-S2``, ...), relation, s, arc length, theta, chains, measure and, with ``meanings``,
    what each means."""
    columns = [
        Column("#"),
        Column("kind", justify="left"),
        Column("rel.", justify="center"),
        Column("s", lambda x: num(x, 7)),
        Column("arc"),
        Column("theta (rad)", lambda x: "\n".join(f"{v:.4f}" for v in x)),
        Column("chains", justify="left"),
        Column("measure", lambda x: num(x, 2)),
    ]
    if meanings:
        columns.append(Column("meaning", justify="left", prose=True))
    sheet = Sheet(title, columns)
    for i, e in enumerate(result.events, start=1):
        style = "yellow" if e.near or e.relation == "A" else "bold red"
        cells = [i, e.label, e.relation, float(e.s), float(e.arc), np.asarray(e.theta),
                 ", ".join(map(str, e.chains)), float(e.measure)]  # fmt: skip
        sheet.add(*cells, *([event_meaning(e)] if meanings else []), style=style)
    return sheet


def render_table(result, title: str, width: int = 200):
    """The events at ``width`` columns: with a meaning column when it fits, else the
    meanings follow the table as a numbered list (words never broken, numbers never split)."""
    sheet = events_sheet(result, title)
    if not result.events or sheet.min_width(sheet.table()) <= width:
        return sheet.render(width)
    notes = Text()
    for i, e in enumerate(result.events, start=1):
        style = "yellow" if e.near or e.relation == "A" else "bold red"
        notes.append(f"{i:>3}. {event_meaning(e)}\n", style=style)
    return Group(events_sheet(result, title, meanings=False).render(width), notes)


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
