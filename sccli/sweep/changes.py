"""Parameter values where a one-parameter sweep's results change, located exactly.

Two kinds of change, both found on the sweep's grid and then refined on the parameter:

* **topology** - neighbouring cases whose :func:`signature` differs (the result's status and
  the exact events in order along the curve, near-events left out: they come and go with a
  tolerance, not with the curve). Located by bisection on the parameter until the bracket
  is at most ``xtol`` wide; the two signatures on either side are reported. A signature
  that holds at a single parameter value only (an S4 point on the path at exactly one
  angle) gives two brackets that meet: they are reported as one isolated change.
* **touch** - a local minimum on the grid of a smallest-measure column (``min_s``, ...)
  that stays above ``tol`` at the grid points but below ``near_tol``: the curve may touch
  that kind of singularity between them (an exact S2 at one angle). Located by bounded
  minimisation of the measure over the parameter (Brent, ``xatol = xtol``); the minimum and
  the events of the case there are reported.

``evaluate(x) -> row`` computes one case at parameter ``x`` (:mod:`sccli.sweep.rows`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

from sccli.core import sc

#: Most evaluations one located change may take.
MAX_EVALUATIONS = 200


@dataclass(frozen=True)
class Change:
    """A located change.

    Attributes
    ----------
    kind : str
        ``topology`` or ``touch``.
    at : float
        The parameter value (the bracket's middle for ``topology``, the minimiser for
        ``touch``).
    bracket : tuple of float
        ``(lo, hi)``: the results differ between them.
    before, after : str
        Signatures at ``lo`` and ``hi`` (``touch``: the events at ``at``, and ``""``).
    measure : str
        ``touch``: the measure column; ``value``: its minimum.
    evaluations : int
    isolated : bool
        The ``after`` signature holds at ``at`` only (two brackets met).
    """

    kind: str
    at: float
    bracket: tuple
    before: str
    after: str
    measure: str = ""
    value: float = math.nan
    evaluations: int = 0
    isolated: bool = False
    labels: str = field(default="")

    def to_dict(self) -> dict:
        return {"kind": self.kind, "at": self.at, "bracket": list(self.bracket),
                "before": self.before, "after": self.after, "measure": self.measure,
                "value": self.value, "labels": self.labels, "isolated": self.isolated,
                "evaluations": self.evaluations}  # fmt: skip


def signature(row: dict) -> str:
    """``"closed: S1 S1 S1 S1"``: the result status and the exact (not near) events in order."""
    exact = [e["label"] for e in row.get("events", []) if not e["near"]]
    return f"{row['result']}: {' '.join(exact) or '(none)'}"


def locate_changes(xs, rows, evaluate: Callable, xtol: float, tol=sc.TOL, near_tol=sc.NEAR_TOL,
                   measures=()) -> list[Change]:  # fmt: skip
    """Every change between neighbouring grid values, located.

    Parameters
    ----------
    xs : sequence of float, shape (N,)
        The parameter values, increasing.
    rows : sequence of dict, shape (N,)
        The sweep's rows at ``xs``.
    evaluate : callable(x) -> dict
    xtol : float
        Width of the final brackets (and ``xatol`` of the minimisation).
    tol, near_tol : float
        The classification tolerances (which minima are candidates for a touch).
    measures : sequence of str
        The smallest-measure columns to search for touches.
    """
    out: list[Change] = []
    sigs = [signature(r) for r in rows]
    for i in range(len(xs) - 1):
        if sigs[i] != sigs[i + 1]:
            out.append(bisect(evaluate, xs[i], xs[i + 1], sigs[i], sigs[i + 1], xtol))
    out = _join_isolated(out, xtol)
    for name in measures:
        values = [_number(r.get(name)) for r in rows]
        for i in range(1, len(xs) - 1):
            if _candidate(values[i - 1 : i + 2], tol, near_tol):
                out.append(touch(evaluate, xs[i - 1], xs[i + 1], name, xtol))
    return sorted(out, key=lambda c: c.at)


def bisect(evaluate, lo: float, hi: float, sig_lo: str, sig_hi: str, xtol: float) -> Change:
    """Bisection on the parameter between two cases of different signature.

    If the middle has a third signature, the bracket follows the change nearest ``lo``.
    """
    n = 0
    while hi - lo > xtol and n < MAX_EVALUATIONS:
        mid = 0.5 * (lo + hi)
        if not lo < mid < hi:
            break
        sig = signature(evaluate(mid))
        n += 1
        if sig == sig_lo:
            lo = mid
        else:
            hi, sig_hi = mid, sig
    return Change("topology", 0.5 * (lo + hi), (lo, hi), sig_lo, sig_hi, evaluations=n)


def touch(evaluate, lo: float, hi: float, name: str, xtol: float) -> Change:
    """Bounded minimisation of the measure column ``name`` over ``[lo, hi]``."""
    from scipy.optimize import minimize_scalar

    seen = {}

    def value(x):
        seen[x] = row = evaluate(x)
        return _number(row.get(name))

    res = minimize_scalar(value, bounds=(lo, hi), method="bounded",
                          options={"xatol": xtol, "maxiter": MAX_EVALUATIONS})  # fmt: skip
    x = float(res.x)
    row = seen.get(x) or evaluate(x)
    return Change("touch", x, (lo, hi), signature(row), "", name, _number(row.get(name)),
                  len(seen), labels=row.get("labels", ""))  # fmt: skip


def _candidate(window, tol, near_tol) -> bool:
    a, b, c = window
    if not all(math.isfinite(v) for v in window):
        return False
    return tol <= b < near_tol and b <= a and b <= c and min(a, c) >= tol and (b < a or b < c)


def _join_isolated(changes: list[Change], xtol: float) -> list[Change]:
    """Two brackets that meet, with the same signature outside: one isolated change."""
    out: list[Change] = []
    for c in changes:
        prev = out[-1] if out else None
        if (
            prev is not None
            and prev.kind == c.kind == "topology"
            and prev.after == c.before
            and c.bracket[0] - prev.bracket[1] <= 2 * xtol
            and prev.before == c.after
        ):
            at = 0.5 * (prev.bracket[1] + c.bracket[0])
            out[-1] = Change("topology", at, (prev.bracket[0], c.bracket[1]), prev.before,
                             prev.after, evaluations=prev.evaluations + c.evaluations,
                             isolated=True)  # fmt: skip
        else:
            out.append(c)
    return out


def _number(v) -> float:
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else math.nan
