"""Profiles ``b(t)`` for the scale factor of the null space term (paper eq. 8, 19).

``b`` sets the speed along the path-induced curve, ``nu`` its direction (eq. 8). A
profile is a small frozen object with ``__call__(t) -> float`` that works on plain
floats (it runs inside the integrator's inner loop), ``values(t)`` that gives the same
numbers on an array of times (the recorded samples), ``constant`` (its value when it does
not depend on ``t``, else None) and ``describe()``.

New profiles register in :data:`PROFILES`; the scenario key ``run.b.profile`` picks one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def smoothstep5(x: float) -> float:
    """Fifth-order ramp ``10 x^3 - 15 x^4 + 6 x^5`` on ``[0, 1]``, clamped outside.

    Zero first and second derivatives at both ends (smooth acceleration, paper 6.2).
    """
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    return x * x * x * (10.0 + x * (-15.0 + 6.0 * x))


def smoothstep5_values(x: np.ndarray) -> np.ndarray:
    """:func:`smoothstep5` at every element of ``x`` (the same operations, so the same bits)."""
    inner = np.clip(x, 0.0, 1.0)
    ramp = inner * inner * inner * (10.0 + inner * (-15.0 + 6.0 * inner))
    return np.where(x <= 0.0, 0.0, np.where(x >= 1.0, 1.0, ramp))


@dataclass(frozen=True)
class Constant:
    """``b(t) = sign * value`` (the paper's five-bar run, section 6.1)."""

    value: float
    sign: int = 1

    def __call__(self, t: float) -> float:
        return self.sign * self.value

    @property
    def constant(self) -> float:
        return self.sign * self.value

    def values(self, t: np.ndarray) -> np.ndarray:
        return np.full(np.shape(t), self.sign * self.value)

    def describe(self) -> str:
        return f"constant {self.sign * self.value:g}"


@dataclass(frozen=True)
class Quintic:
    """``b(t) = sign * value * r(t)``: quintic ramp up over ``up`` s, down over the last ``down`` s.

    ``r`` is :func:`smoothstep5` of ``t / up`` in ``[0, up]``, 1 in the middle and
    :func:`smoothstep5` of ``(duration - t) / down`` in ``[duration - down, duration]``
    (the paper's HEXA run, section 6.2, ramps over the first and last 2 s).
    A zero ramp length means no ramp at that end.
    """

    value: float
    up: float
    down: float
    duration: float
    sign: int = 1

    def __call__(self, t: float) -> float:
        r = 1.0
        if self.up > 0.0 and t < self.up:
            r = smoothstep5(t / self.up)
        if self.down > 0.0 and t > self.duration - self.down:
            r = min(r, smoothstep5((self.duration - t) / self.down))
        return self.sign * self.value * r

    constant = None

    def values(self, t: np.ndarray) -> np.ndarray:
        """``b`` at every time of ``t`` (shape ``(m,)``), as :meth:`__call__` computes it."""
        t = np.asarray(t, dtype=float)
        r = np.ones_like(t)
        if self.up > 0.0:
            r = np.where(t < self.up, smoothstep5_values(t / self.up), r)
        if self.down > 0.0:
            end = np.minimum(r, smoothstep5_values((self.duration - t) / self.down))
            r = np.where(t > self.duration - self.down, end, r)
        return self.sign * self.value * r

    def describe(self) -> str:
        return f"quintic {self.sign * self.value:g}, ramps {self.up:g} s up / {self.down:g} s down"


#: b(t) profiles by the name used in ``run.b.profile``.
PROFILES = {"constant": Constant, "quintic": Quintic}
