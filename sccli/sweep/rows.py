"""One row per case: what a sweep records of a classification or a tracking run.

A row is a flat mapping of column to a number, string or bool (the CSV row), plus
``"events"``: the case's events (classify) or passages (track), each a small mapping, kept
for the atlas figures and ``events.csv``. Columns, in order (see :func:`columns`):

* ``case`` and the varied values;
* ``status``: ``ok``, ``exit-2`` (the case's scenario is invalid, e.g. an unreachable start)
  or ``exit-3`` (the computation could not be completed, e.g. a stalled run); ``result``:
  the result's own status (``closed``, ``stalled``, ``completed``, ... or ``invalid``);
* ``labels``: the events in order along the curve (``S1 S1 near-S2 S1 S1``);
* ``n_K`` and ``n_near_K`` for every kind ``K``;
* ``first``, ``first_s``, ``first_arc`` (classify) or ``first_t`` (track): the first event;
* classify: ``closed`` and ``min_M`` for every measure ``M`` of :data:`MEASURES` - the
  smallest scale-free distance to that kind of singularity along the traced curve (over the
  samples and the located events);
* track: ``max_eta_after_transient``, ``final_eta``, ``max_joint_speed``, ``t_end``;
* ``message``.
"""

from __future__ import annotations

import math

import numpy as np

from sccli.curve.classify import KINDS

#: Scale-free measures along the curve, with the kinds whose distance they give (the
#: curve sample attribute; the located events carry it as ``measures[name]`` or
#: ``measures[name + "_min"]``).
MEASURES = {"theta": "S1", "s": "S2", "nu": "S3/S4"}
if "P" in KINDS:  # platform singularities, where the classifier reports them
    MEASURES["p"] = "P"
#: Row status from the one-by-one command's exit code.
STATUS = {0: "ok", 2: "exit-2", 3: "exit-3"}
NAN = float("nan")


def columns(variables: list[str], run: str) -> list[str]:
    """The CSV columns of a sweep of ``run`` (``classify`` or ``track``)."""
    counts = [f"n_{k}" for k in KINDS] + [f"n_near_{k}" for k in KINDS]
    head = ["case", *variables, "status", "result", "labels", *counts, "first"]
    if run == "track":
        tail = ["first_t", "first_s", "max_eta_after_transient", "final_eta",
                "max_joint_speed", "t_end"]  # fmt: skip
    else:
        tail = ["first_s", "first_arc", "closed", *(f"min_{m}" for m in MEASURES)]
    return [*head, *tail, "message"]


def invalid_row(case, message: str, run: str, names: list[str]) -> dict:
    """The row of a case whose scenario did not validate (exit 2)."""
    row = _blank(case, names, run)
    row.update(status=STATUS[2], result="invalid", message=message)
    return row


def outcome_row(case, outcome, run: str, names: list[str]) -> dict:
    """The row of a case from its :class:`sccli.batch.Outcome`."""
    row = _blank(case, names, run)
    row.update(status=STATUS.get(outcome.exit_code, f"exit-{outcome.exit_code}"),
               result=outcome.status, message=outcome.message)  # fmt: skip
    result = outcome.result
    if result is None:
        return row
    events = (
        [_classify_event(e) for e in result.events]
        if run == "classify"
        else [_passage(p) for p in result.events]
    )
    row["events"] = events
    row["labels"] = " ".join(e["label"] for e in events)
    for k in KINDS:
        row[f"n_{k}"] = sum(e["kind"] == k and not e["near"] for e in events)
        row[f"n_near_{k}"] = sum(e["kind"] == k and e["near"] for e in events)
    if events:
        first = events[0]
        row["first"] = first["label"]
        row["first_s"] = first["s"]
        row["first_arc" if run == "classify" else "first_t"] = first.get("arc", first.get("t"))
    if run == "classify":
        row["closed"] = bool(result.closed)
        for name in MEASURES:
            row[f"min_{name}"] = smallest_measure(result, name)
    else:
        row.update(max_eta_after_transient=result.max_eta_after_transient,
                   final_eta=result.final_eta, max_joint_speed=result.max_joint_speed,
                   t_end=float(result.t[-1]))  # fmt: skip
    return {k: _plain(v) for k, v in row.items()}


def smallest_measure(result, name: str) -> float:
    """Smallest ``name`` measure over a classification's curve samples and located events."""
    samples = getattr(result.curve, name, None)
    samples = np.asarray(() if samples is None else samples, dtype=float)
    values = [float(np.nanmin(samples))] if samples.size and not np.isnan(samples).all() else []
    for e in result.events:
        m = e.measures.get(name, e.measures.get(f"{name}_min"))
        if m is not None:
            values.append(float(m))
    finite = [v for v in values if math.isfinite(v)]
    return min(finite) if finite else NAN


def _blank(case, names: list[str], run: str) -> dict:
    row = dict.fromkeys(columns(names, run), "")
    row["case"] = case.index
    row.update(zip(names, (_plain(v) for v in case.values), strict=True))
    row["events"] = []
    return row


def _classify_event(e) -> dict:
    return {"label": e.label, "kind": e.kind, "relation": e.relation, "near": bool(e.near),
            "s": float(e.s), "arc": float(e.arc), "measure": float(e.measure),
            "chains": [int(c) for c in e.chains]}  # fmt: skip


def _passage(p) -> dict:
    pc = p.point
    return {"label": pc.label, "kind": pc.kind, "relation": pc.relation, "near": bool(pc.near),
            "s": float(p.q[0]), "t": float(p.t), "measure": float(pc.measure),
            "chains": [int(c) for c in pc.chains]}  # fmt: skip


def _plain(v):
    if isinstance(v, (np.bool_,)):
        return bool(v)
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.floating):
        return float(v)
    return v
