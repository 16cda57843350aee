"""Outputs of ``scp sweep``: ``sweep.csv``, ``events.csv``, the ``sccli.sweep/1`` document and
the summary printed at the end.

Numbers are written with ``repr`` (the shortest text that reads back to the same float), so
two sweeps give byte-identical CSV files exactly when their results are bit-identical;
booleans as ``true``/``false``, missing values as empty cells, list values as flow YAML.
"""

from __future__ import annotations

import csv
import io
import math
from collections import Counter

from rich import box
from rich.table import Table

from sccli.sweep.cases import yaml_text

SCHEMA = "sccli.sweep/1"
#: Failures listed in ``sweep.json`` and on the terminal.
SHOWN_FAILURES = 20


def cell(value) -> str:
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ("" if math.isnan(value) else repr(value))
    if isinstance(value, (int, str)):
        return str(value)
    if value is None:
        return ""
    return yaml_text(value)


def sweep_csv(rows: list[dict], columns: list[str]) -> str:
    """One line per case, the columns of :func:`sccli.sweep.rows.columns`."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for row in rows:
        w.writerow([cell(row.get(c, "")) for c in columns])
    return buf.getvalue()


def events_csv(rows: list[dict], names: list[str], run: str) -> str:
    """One line per event of every case: case, the varied values, index along the curve,
    label, kind, relation, near, s, arc (classify) or t (track), measure, chains."""
    where = "arc" if run == "classify" else "t"
    head = ["case", *names, "index", "label", "kind", "relation", "near", "s", where,
            "measure", "chains"]  # fmt: skip
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(head)
    for row in rows:
        lead = [cell(row["case"]), *(cell(row.get(n)) for n in names)]
        for i, e in enumerate(row.get("events", []), start=1):
            w.writerow(lead + [str(i), e["label"], e["kind"], e["relation"] or "",
                               cell(e["near"]), cell(e["s"]), cell(e[where]), cell(e["measure"]),
                               " ".join(map(str, e["chains"]))])  # fmt: skip
    return buf.getvalue()


def failures(rows: list[dict]) -> list[dict]:
    return [r for r in rows if r["status"] != "ok"]


def document(spec, rows: list[dict], timing: dict, changes=(), fail_on=None) -> dict:
    """The ``sccli.sweep/1`` document; ``fail_on`` is ``{"kinds", "cases", "listed"}``."""
    """The ``sweep.json`` summary."""
    bad = failures(rows)
    labels = Counter(e["label"] for r in rows for e in r.get("events", []))
    cases_with = Counter(lab for r in rows for lab in {e["label"] for e in r.get("events", [])})
    return {
        "schema": SCHEMA,
        "name": spec.name,
        "description": spec.description,
        "source": spec.source,
        "scenario": spec.scenario,
        "run": spec.run,
        "sets": list(spec.sets),
        "spec": spec.document,
        "variables": [v.describe() for v in spec.variables],
        "samples": spec.samples,
        "seed": spec.seed,
        "cases": spec.size,
        "done": len(rows),
        "status": dict(sorted(Counter(r["status"] for r in rows).items())),
        "results": dict(sorted(Counter(r["result"] for r in rows).items())),
        "events": {k: {"events": labels[k], "cases": cases_with[k]} for k in sorted(labels)},
        "timing": timing,
        "failures": [_failure(r, spec.columns) for r in bad[:SHOWN_FAILURES]],
        "failures_total": len(bad),
        "changes": [c.to_dict() for c in changes],
        "fail_on": fail_on,
    }


def _failure(row: dict, names: list[str]) -> dict:
    values = {n: row.get(n) for n in names}
    keep = ("status", "result", "message")
    return {"case": row["case"], "values": values, **{k: row[k] for k in keep}}


def summary_line(data: dict) -> str:
    """One line: cases per status and the events met."""
    status = ", ".join(f"{k} {v}" for k, v in data["status"].items())
    met = ", ".join(f"{k} in {v['cases']}" for k, v in data["events"].items()) or "no event"
    return f"{data['name']}: {data['done']} of {data['cases']} cases ({status}); cases with {met}"


def summary_table(data: dict) -> Table:
    """Rich table: cases per status, events per label, timing."""
    t = Table(title=f"{data['name']}: {data['done']} of {data['cases']} cases ({data['run']})",
              title_justify="left", box=box.SIMPLE_HEAD)  # fmt: skip
    t.add_column("what")
    t.add_column("count", justify="right")
    t.add_column("cases", justify="right")
    for status, n in data["status"].items():
        t.add_row(f"status {status}", "", str(n))
    for label, c in data["events"].items():
        t.add_row(label, str(c["events"]), str(c["cases"]))
    return t


def changes_table(changes, column: str) -> Table:
    """Rich table of the located changes of a one-parameter sweep."""
    t = Table(title=f"where the results change along {column}", title_justify="left",
              box=box.SIMPLE_HEAD)  # fmt: skip
    for name in ("at", "+/-", "kind", "before", "after"):
        t.add_column(name, justify="right" if name in ("at", "+/-") else "left")
    for c in changes:
        half = 0.5 * (c.bracket[1] - c.bracket[0]) if c.kind == "topology" else math.nan
        after = c.after if c.kind == "topology" else f"min {c.measure} = {c.value:.3g}"
        kind = "isolated" if c.isolated else c.kind
        t.add_row(f"{c.at:.10g}", "" if math.isnan(half) else f"{half:.1g}", kind, c.before, after)
    return t
