"""Predictor-corrector continuation of the path-induced curve ``eta(q) = 0`` (paper eq. 6, 8).

The curve is traced in *scaled* augmented coordinates

    u = (c_s s, c_1 theta_1, ..., c_n theta_n),

with ``c_s = |gamma'(s_0)|`` (weighted twist norm at the start; 1 for a line with a unit
direction) and ``c_i`` the actuator length scale of chain ``i`` (the arm length of a rotary
leg). Each coordinate of ``u`` is then a length: how far the output link moves along its path,
and how far each actuated arm's tip moves on its arc. Arc length along the curve is measured in
``u`` (so it has the unit of length) and so are steps and tolerances. Arc length is summed
from chords with the circular-arc correction ``chord (1 + angle^2 / 24)``: it serves to order
and place events and is accurate to about 1e-3 relative, not to the 1e-10 of event ``s``.

In ``u`` the augmented Jacobian is ``J_u = J S^-1`` and its null space function is
``nu_u = S nu`` with ``S = diag(c_s, c_1, ..., c_n)``: the direction field of eq. 8, rescaled.

Predictor: a step ``h`` along the oriented unit tangent ``t = sigma nu_u / |nu_u|``; ``sigma``
is chosen at every point so that ``t`` is continuous (``t . t_prev > 0``). ``sigma`` flips
exactly where ``nu`` passes through zero along the curve: at a simple bifurcation (Type B).
The predictor adds ``h^2/2`` times the curvature vector estimated from the last two tangents.
Corrector: Newton with the minimum-norm step ``du = -J_u^+ eta``. Step size: scaled after each
step so that the tangent turns by about ``MAX_ANGLE / 2`` (at most doubled), halved after a
rejected step (corrector failed, or the tangent turned by more than ``MAX_ANGLE``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

from sccli.core import sc

#: Largest turn of the tangent (rad) accepted in one step.
MAX_ANGLE = 0.25
#: Largest turn where the ``nu`` measure is at least ``NEAR_B`` at both ends of the step: far
#: from any Type B point, so no other branch is near for the corrector to jump to.
FAR_ANGLE = 0.9
NEAR_B = 0.1
#: Newton iterations allowed in one corrector run.
MAX_NEWTON = 8
#: Which of classify's tests a step can fire (the compiled stepper says which; a step taken
#: in Python: all): a sign change (S1, Type B, P), a minimum of a measure, the closure of the
#: curve, leaving the path's range or the arc length limit.
SIGNS, MINIMA, NEAR_START, BOUNDS = 1, 2, 4, 8
ALL_TESTS = SIGNS | MINIMA | NEAR_START | BOUNDS


@dataclass(slots=True)
class Sample:
    """One accepted point of the traced curve; a read-only record (not frozen: a classify
    builds one per step, and a frozen dataclass's ``__init__`` costs four times as much).

    Attributes
    ----------
    u, q : ndarray, shape (n+1,)
        Scaled and plain augmented coordinates.
    arc : float
        Arc length from the start (in ``u``; negative on the ``-1`` side of a two-sided trace).
    tangent : ndarray, shape (n+1,)
        Oriented unit tangent in ``u``.
    sigma : int
        ``tangent = sigma * nu_u / |nu_u|``.
    nu0 : float
        ``nu_0 = det J_theta`` (raw, unoriented).
    m : sc.Measures
        Scale-free measures at the point.
    """

    u: np.ndarray
    q: np.ndarray
    arc: float
    tangent: np.ndarray
    sigma: int
    nu0: float
    m: sc.Measures
    eta: np.ndarray | None = None

    @property
    def sdot_sign(self) -> float:
        """Sign of the tangent's ``s`` component (``+1``: ``s`` increases along the trace)."""
        return float(np.sign(self.tangent[0]))


class Curve:
    """The path-induced curve of one mechanism and path, in scaled coordinates."""

    def __init__(self, mechanism, path, q0, compiled=None):
        self.mechanism, self.path = mechanism, path
        #: :class:`sccli.kernels.trace.CompiledCurve` serving the inner loops, or None (numpy)
        self.compiled = None
        q0 = np.asarray(q0, dtype=float)
        speed = np.linalg.norm(path.tangent(q0[0]) * mechanism.twist_weights)
        self.scale = np.concatenate([[speed], np.asarray(mechanism.actuator_scale, float)])
        self.length = float(np.mean(self.scale))
        self.xtol = 1e-11 * self.length
        # |eta| below which a Newton iterate counts as on the curve: eta is quadratic in
        # lengths for rod legs, so the squared length scale times a small factor.
        self.eta_tol = 1e-13 * self.length**2
        if compiled is not None:
            self.compiled = compiled(self)

    def off(self, eta: np.ndarray) -> bool:
        """``eta`` too large for a point counted as on the curve."""
        return bool(np.abs(eta).max() > 1e3 * self.eta_tol)

    def to_q(self, u: np.ndarray) -> np.ndarray:
        return u / self.scale

    def to_u(self, q: np.ndarray) -> np.ndarray:
        return np.asarray(q, dtype=float) * self.scale

    def lin(self, u: np.ndarray) -> sc.Linearization:
        if self.compiled is not None:
            return self.compiled.lin(u)
        return sc.linearize(self.mechanism, self.path, self.to_q(u))

    def nu(self, u: np.ndarray) -> np.ndarray:
        """``lin(u).nu()``: the null space function at ``u`` (plain, not scaled)."""
        if self.compiled is not None:
            return self.compiled.nu(u)
        return self.lin(u).nu()

    def residual(self, u: np.ndarray):
        """``eta`` and ``J_u`` at ``u``, straight from ``Mechanism.linearize`` (the corrector's
        inner loop; :func:`sccli.core.sc.linearize` builds the same plus what measures need)."""
        if self.compiled is not None:
            return self.compiled.residual(u)
        q = u / self.scale
        eta, d_pose, d_theta = self.mechanism.linearize(self.path.gamma(q[0]), q[1:])
        J = np.empty((len(eta), len(u)))
        J[:, 0] = d_pose @ self.path.tangent(q[0])
        if self.mechanism.diagonal:
            J[:, 1:] = np.diag(d_theta)
        else:
            J[:, 1:] = d_theta
        return eta, J / self.scale

    def newton(self, u: np.ndarray, max_first: float = np.inf):
        """Minimum-norm Newton corrector from ``u`` onto ``eta = 0``.

        Returns ``(u, ok, steps, moved)``; ``ok`` is False when it did not converge within
        :data:`MAX_NEWTON` iterations, diverged, or its first step exceeded ``max_first``.
        """
        if self.compiled is not None:
            return self.compiled.newton(u, max_first)
        u = np.array(u, dtype=float)
        start, last = u.copy(), np.inf
        for k in range(MAX_NEWTON):
            eta, J = self.residual(u)
            if k and last <= 3e-6 * self.length and np.abs(eta).max() <= self.eta_tol:
                return u, True, k, float(np.linalg.norm(u - start))
            try:
                du = -J.T @ np.linalg.solve(J @ J.T, eta)
            except np.linalg.LinAlgError:
                return u, False, k, 0.0
            size = float(np.linalg.norm(du))
            if not np.isfinite(size) or (k == 0 and size > max_first) or size > 2 * last:
                return u, False, k, 0.0
            u += du
            # Quadratic convergence: after a step this small the error is below ~xtol, so
            # stop without another evaluation (the caller's sample checks eta there).
            if size <= self.xtol or (k and size <= 1e-7 * self.length):
                return u, True, k + 1, float(np.linalg.norm(u - start))
            last = size
        return u, False, MAX_NEWTON, 0.0

    def bordered_newton(self, u: np.ndarray, normal: np.ndarray, iters: int = 30) -> np.ndarray:
        """Newton onto ``eta = 0`` within the hyperplane through ``u`` normal to ``normal``.

        Used to parametrise a short piece of the curve for event location. Near a
        bifurcation point the bordered matrix ``[J_u; normal^T]`` becomes singular and Newton
        slows down; it then returns its best point after ``iters`` iterations.
        """
        if self.compiled is not None:
            return self.compiled.bordered_newton(u, normal, iters)
        u = np.array(u, dtype=float)
        rhs = np.zeros(len(u))
        last = np.inf
        for _ in range(iters):
            eta, J = self.residual(u)
            if last <= 3e-6 * self.length and np.abs(eta).max() <= self.eta_tol:
                break
            rhs[:-1] = -eta
            try:
                du = np.linalg.solve(np.vstack([J, normal]), rhs)
            except np.linalg.LinAlgError:
                break
            u += du
            last = float(np.linalg.norm(du))
            if last <= self.xtol or last <= 1e-8 * self.length:
                break  # converged (quadratically: the error left is far below xtol)
        return u

    def sample(self, u, arc: float, previous: np.ndarray | None, sign: int = 1, lin=None):
        """A :class:`Sample` at ``u``, its tangent oriented along ``previous`` (or ``sign``).

        ``lin``: the linearization at ``u`` if already evaluated.
        """
        lin = lin if lin is not None else self.lin(u)
        nu = lin.nu()
        nu_u = nu * self.scale
        size = norm_seq(nu_u)
        direction = nu_u / size if size > 0 else np.zeros_like(nu_u)
        sigma = sign if previous is None else (1 if dot_seq(direction, previous) >= 0 else -1)
        m = sc.measures(lin)
        return Sample(u, self.to_q(u), arc, sigma * direction, sigma, float(nu[0]), m, lin.eta)


def start_sigma(curve: Curve, u0: np.ndarray, direction: int) -> int:
    """Orientation that starts towards increasing ``s`` (``direction=+1``) or decreasing ``s``.

    At a start where the tangent's ``s`` component vanishes (an S1 point) ``direction`` picks
    the sign of ``nu`` itself, as the sign of ``b`` does in eq. 8.
    """
    probe = curve.sample(u0, 0.0, None)
    if abs(probe.tangent[0]) > 1e-9:
        return direction * int(np.sign(probe.tangent[0]))
    return direction


class Stepper:
    """Adaptive predictor-corrector stepping along a :class:`Curve`.

    Parameters
    ----------
    curve : Curve
    first : Sample
        The start point (on the curve) with its oriented tangent.
    h_max : float
        Largest step (scaled arc length).
    arc_sign : int
        ``+1``, or ``-1`` to count arc length negative (the backward side of a trace).
    """

    def __init__(self, curve: Curve, first: Sample, h_max: float, arc_sign: int = 1):
        self.curve = curve
        self.last = first
        self.h_max = h_max
        self.h = h_max / 8
        self.h_min = 1e-9 * curve.length
        self.arc_sign = arc_sign
        self.cos_max = np.cos(MAX_ANGLE)
        self.cos_far = np.cos(FAR_ANGLE)
        self.bend = np.zeros_like(first.u)  # curvature vector estimate for the predictor

    def advance(self) -> tuple[Sample | None, str]:
        """The next accepted sample, or ``(None, reason)`` when the step size collapses."""
        prev = self.last
        reason = ""
        while self.h >= self.h_min:
            h = self.h
            guess = prev.u + h * prev.tangent + (0.5 * h * h) * self.bend
            u, ok, steps, _ = self.curve.newton(guess, max_first=0.5 * h)
            if not ok:
                reason = "the corrector did not converge onto eta = 0"
                self.h = 0.5 * h
                continue
            chord = norm_seq(u - prev.u)
            new = self.curve.sample(u, 0.0, prev.tangent)
            if self.curve.off(new.eta):
                reason = "the corrector did not converge onto eta = 0"
                self.h = 0.5 * h
                continue
            cos = abs(dot_seq(new.tangent, prev.tangent))
            limit = self.cos_max if min(prev.m.nu, new.m.nu) < NEAR_B else self.cos_far
            # On a smooth arc the chord turns half as much as the tangent; a chord at a larger
            # angle to either end tangent means the corrector landed on another branch.
            along = (u - prev.u) / chord
            bent = min(abs(dot_seq(along, prev.tangent)), abs(dot_seq(along, new.tangent)))
            bent = bent < limit
            if cos < limit or bent or not 0.5 * h <= chord <= 1.5 * h:
                reason = "the curve turns too sharply for the step size"
                self.h = 0.5 * h
                continue
            angle = math.acos(min(cos, 1.0))  # libm, as the compiled loop
            arc = prev.arc + self.arc_sign * chord * (1.0 + angle**2 / 24.0)
            new = replace(new, arc=arc)
            # next step: aim at a turn of about half MAX_ANGLE (the turn grows like h)
            target = MAX_ANGLE if min(prev.m.nu, new.m.nu) < NEAR_B else FAR_ANGLE
            grow = min(2.0, 0.5 * target / max(angle, 1e-12))
            self.h = min(max(grow, 0.5) * h if steps <= 3 else min(grow, 1.0) * h, self.h_max)
            self.bend = (new.tangent - prev.tangent) / chord
            self.last = new
            return new, ""
        return None, reason or "step size collapsed"

    def retry(self, a: Sample, h: float) -> None:
        """Step again from ``a`` with step ``h`` (the last step jumped to another branch)."""
        self.last, self.h = a, h


class Piece:
    """The curve between two consecutive samples, parametrised by ``lam`` in ``[0, 1]``.

    ``point(lam)`` is the curve point on the hyperplane normal to the chord at the fraction
    ``lam`` of the chord: a cubic Hermite guess (end tangents scaled by the chord length) is
    pulled onto ``eta = 0`` by :meth:`Curve.bordered_newton`.
    """

    def __init__(self, curve: Curve, a: Sample, b: Sample):
        self.curve, self.a, self.b = curve, a, b
        self._seen: dict[float, np.ndarray] = {}

    # The geometry is computed when first asked for: of the pieces a trace step makes for its
    # stop tests most are never evaluated.
    @cached_property
    def chord(self) -> np.ndarray:
        """``b.u - a.u``."""
        return self.b.u - self.a.u

    @cached_property
    def length(self) -> float:
        """The chord's length."""
        return norm_seq(self.chord)

    @cached_property
    def normal(self) -> np.ndarray:
        """The unit chord."""
        return self.chord / self.length

    @cached_property
    def ta(self) -> np.ndarray:
        """The start tangent scaled by the chord length (the Hermite guess's)."""
        return self.a.tangent * self.length

    @cached_property
    def tb(self) -> np.ndarray:
        """The end tangent scaled by the chord length."""
        return self.b.tangent * self.length

    def guess(self, lam: float) -> np.ndarray:
        l2, l3 = lam * lam, lam * lam * lam
        u = (
            (2 * l3 - 3 * l2 + 1) * self.a.u
            + (l3 - 2 * l2 + lam) * self.ta
            + (-2 * l3 + 3 * l2) * self.b.u
            + (l3 - l2) * self.tb
        )
        return u + (lam * self.length - dot_seq(self.normal, u - self.a.u)) * self.normal

    def point(self, lam: float) -> np.ndarray:
        """The curve point at ``lam``. Once points close on both sides have been computed
        (as in root finding and minimisation), the guess interpolates between them."""
        if lam <= 0.0:
            return self.a.u
        if lam >= 1.0:
            return self.b.u
        if lam in self._seen:
            return self._seen[lam]
        lo = max((x for x in self._seen if x < lam), default=0.0)
        hi = min((x for x in self._seen if x > lam), default=1.0)
        if hi - lo < 0.05:
            ulo, uhi = self.point(lo), self.point(hi)
            w = (lam - lo) / (hi - lo)
            guess = ulo + w * (uhi - ulo)
            guess += (lam * self.length - dot_seq(self.normal, guess - self.a.u)) * self.normal
        else:
            guess = self.guess(lam)
        u = self.curve.bordered_newton(guess, self.normal)
        self._seen[lam] = u
        return u

    def arc(self, lam: float) -> float:
        """Arc length at ``lam`` (linear in ``lam`` between the end samples)."""
        return self.a.arc + lam * (self.b.arc - self.a.arc)


def dot_seq(a: np.ndarray, b: np.ndarray) -> float:
    """``a . b`` summed in order (numpy sums fewer than eight terms in order; BLAS's ``@``
    need not), as the compiled tracer and location loops do
    (:mod:`sccli.kernels.compiled.trace`, :mod:`~sccli.kernels.compiled.locate`): both then
    compute the same points to the last bit."""
    return float((a * b).sum())


def norm_seq(a: np.ndarray) -> float:
    """``|a|`` as :func:`dot_seq` sums."""
    return math.sqrt(dot_seq(a, a))
