"""What each singular passage of a run demands of the motors.

The platform measure ``sigma_p`` is the core's ``p`` measure
(:func:`sccli.core.platform.platform_measures`: the smallest singular value of ``D_p phi`` with
unit rows on the weighted twist); ``v`` is its singular twist
(:func:`sccli.core.platform.platform_direction`), the motion the platform could make with the
motors locked. ``A^T lambda =
-w_net`` has a bounded solution as ``sigma_p -> 0`` only if ``v . w_net -> 0`` (the net
wrench lies in the range of ``D_p phi^T``, the consistency condition); otherwise
``|lambda|`` and the torques grow like ``1 / sigma_p``.

* **S1** (``d_kk = 0``, ``D_p phi`` regular): ``lambda`` is bounded and ``tau_k =
  -d_kk lambda_k + ...`` stays bounded: the passage is feasible.
* **S2** (the path tangent in the null space of ``D_p phi``) and **P** (``D_p phi`` singular):
  ``|tau| ~ K / sigma_p``; at an exact point (``sigma_p < tol``) the passage is feasible only
  when the consistency condition holds there (``|v . w_net| / |w_net|`` below
  :data:`CONSISTENT`), and a band ``sigma_p >= delta`` around it demands about
  ``K / delta``.

Platform singularities are the tracked run's events of kind ``P`` (located by
:mod:`sccli.motion.passages`); every event gets a verdict.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sccli.core import platform, sc
from sccli.dynamics import torques as tq
from sccli.dynamics.rates import flow_acceleration, tangent_rate
from sccli.motion.controller import sc_rate

#: ``|v . w_net| / |w_net|`` below this: the wrench is balanced along the singular direction.
CONSISTENT = 1e-6
#: Bands ``sigma_p >= delta`` reported around each S2 / P point.
BANDS = (1e-1, 1e-2, 1e-3)
#: Event kinds judged by the platform measure.
PLATFORM_KINDS = ("S2", "P")


@dataclass(frozen=True)
class Verdict:
    """The torques a passage demands, and whether it is feasible.

    Attributes
    ----------
    t : float
    label : str
        Event label (``S1``, ``near-S2``, ``P``, ...).
    tau : ndarray, shape (n,)
        Efforts at the event (inverse dynamics).
    platform_measure : float
        ``sigma_p`` there.
    consistency : float or None
        ``|v . w_net| / |w_net|`` (S2 and P only).
    growth : float or None
        ``K = max|tau| sigma_p``: the efforts near the point scale like ``K / sigma_p``.
    bands : dict
        ``{delta: K / delta}``, the effort a pass at ``sigma_p = delta`` demands.
    feasible : bool
    text : str
    """

    t: float
    label: str
    tau: np.ndarray
    platform_measure: float
    consistency: float | None
    growth: float | None
    feasible: bool
    text: str
    bands: dict = field(default_factory=dict)
    short: str = ""

    def to_dict(self) -> dict:
        return {
            "t": self.t,
            "label": self.label,
            "tau": self.tau.tolist(),
            "platform_measure": self.platform_measure,
            "consistency": self.consistency,
            "growth": self.growth,
            "bands": {f"{k:g}": v for k, v in self.bands.items()},
            "feasible": self.feasible,
            "verdict": self.text,
            "short": self.short,
        }


def platform_measure(lin: sc.Linearization):
    """``(sigma_p, v)`` at one point (no batch axis): the platform measure and singular twist."""
    return float(platform.platform_measures(lin)[0]), platform.platform_direction(lin).twist


def state_at(mechanism, path, run, t: float, q: np.ndarray):
    """``(q, qdot)`` of the flow at one point: eq. 19 recomputed there."""
    lin = sc.linearize(mechanism, path, q)
    return q, sc_rate(lin, run.b(t), run.gain, run.normalize)


def efforts_at(mechanism, path, model, run, t: float, q: np.ndarray):
    """``(tau, lambda, w_net, lin)`` at one point of the flow (inverse dynamics)."""
    q, qdot = state_at(mechanism, path, run, t, q)
    tt, qq, qd = np.array([t]), q[None], qdot[None]
    qddot = flow_acceleration(mechanism, path, run, tt, qq, qd)
    lin = sc.linearize(mechanism, path, qq)
    xi = lin.tangent * qd[:, :1]
    xi_rate = tangent_rate(path, qq[:, 0]) * qd[:, :1] ** 2 + lin.tangent * qddot[:, :1]
    tau, lam, state = tq.efforts(mechanism, model, lin, path.gamma(qq[:, 0]), xi, xi_rate,
                                 qd[:, 1:], qddot[:, 1:])  # fmt: skip
    w_net = model.wrench(qq[:, 0]) + state.gravity - state.inertial
    return tau[0], lam[0], w_net[0], lin


def judge(mechanism, path, model, run, t: float, q, label: str, tol=sc.TOL) -> Verdict:
    """The :class:`Verdict` of a passage at ``(t, q)`` labelled ``label``."""
    tau, lam, w_net, _ = efforts_at(mechanism, path, model, run, t, q)
    sigma, v = platform_measure(sc.linearize(mechanism, path, np.asarray(q, dtype=float)))
    kind = label.removeprefix("near-")
    peak = float(np.max(np.abs(tau)))
    if kind not in PLATFORM_KINDS:
        text = (f"{label}: D_p phi regular (platform measure {sigma:.3g}); the torques stay"
                f" bounded, max |tau| = {peak:.4g}")  # fmt: skip
        ok = bool(np.isfinite(peak))
        return Verdict(t, label, tau, sigma, None, None, ok, text, short="bounded")
    norm = float(np.linalg.norm(w_net))
    consistency = abs(float(v @ w_net)) / norm if norm > 0 else 0.0
    growth = peak * sigma
    bands = {d: growth / d for d in BANDS}
    exact = sigma < tol
    balanced = consistency < CONSISTENT
    if exact and not balanced:
        text = (
            f"{label}: exact platform singularity and the net wrench is not balanced along"
            f" the singular direction (|v.w|/|w| = {consistency:.3g}): the holding torque"
            f" is unbounded; a band sigma_p >= 1e-2 demands about {bands[1e-2]:.3g}"
        )
    elif exact:
        text = (
            f"{label}: exact platform singularity with the net wrench balanced along the"
            f" singular direction (|v.w|/|w| = {consistency:.2g}): passing is feasible,"
            f" max |tau| = {peak:.4g}"
        )
    else:
        text = (f"{label}: platform measure {sigma:.3g}; chain forces grow like 1/measure"
                f" (max |tau| = {peak:.4g} = {growth:.3g} / {sigma:.3g}); consistency"
                f" |v.w|/|w| = {consistency:.3g}")  # fmt: skip
    feasible = bool(np.isfinite(peak)) and (balanced or not exact)
    if exact:
        short = "feasible: wrench balanced" if balanced else "unbounded: wrench not balanced"
    else:
        short = f"grows like {growth:.3g} / measure"
    return Verdict(t, label, tau, sigma, consistency, growth, feasible, text, bands, short)


def verdicts(mechanism, path, model, run, result, tol=sc.TOL) -> list[Verdict]:
    """A :class:`Verdict` for every event of ``result`` (S1-S4, S2 and P, near or exact)."""
    return [judge(mechanism, path, model, run, e.t, e.q, e.point.label, tol) for e in result.events]
