"""Every singularity along the path-induced curve, located and classified (paper section 3).

:func:`classify` pulls the start onto ``eta(q) = 0`` (minimum-norm Newton), traces the curve
by predictor-corrector continuation (:mod:`sccli.curve.trace`), runs the event tests of
:mod:`sccli.curve.events` on every step, and stops on the first of:

* ``closed`` - back at the start (a closed curve, as for the paper's five-bar);
* ``left_s_range`` - the path parameter left ``path.s_range``;
* ``stalled`` - a Type B point (``nu = 0``): the flow ``qdot = b nu`` (eq. 8) has a
  stationary point there, tracking stalls or needs a branch decision;
* ``max_arc`` - the arc length limit;
* ``failed`` - the corrector could not continue (the message says where and why).

Arc length is measured in the scaled coordinates of :mod:`sccli.curve.trace` (a length).
The result is returned, never printed, like ``scipy.integrate.solve_ivp``'s ``OdeResult``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from sccli.core import sc
from sccli.core.text import vector
from sccli.curve.events import Event, merge, minimum_events, piece_events
from sccli.curve.stops import Termination, closure, collapse, periods, range_exit, stall_message
from sccli.curve.trace import (
    ALL_TESTS,
    MINIMA,
    NEAR_START,
    SIGNS,
    Curve,
    Piece,
    Sample,
    Stepper,
    norm_seq,
    start_sigma,
)

SCHEMA = "sccli.classify/1"
KINDS = ("S1", "S2", "S3", "S4", "P")


@dataclass(frozen=True)
class Settings:
    """Classification settings (the scenario's ``classify:`` block).

    Attributes
    ----------
    tol, near_tol : float
        Scale-free tolerances: singular below ``tol``, near between ``tol`` and ``near_tol``.
    direction : int
        ``+1``: start towards increasing ``s``; ``-1``: decreasing; ``0``: both.
    max_arc : float
        Largest arc length traced in one direction.
    step : float or None
        Largest continuation step (arc length); default half the mean length scale
        (``0.5 * Curve.length``).
    max_steps : int
    """

    tol: float = sc.TOL
    near_tol: float = sc.NEAR_TOL
    direction: int = 1
    max_arc: float = 100.0
    step: float | None = None
    max_steps: int = 20000


@dataclass(frozen=True)
class CurveSamples:
    """The traced curve, in order of arc length (for plotting).

    Attributes
    ----------
    q : ndarray, shape (N, n+1)
    arc : ndarray, shape (N,)
    theta : ndarray, shape (N, n)
        Theta measures per chain.
    s, nu : ndarray, shape (N,)
        The ``s`` and ``nu`` measures.
    p : ndarray, shape (N,)
        The platform measure (:func:`sccli.core.sc.measures`).
    """

    q: np.ndarray
    arc: np.ndarray
    theta: np.ndarray
    s: np.ndarray
    nu: np.ndarray
    p: np.ndarray | None = None


@dataclass(frozen=True)
class ClassifyResult:
    """Result of :func:`classify`.

    Attributes
    ----------
    events : list of Event
        In order of arc length along the curve.
    curve : CurveSamples
    status : str
        ``closed``, ``left_s_range``, ``stalled``, ``max_arc`` or ``failed``; for a trace in
        both directions with different endings, both joined by ``+``.
    message : str
    closed : bool
    start_note : str
        How the start was brought onto ``eta = 0``.
    terminations : list of Termination
    q_start : ndarray, shape (n+1,)
        The start on the curve.
    settings : Settings
    """

    events: list
    curve: CurveSamples
    status: str
    message: str
    closed: bool
    start_note: str
    terminations: list
    q_start: np.ndarray
    settings: Settings = field(default_factory=Settings)

    @property
    def success(self) -> bool:
        return "failed" not in self.status

    def counts(self, near: bool = False) -> dict:
        """Number of events per kind (near-events only, with ``near=True``)."""
        return {k: sum(e.kind == k and e.near == near for e in self.events) for k in KINDS}

    def to_dict(self, scenario: str = "", mechanism: str = "", path: str = "") -> dict:
        """The ``sccli.classify/1`` document (docs/outputs.md)."""
        rel = {r: sum(e.relation == r and not e.near for e in self.events) for r in "AB"}
        s = self.settings
        return {
            "schema": SCHEMA,
            "scenario": scenario,
            "mechanism": mechanism,
            "path": path,
            "start": {"note": self.start_note, "s": float(self.q_start[0]),
                      "theta": [float(x) for x in self.q_start[1:]]},
            "settings": {"tol": s.tol, "near_tol": s.near_tol, "max_arc": s.max_arc,
                         "direction": {1: "+1", -1: "-1", 0: "both"}[s.direction]},
            "events": [{"index": i + 1, **e.to_dict()} for i, e in enumerate(self.events)],
            "summary": {
                "counts": self.counts(),
                "near": self.counts(near=True),
                "relation": rel,
                "events": len(self.events),
                "closed": self.closed,
                "status": self.status,
                "success": self.success,
                "message": self.message,
            },
            "termination": [t.to_dict() for t in self.terminations],
        }  # fmt: skip


def classify(
    mechanism, path, q0, settings: Settings | None = None, compiled: bool | None = None
) -> ClassifyResult:
    """Find, locate and classify every singularity along the curve through ``q0``.

    Parameters
    ----------
    mechanism : sccli.mechanisms.Mechanism
    path : a path of :mod:`sccli.core.paths`
    q0 : ndarray, shape (n+1,)
        Start ``(s, theta)``; it may lie off ``eta = 0`` (it is pulled on first).
    settings : Settings
    compiled : bool or None
        Run the tracer's inner loops on the compiled kernels of :mod:`sccli.kernels` where
        they cover the mechanism; None: where they win (:func:`sccli.kernels.use_compiled`; a
        single classify never pays for loading numba).

    Returns
    -------
    ClassifyResult

    References
    ----------
    Paper eq. 5-9 (augmented coordinates, null space function), section 3 (S1-S4).
    """
    settings = settings or Settings()
    curve = Curve(mechanism, path, q0, compiled=_kernels(mechanism, compiled))
    u0, note, ok = _pull_on(curve, np.asarray(q0, dtype=float))
    if not ok:
        q = curve.to_q(u0)
        term = Termination(settings.direction or 1, "failed", note, q, 0.0)
        return _result([], [], [term], note, q, settings)
    directions = (1, -1) if settings.direction == 0 else (settings.direction,)
    runs = []
    for d in directions:
        runs.append(_trace(curve, u0, d, settings, arc_sign=-1 if runs else 1))
        if runs[-1][2].status in ("closed", "failed"):
            break
    forward = runs[0][0]
    backward = runs[1][0][:0:-1] if len(runs) > 1 else []
    found = [e for r in runs for e in r[1]] + _at_start(curve, runs, settings)
    events = merge(found, curve.length, settings.near_tol)
    return _result(backward + forward, events, [r[2] for r in runs], note, curve.to_q(u0),
                   settings)  # fmt: skip


#: Seconds a numpy classify spends per chain (measured, five-bar and HEXA; for the policy).
CLASSIFY_COST = 0.03


def _kernels(mechanism, compiled: bool | None):
    """The factory of the compiled tracer loops (:func:`sccli.kernels.trace.for_curve`) or None."""
    from sccli.kernels import available, use_compiled

    if compiled is None:
        compiled = use_compiled(CLASSIFY_COST * mechanism.n)
    if not (compiled and available()):
        return None
    from sccli.kernels.trace import for_curve

    return for_curve


def _at_start(curve: Curve, runs: list, st: Settings) -> list:
    """Minimum events at the start sample, which is interior once the trace is two-sided or
    closed (the per-step tests only see minima between samples of one trace)."""
    fwd = runs[0][0]
    if len(runs) > 1 and len(fwd) > 1 and len(runs[1][0]) > 1:
        back = runs[1][0][1]
        before = replace(back, tangent=-back.tangent, sigma=-back.sigma)
        return minimum_events(curve, [before, fwd[0], fwd[1]], st.tol, st.near_tol)
    if runs[0][2].status == "closed" and len(fwd) > 3:
        total = fwd[-1].arc
        before = replace(fwd[-2], arc=fwd[-2].arc - total)
        found = minimum_events(curve, [before, fwd[0], fwd[1]], st.tol, st.near_tol)
        return [e if e.arc >= 0 else replace(e, arc=e.arc + total) for e in found]
    return []


def _result(samples, events, terms, note, q_start, settings) -> ClassifyResult:
    statuses = list(dict.fromkeys(t.status for t in terms))
    status = "failed" if "failed" in statuses else "+".join(statuses)
    if samples:
        curve = CurveSamples(
            np.array([p.q for p in samples]), np.array([p.arc for p in samples]),
            np.array([p.m.theta for p in samples]), np.array([float(p.m.s) for p in samples]),
            np.array([float(p.m.nu) for p in samples]), np.array([float(p.m.p) for p in samples]),
        )  # fmt: skip
    else:
        n1 = len(q_start)
        curve = CurveSamples(np.zeros((0, n1)), np.zeros(0), np.zeros((0, n1 - 1)),
                             np.zeros(0), np.zeros(0), np.zeros(0))  # fmt: skip
    message = "; ".join(t.message for t in terms)
    closed = any(t.status == "closed" for t in terms)
    return ClassifyResult(events, curve, status, message, closed, note, terms, q_start, settings)


def _pull_on(curve: Curve, q0: np.ndarray):
    """Bring the start onto ``eta = 0`` by minimum-norm Newton; say what was done."""
    u0 = curve.to_u(q0)
    u, ok, steps, moved = curve.newton(u0)
    if not ok:
        where = f"s = {q0[0]:.6g}, theta = {vector(q0[1:])}"
        return u0, f"the start ({where}) could not be pulled onto eta = 0 by Newton's method", False
    if steps <= 1 and moved <= curve.xtol:
        return u, "start on the curve (eta = 0)", True
    eta0 = float(np.abs(curve.lin(u0).eta).max())
    q = curve.to_q(u)
    return (
        u,
        (
            f"start was off the curve (max |eta_i| = {eta0:.3g}); pulled onto eta = 0 by {steps} "
            f"minimum-norm Newton steps, to s = {q[0]:.6g}, theta = {vector(q[1:])}"
        ),
        True,
    )


def _trace(curve: Curve, u0: np.ndarray, direction: int, st: Settings, arc_sign: int,
           toward: np.ndarray | None = None):  # fmt: skip
    """Trace one way from ``u0``; returns ``(samples, events, termination)``.

    ``toward`` (scaled, shape ``(n+1,)``), if given, orients the start tangent along it
    instead of by ``direction`` (a half-branch leaving a Type B point, :mod:`sccli.branches`).

    If the numbers break down (e.g. a constraint leaves its domain), the trace ends as
    ``failed`` with the place and the reason, keeping the samples and events so far.
    """
    samples: list[Sample] = []
    events: list[Event] = []
    try:
        # overflow and NaN are caught as results (non-convergence, failed steps), not warnings
        with np.errstate(over="ignore", invalid="ignore"):
            return _trace_into(samples, events, curve, u0, direction, st, arc_sign, toward)
    except sc.NUMERIC_ERRORS as e:
        q = samples[-1].q if samples else curve.to_q(u0)
        arc = samples[-1].arc if samples else 0.0
        msg = f"numerical failure at s = {q[0]:.6g}, theta = {vector(q[1:])}: {e}"
        return samples, events, Termination(direction, "failed", msg, q, arc)


def _trace_into(samples, events, curve, u0, direction, st, arc_sign, toward=None):
    if toward is None:
        first = curve.sample(u0, 0.0, None, sign=start_sigma(curve, u0, direction))
    else:
        first = curve.sample(u0, 0.0, np.asarray(toward, dtype=float))
    h_max = st.step or 0.5 * curve.length
    stepper = Stepper(curve, first, h_max, arc_sign)
    samples.append(first)
    periods_ = periods(curve)
    left = False
    lo, hi = curve.path.s_range
    ends = (first, u0, periods_, lo, hi, st.max_arc, st.near_tol)
    steps = 0
    while steps < st.max_steps:
        if curve.compiled is not None:  # the quiet steps (no test can fire) in one call
            quiet, b, reason, left, why = curve.compiled.quiet(
                stepper, samples, left, ends, st.max_steps - steps
            )
            samples += quiet
            steps += len(quiet)
            if b is None and not reason:
                continue
        else:
            (b, reason), why = stepper.advance(), ALL_TESTS
        steps += 1
        a = samples[-1]
        if b is None:
            return samples, events, collapse(curve, a, reason, direction, st.tol)
        found = piece_events(curve, a, b, st.tol, st.near_tol) if why & SIGNS else []
        if a.sigma != b.sigma and not any(e.relation == "B" and not e.near for e in found):
            # nu flipped, yet no point with nu = 0 lies between: a jump to a nearby branch
            # (two branches pass close, as near an S3), not a crossing. Step again, shorter.
            chord = float(np.linalg.norm(b.u - a.u))
            if chord > 1e-6 * curve.length:
                stepper.retry(a, 0.25 * chord)
                continue
        if len(samples) >= 2 and why & MINIMA:
            found += minimum_events(curve, [samples[-2], a, b], st.tol, st.near_tol)
        piece = Piece(curve, a, b)
        stops = []
        for e in found:
            if e.relation == "B" and not e.near:
                stops.append((abs(e.arc), "stalled", stall_message(e), curve.to_u(e.q)))
        if left:
            stops += closure(piece, first, periods_) if why & NEAR_START else []
        else:
            left = norm_seq(b.u - u0) > 4 * piece.length
        stops += range_exit(curve, piece, lo, hi)
        if abs(b.arc) >= st.max_arc:
            lam = (st.max_arc - abs(a.arc)) / (abs(b.arc) - abs(a.arc))
            msg = f"reached the maximum arc length {st.max_arc:g}"
            stops.append((st.max_arc, "max_arc", msg, piece.point(lam)))
        if stops:
            arc, status, msg, u = min(stops, key=lambda x: x[0])
            events += [e for e in found if abs(e.arc) <= arc + 1e-9 * curve.length]
            last = curve.sample(u, arc_sign * arc, a.tangent)
            q = last.q
            where = f" at s = {q[0]:.6g}, theta = {vector(q[1:])}, arc length {arc:.6g}"
            term = Termination(direction, status, msg + ("" if status == "closed" else where),
                               q, arc_sign * arc)  # fmt: skip
            return samples + [last], events, term
        events += found
        samples.append(b)
    term = Termination(direction, "failed", f"no end after {st.max_steps} steps at s = "
                       f"{samples[-1].q[0]:.6g}", samples[-1].q, samples[-1].arc)  # fmt: skip
    return samples, events, term
