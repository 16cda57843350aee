"""Locate and classify singular points along a 1-D parametrisation (paper section 3).

The shared core of :mod:`sccli.curve.events` (``classify``: a piece of the traced curve) and
:mod:`sccli.motion.passages` (``track``: a Hermite-interpolated time interval). A parametrisation is
a :class:`Param`: a callable ``point(tau) -> x`` on ``[lo, hi]`` with ``lin(x)`` its
:class:`sccli.core.sc.Linearization`. No I/O.

* **Sign change** of a scalar test function (``nu_0 = det J_theta`` for S1; on the curve also
  ``nu_u . chord`` for Type B): located by ``brentq``, the point is classified by
  :func:`sccli.core.sc.classify_point` and kept if it is S1, S3 or S4 (possibly near).
* **Local minimum** of the ``s`` or ``nu`` measure: three consecutive samples are a
  candidate by one rule, :func:`candidates` (a lower estimate of the true minimum lies below
  ``near_tol``); located by bounded minimisation. A minimum of ``s`` below ``near_tol`` is
  S2 (near between ``tol`` and ``near_tol``) unless the point is exactly S1/S3/S4; a minimum
  of ``nu`` is kept when the point classifies S3 or S4.
* **Platform singularity** (kind ``P``, :func:`sccli.core.platform.platform_point`): a sign change
  of ``p_det`` (the signed determinant of the row-normalised ``D_p phi``) located by
  ``brentq``, and a local minimum of the ``p`` measure by the same candidate rule, located by
  bounded minimisation. Where ``D_p phi`` only touches singularity (``p_det`` has a double
  zero, as on the paper's five-bar, whose elbow circles touch) the minimum is then refined to
  the simple root of the slope of ``p_det`` (:meth:`Param.touch`), so it is located as precisely as
  a sign change. A P point whose singular direction is within the near tolerance of the path
  tangent is the paper's S2 (:func:`fold_platform`).
* **Duplicates**: of two events of one kind closer than a gap the one with the smaller
  measure is kept (:func:`dedupe`); a near-Type-B point beside an exact S1 on the same chains
  is the same place (:func:`near_b_hosts`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from sccli.core import platform, sc
from sccli.core.brent import brentq, fminbound

#: Default location tolerance on the parameter ``tau``.
XTOL = 1e-10
#: Kinds a sign change of a test function can report.
SIGN_KINDS = ("S1", "S3", "S4")
#: Measures whose local minima are tested (S2, Type B).
MINIMA = ("s", "nu")
#: Kinds a minimum of the ``nu`` measure can report.
TYPE_B = ("S3", "S4")
#: Distance along the curve or run, relative to its extent, within which events are "beside".
BESIDE = 1e-2
#: Central-difference step of :meth:`Param.touch`, relative to the parameter's interval: balances
#: the truncation error (~ step^4) against roundoff (~ 1e-16 / step) of the slope of ``p_det``.
TOUCH_STEP = 3e-4


@dataclass(frozen=True)
class Param:
    """A 1-D parametrisation ``tau -> x`` of augmented points on ``[lo, hi]``, with the
    location loops on it (Brent's methods of :mod:`sccli.core.brent`, in Python; the compiled
    parametrisations of :mod:`sccli.kernels.locate` run the same loops compiled).

    Attributes
    ----------
    point : callable
        ``point(tau) -> x``, shape ``(n+1,)`` (plain or scaled augmented coordinates).
    lin : callable
        ``lin(x) -> sc.Linearization`` at one point.
    lo, hi : float
    chord : tuple of ndarray, optional
        ``(scale, normal)`` of a piece of the traced curve: the ``nu_chord`` test is
        ``(nu * scale) . normal``.
    """

    point: Callable[[float], np.ndarray]
    lin: Callable[[np.ndarray], sc.Linearization]
    lo: float
    hi: float
    chord: tuple | None = None

    def at(self, tau: float) -> sc.Linearization:
        return self.lin(self.point(tau))

    def value(self, test: str, lin: sc.Linearization) -> float:
        """The test function ``test`` (a key of :data:`TESTS`, or ``nu_chord``) at ``lin``."""
        if test == "nu_chord":
            scale, normal = self.chord
            return float(((lin.nu() * scale) * normal).sum())  # in order, as compiled
        return TESTS[test](lin)

    def root(self, test: str, xtol: float = XTOL) -> float:
        """``tau`` where ``test`` changes sign on ``[lo, hi]`` (Brent's method).

        An end where the value is exactly zero is the root. A bracket whose end values have
        one sign (roundoff at an end sample) gives the end with the smaller value.
        """
        fa, fb = self.value(test, self.at(self.lo)), self.value(test, self.at(self.hi))
        if not np.isfinite(fa * fb):  # an end beyond the float range: keep the other end
            return self.hi if np.isfinite(fb) else self.lo
        if fa == 0 or fb == 0 or fa * fb > 0:
            return self.lo if abs(fa) <= abs(fb) else self.hi
        try:
            return float(brentq(lambda t: self.value(test, self.at(t)), self.lo, self.hi, xtol))
        except ValueError:  # a value beyond the domain inside the bracket: the end nearer zero
            return self.lo if abs(fa) <= abs(fb) else self.hi

    def minimum(self, test: str, start: tuple, xtol: float = XTOL) -> float:
        """``tau`` of the smallest ``test`` measure (``s``, ``nu`` or ``p``) on ``[lo, hi]``
        (bounded Brent). ``start = (tau, value)``: the sampled candidate, kept if the
        minimiser does no better."""
        x, fx = fminbound(lambda tau: measure(self.at(tau), test), self.lo, self.hi, xtol)
        return float(x) if fx <= start[1] else float(start[0])

    def touch(self, tau: float, xtol: float = XTOL) -> float:
        """Refine ``tau`` of an exact platform singularity found as a minimum of ``p``.

        Where ``p_det`` changes sign close by (a crossing) its root is taken; where it only
        touches zero (a double zero: ``p`` ~ ``(tau - tau*)^2``, which function values
        locate only to ~1e-8) the simple root of its slope, by fourth-order central
        differences of step :data:`TOUCH_STEP` of the interval. ``tau`` is kept when neither
        brackets a root within 1e-3 of the interval, or ``D_p phi`` is not square.
        """
        span = self.hi - self.lo
        h = TOUCH_STEP * span
        lo = max(self.lo + 2 * h, tau - 1e-3 * span)
        hi = min(self.hi - 2 * h, tau + 1e-3 * span)
        if not lo < tau < hi or not np.isfinite(p_det(self.at(tau))):
            return tau

        def slope(x):  # fourth-order central difference: truncation ~ h^4
            f = [p_det(self.at(x + k * h)) for k in (-2, -1, 1, 2)]
            return (f[0] - 8 * f[1] + 8 * f[2] - f[3]) / (12 * h)

        for f in (lambda x: p_det(self.at(x)), slope):
            a, b = f(lo), f(hi)
            if a * b < 0:
                return float(brentq(f, lo, hi, xtol=xtol))
        return tau


@dataclass(slots=True)
class Found:
    """A located and classified point: parameter ``tau``, point ``x``, its class (a
    read-only record, as :class:`sccli.core.sc.PointClass`)."""

    tau: float
    x: np.ndarray
    point: sc.PointClass
    test: str


def nu0(lin: sc.Linearization) -> float:
    """The S1 test function ``nu_0 = det J_theta`` (eq. 8-9)."""
    return float(lin.nu()[0])


def measure(lin: sc.Linearization, name: str) -> float:
    """The scale-free measure ``name`` (``s``, ``nu`` or ``p``) of :func:`sccli.core.sc.measures`
    (``p`` alone by :func:`sccli.core.platform.platform_measures`, which is all it needs)."""
    if name == "p":
        return float(platform.platform_measures(lin)[0])
    return float(getattr(sc.measures(lin), name))


def p_det(lin: sc.Linearization) -> float:
    """The platform test function: signed determinant of the row-normalised ``D_p phi``."""
    return float(platform.platform_measures(lin)[1])


#: Test functions of sign changes, by name (a curve piece adds ``nu_chord``, :class:`Param`).
TESTS = {"nu0": nu0, "p_det": p_det}


def crosses(values) -> bool:
    """``p_det`` changes sign between consecutive values (never for NaN: not square)."""
    x = [float(v) for v in values]
    return any(a * b < 0 for a, b in zip(x[:-1], x[1:], strict=True))


def candidates(values: np.ndarray, near_tol: float) -> np.ndarray:
    """Indices ``k`` of interior samples that may be a local minimum below ``near_tol``.

    ``values[k]`` is below its neighbours (strictly on the left) and a lower estimate of the
    true minimum is below ``near_tol``: for a V-shaped or smoother minimum with similar slopes
    on both sides the minimum is at least ``vm - max(va - vm, vb - vm) / 2``; the rule uses
    twice that margin, so a minimum between samples is not missed.
    """
    if len(values) == 3:  # three samples (the curve tracer's case): plain floats
        va, vm, vb = (float(v) for v in values)
        inner = vm < va and vm <= vb and vm - max(va - vm, vb - vm) < near_tol
        return np.array([1] if inner else [], dtype=int)
    x = np.asarray(values, dtype=float)
    if len(x) < 3:
        return np.array([], dtype=int)
    va, vm, vb = x[:-2], x[1:-1], x[2:]
    inner = (vm < va) & (vm <= vb) & (vm - np.maximum(va - vm, vb - vm) < near_tol)
    return np.flatnonzero(inner) + 1


def locate_sign_change(param, value, tol, near_tol, test, xtol=XTOL, refine=None):
    """The S1/S3/S4 point where the test function ``value`` (a name, :meth:`Param.value`)
    changes sign, or None (regular or S2 there); ``test`` says what found it.

    ``refine(x) -> x``, if given, improves the located point before it is classified.
    """
    tau = param.root(value, xtol)
    x = param.point(tau)
    if refine is not None:
        x = refine(x)
    pc = sc.classify_point(param.lin(x), tol, near_tol)
    return Found(tau, x, pc, test) if pc.kind in SIGN_KINDS else None


def locate_minimum(param, name, start, tol, near_tol, xtol=XTOL, refine=None):
    """The S2 (``name="s"``) or Type B (``"nu"``) point at a minimum of the measure, or None.

    ``refine(x) -> x``, if given, improves a point classified exactly Type B (``nu``
    minimum), which is then classified again.
    """
    tau = param.minimum(name, start, xtol)
    x = param.point(tau)
    lin = param.lin(x)
    pc = sc.classify_point(lin, tol, near_tol)
    if refine is not None and name == "nu" and pc.kind in TYPE_B and not pc.near:
        x = refine(x)
        lin = param.lin(x)
        pc = sc.classify_point(lin, tol, near_tol)
    test = f"local minimum of the {name} measure"
    if name == "s":
        found = measure(lin, "s")
        if found >= near_tol or (pc.kind in SIGN_KINDS and not pc.near):
            return None
        chains = tuple(range(1, lin.n + 1))
        s2 = sc.PointClass("S2", sc.RELATION["S2"], found >= tol, found, chains, pc.values)
        return Found(tau, x, s2, test)
    if pc.kind == "S1" and not pc.near:  # an S1 that is also close to a bifurcation
        pc = sc.near_type_b(lin, tol, near_tol) or pc
    return Found(tau, x, pc, test) if pc.kind in TYPE_B else None


def locate_platform_root(param, tol, near_tol, test, xtol=XTOL):
    """The P point where ``p_det`` changes sign on ``[lo, hi]``, or None."""
    tau = param.root("p_det", xtol)
    x = param.point(tau)
    pc = platform.platform_point(param.lin(x), tol, near_tol)
    return None if pc is None else Found(tau, x, pc, test)


def locate_platform_minimum(param, start, tol, near_tol, xtol=XTOL):
    """The (near-)P point at a local minimum of the ``p`` measure, or None.

    An exact P found this way is a touch (or a crossing between samples of one sign):
    :meth:`Param.touch` refines it.
    """
    tau = param.minimum("p", start, xtol)
    lin = param.at(tau)
    if measure(lin, "p") < tol:
        tau = param.touch(tau, xtol)
        lin = param.at(tau)
    pc = platform.platform_point(lin, tol, near_tol)
    test = "local minimum of the p measure"
    return None if pc is None else Found(tau, param.point(tau), pc, test)


def fold_platform(events: list, where: list, window: float, near_tol: float) -> list:
    """``events`` with each P point that the paper's S2 explains folded into that S2's note.

    A P point's singular direction lies along the path when its ``s`` measure is below
    ``near_tol`` (then ``p <= sqrt(n) s``: the S2 test sees the same place). It is folded
    into an S2 event beside it (within ``window``) when that S2 is exact, or when both are
    near: the S2 row then says "D_p phi singular along the path". An exact P beside a
    near-S2 keeps its own row (a note names the near-S2): folding it would hide an exact
    rank drop behind a near label. A P whose direction is along the path with no S2 beside
    keeps its row with a note. Events are dataclasses with ``point`` and ``note``.
    """
    pts = [e.point for e in events]
    drop, notes = set(), {}
    for i, p in enumerate(pts):
        if p.kind != sc.PLATFORM or p.values.get("s", 1.0) >= near_tol:
            continue
        s2 = [j for j, h in enumerate(pts) if h.kind == "S2" and abs(where[j] - where[i]) < window]
        host = next((j for j in s2 if not pts[j].near or p.near), None)
        what = f"p measure {p.measure:.3g}, along the path {p.values['along_path']:.4g}"
        if host is not None:
            drop.add(i)
            notes[host] = f"D_p phi singular along the path too ({p.label}, {what})"
        else:
            beside = "beside a near-S2" if s2 else "no S2 found beside"
            notes[i] = f"singular direction close to the path tangent ({what}; {beside})"
    out = []
    for k, e in enumerate(events):
        if k in drop:
            continue
        note = "; ".join(x for x in (e.note, notes.get(k, "")) if x)
        out.append(e if note == e.note else dataclasses.replace(e, note=note))
    return out


def dedupe(events: list, where: Callable, gap: float) -> list:
    """``events`` in order of ``where(e)``; of two of one kind closer than ``gap`` the one
    with the smaller measure is kept. Events have ``point`` (an :class:`sc.PointClass`)."""
    out: list = []
    for e in sorted(events, key=where):
        last = out[-1].point if out else None
        if last is not None and last.kind == e.point.kind and abs(where(out[-1]) - where(e)) < gap:
            if e.point.measure < last.measure:
                out[-1] = e
            continue
        out.append(e)
    return out


def near_b_hosts(points: list, where: list, window: float) -> dict[int, int]:
    """For each near-Type-B point beside an exact S1 point on the same chains, that S1's index.

    ``points`` are :class:`sc.PointClass`-like (``kind``, ``near``, ``relation``,
    ``chains``), ``where`` their positions along the curve (arc length or time). Shared by
    ``classify`` and ``track`` so that both report one place once.
    """
    hosts = {}
    for i, p in enumerate(points):
        if not (p.near and p.relation == "B"):
            continue
        for j, h in enumerate(points):
            beside = abs(where[j] - where[i]) < window and set(p.chains) <= set(h.chains)
            if h.kind == "S1" and not h.near and beside:
                hosts[i] = j
                break
    return hosts


def fold_beside_s1(events: list, where: list, window: float, near_tol: float) -> list:
    """``events`` without the near-Type-B ones beside an exact S1 (:func:`near_b_hosts`); each
    such S1 gets a ``note`` saying how close to Type B it is. Events are dataclasses with
    ``point`` (an :class:`sc.PointClass`) and ``note``; shared by classify and track."""
    hosts = near_b_hosts([e.point for e in events], where, window)
    notes = {}
    for i, j in hosts.items():
        nu = min(events[i].point.measure, events[j].point.values.get("nu", np.inf))
        label = events[i].point.label
        notes[j] = f"close to Type B ({label}, nu measure {nu:.3g} < {near_tol:g})"
    return [
        dataclasses.replace(e, note=notes[k]) if k in notes else e
        for k, e in enumerate(events)
        if k not in hosts
    ]
