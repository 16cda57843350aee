"""The scenario's ``run:`` block: validated settings for ``scp track`` and ``scp compare``.

Format (every key optional)::

    run:
      duration: 14.0          # s, > 0
      b: 1.0                  # a number (constant b), or a mapping:
      # b: {profile: quintic, value: 3.0e6, ramp: [2, 2], sign: +1}
      gain: 10.0              # Lambda: a positive number, or one per chain (diagonal)
      rate: 1000.0            # Hz: RK4 step, and the sampling rate of the output
      integrator: rk4         # rk4 (fixed step) or adaptive (solve_ivp, dense output)
      normalize: false        # use nu/|nu|, so that b is the speed along the curve
      transient: 3.0          # s: |eta| after this time is the tracking error
      rtol: 1.0e-10           # adaptive integrator only
      atol: 1.0e-12
      dynamics: false         # also compute the motor torques (needs inertial data)
      branch: stall           # at a Type B point: stall, continue, switch, or a list with
                              # one choice per encounter, e.g. [switch, continue]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sccli.motion.integrate import INTEGRATORS
from sccli.motion.profiles import PROFILES, Constant, Quintic
from sccli.spec.fields import Field
from sccli.spec.registry import defaults, keys

_KEYS = keys("run")
_B_KEYS = keys("run.b")

#: Most control steps one run may take (1e7 steps of RK4 is about a minute for a five-bar).
MAX_STEPS = 10_000_000

#: Defaults of the ``run`` block (:data:`sccli.spec.registry.BLOCKS`).
DEFAULTS = defaults("run")


@dataclass(frozen=True)
class RunSettings:
    """Validated tracking settings.

    Attributes
    ----------
    duration, rate, transient : float
        Seconds, Hz, seconds.
    b : profile (see :mod:`sccli.motion.profiles`)
    gain : ndarray, shape (n,)
        Diagonal of the positive definite gain ``Lambda`` (eq. 17, 19).
    integrator : str
        A key of :data:`sccli.motion.integrate.INTEGRATORS`.
    """

    duration: float
    b: object
    gain: np.ndarray
    rate: float
    integrator: str
    normalize: bool
    transient: float
    rtol: float
    atol: float
    branch: tuple = ("stall",)
    dynamics: bool = False

    @property
    def step(self) -> float:
        return 1.0 / self.rate

    def to_dict(self) -> dict:
        return {
            "duration": self.duration,
            "b": self.b.describe(),
            "gain": self.gain.tolist(),
            "rate": self.rate,
            "integrator": self.integrator,
            "normalize": self.normalize,
            "transient": self.transient,
            "branch": list(self.branch),
        }


def run_settings(f: Field, n: int) -> RunSettings:
    """Validate a ``run`` block for a mechanism with ``n`` chains."""
    f.mapping(_KEYS)

    def get(key):
        return f.get(key, DEFAULTS[key])

    duration = get("duration").positive()
    rate = get("rate").positive()
    if rate * duration < 1.0:
        raise get("rate").error(
            f"rate {rate:g} Hz gives no step within duration {duration:g} s; raise the rate"
        )
    if rate * duration > MAX_STEPS:
        raise get("duration").error(
            f"{duration:g} s at {rate:g} Hz is {rate * duration:.3g} control steps; at most"
            f" {MAX_STEPS:.0e} (shorten the run or lower the rate)"
        )
    # default: 3 s (the paper's five-bar settles within it), at most half of a shorter run
    transient = f["transient"].number() if f.has("transient") else min(3.0, duration / 2)
    if not 0 <= transient < duration:
        raise f.get("transient").error(
            f"expected a number >= 0 and below the duration ({duration:g} s), got {transient:g}"
        )
    return RunSettings(
        duration=duration,
        b=b_profile(get("b"), duration),
        gain=gain(get("gain"), n),
        rate=rate,
        integrator=get("integrator").choice(sorted(INTEGRATORS)),
        normalize=get("normalize").boolean(),
        transient=transient,
        rtol=get("rtol").positive(),
        atol=get("atol").positive(),
        dynamics=get("dynamics").boolean(),
        branch=branch_plan(f.get("branch", "stall")),
    )


#: Choices of ``run.branch`` (see :mod:`sccli.branches.passage`).
BRANCH_CHOICES = ("stall", "continue", "switch")


def branch_plan(f: Field) -> tuple:
    """``run.branch``: one choice, or a non-empty list with one choice per Type B encounter."""
    if isinstance(f.value, list):
        if not f.value:
            raise f.error("expected a choice or a non-empty list of choices, got []")
        return tuple(f[i].choice(BRANCH_CHOICES) for i in range(len(f.value)))
    return (f.choice(BRANCH_CHOICES),)


def gain(f: Field, n: int) -> np.ndarray:
    """``Lambda`` as its diagonal, shape ``(n,)``; refuses a gain that is not positive definite."""
    if isinstance(f.value, list):
        values = f.vector(n)
        for i, x in enumerate(values):
            if x <= 0:
                raise f[i].error(
                    f"gain must be positive definite: expected a positive number, got {x:g}"
                )
        return values
    x = f.number()
    if x <= 0:
        raise f.error(
            "gain must be positive definite: expected a positive number"
            f" (or {n} of them, one per chain), got {x:g}"
        )
    return np.full(n, x)


def b_profile(f: Field, duration: float):
    """A number (constant ``b``) or ``{profile, value, ramp: [up, down], sign}``."""
    if not isinstance(f.value, dict):
        return Constant(_nonzero(f))
    f.mapping(_B_KEYS)
    kind = f.get("profile", defaults("run.b")["profile"]).choice(sorted(PROFILES))
    value = _nonzero(f["value"])
    sign = f.get("sign", defaults("run.b")["sign"]).sign()
    if kind == "constant":
        if f.has("ramp"):
            raise f["ramp"].error("a constant profile has no ramps; use profile: quintic")
        return Constant(value, sign)
    r = f["ramp"]
    if not isinstance(r.value, list) or len(r.value) != 2:
        raise r.error(f"expected [up, down] ramp durations in s, got {r.value!r}")
    up, down = r[0].number(), r[1].number()
    if up < 0 or down < 0:
        raise r.error(f"ramp durations must be >= 0, got [{up:g}, {down:g}]")
    if up + down > duration:
        raise r.error(
            f"ramps up {up:g} s + down {down:g} s = {up + down:g} s do not fit in the run's"
            f" duration ({duration:g} s, run.duration or --duration)"
        )
    return Quintic(value, up, down, duration, sign)


def _nonzero(f: Field) -> float:
    x = f.number()
    if x == 0:
        raise f.error("b = 0 gives no motion along the path; expected a non-zero number")
    return x
