"""Parameter values where a one-parameter sweep's results change, located exactly.

Two kinds of change, both found on the sweep's grid and then refined on the parameter:

* **topology** - neighbouring cases whose :func:`signature` differs (the result's status and
  the exact events in order along the curve, near-events left out: they come and go with a
  tolerance, not with the curve). Located by bisection on the parameter until the bracket
  is at most ``xtol`` wide; the two signatures on either side are reported. When the
  signature found there is not yet the neighbour's, the bisection goes on from that bracket
  to the neighbour, so several changes between two grid values are all located (at most
  :data:`MAX_CHANGES`). A signature
  that holds at a single parameter value only (an S4 point on the path at exactly one
  angle) gives two brackets that meet: they are reported as one isolated change.
* **touch** - a local minimum on the grid of a smallest-measure column (``min_s``, ...)
  that stays above ``tol`` at the grid points but below ``near_tol``: the curve may touch
  that kind of singularity between them (an exact S2 at one angle). Located by bounded
  minimisation of the measure over the parameter (Brent, ``xatol = xtol``). When the minimum
  is well below ``tol``, the window of parameter values where the measure is below ``tol``
  (where the classifier reports the exact event) is bisected at both ends, and so is the
  window below ``tol / 4``; the place reported is their centres extrapolated to level zero
  (:func:`_centre`). Near a touch where the measure grows quadratically with the parameter,
  a minimiser is only as good as the square root of the measure's noise (about ``1e-10``),
  while the windows' ends are located to ``xtol``.

``evaluate(x) -> row`` computes one case at parameter ``x`` (:mod:`sccli.sweep.rows`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

from sccli.core import sc

#: Most evaluations one located change may take.
MAX_EVALUATIONS = 200
#: Most changes located between two neighbouring grid values.
MAX_CHANGES = 8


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
        The results on both sides are the same: the change holds at ``at`` only.
    through : tuple of str
        Signatures met at ``at`` itself, between ``before`` and ``after`` (brackets that
        meet: a bifurcation point where the flow stalls, for one parameter value).
    window : tuple of float
        ``touch`` below ``tol``: ``(lo, hi)`` between which the measure is below ``tol``
        (each end to ``xtol``); ``at`` is the extrapolated centre (:func:`_centre`).
    minimiser : float
        ``touch``: where the minimisation ended.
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
    window: tuple = ()
    minimiser: float = math.nan
    through: tuple = ()

    def to_dict(self) -> dict:
        out = {"kind": self.kind, "at": self.at, "bracket": list(self.bracket),
               "before": self.before, "evaluations": self.evaluations}  # fmt: skip
        if self.kind == "topology":
            out.update(after=self.after, isolated=self.isolated, through=list(self.through))
        else:
            out.update(measure=self.measure, value=self.value, labels=self.labels,
                       window=list(self.window), minimiser=self.minimiser)  # fmt: skip
        return out


#: Kinds left out of the signature: an S2 is a minimum of the ``s`` measure that dips below
#: ``tol``, so it comes and goes with the tolerance, not with the curve (the touch search
#: locates it).
UNSIGNED = ("S2",)


def signature(row: dict) -> str:
    """``"closed: S1 S1 P P"``: the result status and the exact (not near) events in order,
    S2 left out (:data:`UNSIGNED`)."""
    exact = [e["label"] for e in row.get("events", [])
             if not e["near"] and e["kind"] not in UNSIGNED]  # fmt: skip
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
        lo, sig = xs[i], sigs[i]
        for _ in range(MAX_CHANGES):  # every change between the two, in order
            if sig == sigs[i + 1]:
                break
            c = bisect(evaluate, lo, xs[i + 1], sig, sigs[i + 1], xtol)
            out.append(c)
            lo, sig = c.bracket[1], c.after
    out = _join_isolated(out, xtol)
    for name in measures:
        values = [_number(r.get(name)) for r in rows]
        for i in range(1, len(xs) - 1):
            if _candidate(values[i - 1 : i + 2], tol, near_tol):
                c = touch(evaluate, xs[i - 1], xs[i + 1], name, xtol, tol)
                if not _at_topology(c, out, SAME * (xs[-1] - xs[0]) + 2 * xtol):
                    out.append(c)
    return sorted(out, key=lambda c: c.at)


#: A touch this close (a fraction of the swept range) to a topology change is that change
#: seen by its measure (``nu`` vanishing at an S3), not a second place.
SAME = 1e-6


def _at_topology(c: Change, changes: list, gap: float) -> bool:
    return any(t.kind == "topology" and t.bracket[0] - gap <= c.at <= t.bracket[1] + gap
               for t in changes)  # fmt: skip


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


def touch(evaluate, lo: float, hi: float, name: str, xtol: float, tol: float = sc.TOL) -> Change:
    """Bounded minimisation of the measure column ``name`` over ``[lo, hi]``; then, if the
    minimum is below ``tol / LEVELS``, the centre of the window below ``tol`` extrapolated
    to level zero (see :func:`_centre`)."""
    from scipy.optimize import minimize_scalar

    seen = {}

    def value(x):
        if x not in seen:
            seen[x] = evaluate(x)
        return _number(seen[x].get(name))

    res = minimize_scalar(value, bounds=(lo, hi), method="bounded",
                          options={"xatol": xtol, "maxiter": MAX_EVALUATIONS})  # fmt: skip
    x = float(res.x)
    value(x)
    window, at = (), x
    if value(x) < tol / LEVELS and value(lo) >= tol and value(hi) >= tol:
        ends = [_end(value, x, edge, level, xtol, list(seen))
                for level in (tol, tol / LEVELS) for edge in (lo, hi)]  # fmt: skip
        wide, narrow = tuple(ends[:2]), tuple(ends[2:])
        window, at = wide, _centre(wide, narrow)
    row = seen[x]
    return Change("touch", at, (lo, hi), signature(row), "", name, value(x), len(seen),
                  labels=row.get("labels", ""), window=window, minimiser=x)  # fmt: skip


#: A touch below ``tol`` is centred from its windows below ``tol`` and ``tol / LEVELS``.
LEVELS = 4.0


def _end(value, inside: float, outside: float, level: float, xtol: float, seen=()) -> float:
    """Bisection for where ``value`` rises through ``level`` between ``inside`` (below) and
    ``outside`` (at or above), starting from the tightest bracket among the ``seen`` points
    (the measure rises monotonically away from the touch)."""
    side = sorted((x for x in seen if min(inside, outside) <= x <= max(inside, outside)),
                  key=lambda x: abs(x - inside))  # fmt: skip
    for x in side:
        if value(x) < level:
            inside = x
        else:
            outside = x
            break
    n = 0
    while abs(outside - inside) > xtol and n < MAX_EVALUATIONS:
        mid = 0.5 * (inside + outside)
        if mid in (inside, outside):
            break
        if value(mid) < level:
            inside = mid
        else:
            outside = mid
        n += 1
    return 0.5 * (inside + outside)


def _centre(wide: tuple, narrow: tuple) -> float:
    """The touch's place from the centres of its windows below two levels.

    Near a touch the measure is ``c |x - x0|^p (1 + k (x - x0))``, ``p = 1`` (the measure
    crosses zero) or ``2`` (it touches zero): the window below level ``L`` has half width
    ``h ~ L^(1/p)`` and its centre is off ``x0`` by about ``-k h^2 / 2``. For ``p = 2`` that
    is linear in ``L``; extrapolating the centres at ``L`` and ``L / LEVELS`` to ``L = 0``
    removes it. For ``p = 1`` the offset is already of second order and the extrapolation
    changes it little.
    """
    c1, c2 = 0.5 * sum(wide), 0.5 * sum(narrow)
    return (LEVELS * c2 - c1) / (LEVELS - 1.0)


def _candidate(window, tol, near_tol) -> bool:
    a, b, c = window
    if not all(math.isfinite(v) for v in window):
        return False
    return tol <= b < near_tol and b <= a and b <= c and min(a, c) >= tol and (b < a or b < c)


def _join_isolated(changes: list[Change], xtol: float) -> list[Change]:
    """Brackets that meet (within ``2 xtol``) are one change at one parameter value: before
    the first, after the last, the signatures between them held at that value only
    (``through``); ``isolated`` when the results are the same on both sides."""
    out: list[Change] = []
    for c in changes:
        prev = out[-1] if out else None
        if (prev is not None and prev.kind == c.kind == "topology"
                and c.bracket[0] - prev.bracket[1] <= 2 * xtol):  # fmt: skip
            lo, hi = prev.bracket[0], c.bracket[1]
            out[-1] = Change("topology", 0.5 * (lo + hi), (lo, hi), prev.before, c.after,
                             evaluations=prev.evaluations + c.evaluations,
                             isolated=prev.before == c.after,
                             through=(*prev.through, prev.after))  # fmt: skip
        else:
            out.append(c)
    return out


def _number(v) -> float:
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else math.nan
