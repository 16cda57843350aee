"""How a trace ends: closure, leaving ``s_range``, a Type B stall, numerical failure.

Helpers of :func:`sccli.curve.classify.classify`; each stop candidate is a tuple
``(arc, status, message, u)`` with ``u`` the scaled point where the trace ends.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sccli.core.text import vector
from sccli.curve.events import Event
from sccli.curve.trace import Curve, Piece, Sample


@dataclass(frozen=True)
class Termination:
    """How the trace in one direction ended."""

    direction: int
    status: str
    message: str
    q: np.ndarray
    arc: float

    def to_dict(self) -> dict:
        return {
            "direction": self.direction,
            "status": self.status,
            "message": self.message,
            "s": float(self.q[0]),
            "theta": [float(x) for x in self.q[1:]],
            "arc": float(self.arc),
        }


def periods(curve: Curve) -> np.ndarray:
    """Period of each scaled coordinate: the path's period in ``s`` (``inf`` unless it is
    closed), ``2 pi c_i`` for angles, ``inf`` for other actuators."""
    per = 2 * np.pi * curve.scale if curve.mechanism.periodic else np.full_like(curve.scale, np.inf)
    per[0] = getattr(curve.path, "period", np.inf) * curve.scale[0]
    return per


def stall_message(e: Event) -> str:
    return (
        f"tracking stalls here: {e.kind} (Type B, nu = 0, chains {list(e.chains)}); "
        "the flow qdot = b nu has a stationary point"
    )


def closure(piece: Piece, first: Sample, periods: np.ndarray) -> list:
    """A stop where the piece passes back through the start with the same orientation."""
    a = piece.a
    target = first.u.copy()
    finite = np.isfinite(periods)
    target[finite] += periods[finite] * np.round((a.u[finite] - target[finite]) / periods[finite])
    w = target - a.u
    along = float(w @ piece.normal)
    lam = along / piece.length
    off = float(np.linalg.norm(w - along * piece.normal))
    if not (0.0 <= lam <= 1.0 and off <= 0.3 * piece.length and a.tangent @ first.tangent > 0):
        return []
    # confirm: the curve point on the hyperplane through the start is the start itself
    if float(np.linalg.norm(piece.point(lam) - target)) <= 1e-6 * piece.curve.length:
        arc = abs(piece.arc(lam))
        return [(arc, "closed", f"closed curve: back at the start after arc length {arc:.6g}",
                 target)]  # fmt: skip
    return []


def range_exit(curve: Curve, piece: Piece, lo: float, hi: float) -> list:
    s_b = piece.b.q[0]
    if lo <= s_b <= hi:
        return []
    from sccli.core.brent import brentq

    bound = hi if s_b > hi else lo
    lam = brentq(lambda x: curve.to_q(piece.point(x))[0] - bound, 0.0, 1.0, xtol=1e-13)
    msg = f"left s_range [{lo:g}, {hi:g}]"
    return [(abs(piece.arc(lam)), "left_s_range", msg, piece.point(lam))]


def collapse(curve: Curve, a: Sample, reason: str, direction: int, tol: float):
    q = a.q
    where = f"s = {q[0]:.6g}, theta = {vector(q[1:])}, arc length {abs(a.arc):.6g}"
    if float(a.m.nu) < tol:
        msg = f"tracking stalls here: nu = 0 (Type B) at {where}"
        return Termination(direction, "stalled", msg, q, a.arc)
    return Termination(direction, "failed", f"numerical failure at {where}: {reason}", q, a.arc)
