"""The methods a user would otherwise reach for, on the same path.

Both command a time law ``s(t)`` (constant path speed ``v`` reached by a quintic ramp
over ``ramp`` seconds) and feed back the error like eq. 19 does:

* resolved rate: ``thetadot = -J_theta^{-1} (j_s sdot + Lambda eta)``; its joint speeds
  grow without bound where ``det J_theta -> 0`` (S1);
* damped least squares (DLS): ``thetadot = -(J_theta^T J_theta + mu^2 I)^{-1} J_theta^T
  (j_s sdot + Lambda eta)`` with the usual variable damping (``mu > 0`` only where the
  smallest singular value of ``J_theta`` is below ``damping_region``, Nakamura and
  Hanafusa 1986); bounded, but it leaves the path near S1.

The state is ``q = (s, theta)`` with ``sdot`` given by the time law, so the same
integrators and result object serve all methods. A baseline that fails is a result:
its run ends with a status and its :func:`assess` row says how it failed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sccli.core import sc
from sccli.motion.integrate import INTEGRATORS
from sccli.motion.kernels import point_kernel
from sccli.motion.profiles import smoothstep5
from sccli.motion.result import TrackResult


@dataclass(frozen=True)
class TimeLaw:
    """``s(t) = s0 + sign v G(t)``, ``sdot = sign v r(t/ramp)`` with the quintic ramp ``r``."""

    s0: float
    speed: float
    ramp: float
    sign: int = 1

    def sdot(self, t: float) -> float:
        r = smoothstep5(t / self.ramp) if self.ramp > 0 else 1.0
        return self.sign * self.speed * r

    def s(self, t: float) -> float:
        if self.ramp > 0 and t < self.ramp:
            x = t / self.ramp
            g = self.ramp * x**4 * (2.5 - 3.0 * x + x * x)  # integral of smoothstep5
        else:
            g = t - 0.5 * self.ramp
        return self.s0 + self.sign * self.speed * g


def resolved_rate_diagonal(eta, js, d, sdot, gain, limits):
    return [-(j * sdot + g * e) / di for e, j, di, g in zip(eta, js, d, gain, strict=False)]


def resolved_rate_full(eta, js, d_theta, sdot, gain, limits):
    rhs = np.asarray(js) * sdot + np.asarray(gain) * np.asarray(eta)
    return (-np.linalg.solve(d_theta, rhs)).tolist()


def damping(sigma: float, limits) -> float:
    """Variable damping ``mu^2 = mu_0^2 (1 - (sigma / eps)^2)`` inside ``sigma < eps``, else 0.

    The usual practical DLS: exact resolved rate away from singularities, damped near.
    """
    x = sigma / limits.damping_region
    return limits.damping**2 * (1.0 - x * x) if x < 1.0 else 0.0


def dls_diagonal(eta, js, d, sdot, gain, limits):
    """Per chain (``J_theta`` diagonal: its singular values are ``|d_i|``)."""
    return [
        -di * (j * sdot + g * e) / (di * di + damping(abs(di), limits))
        for e, j, di, g in zip(eta, js, d, gain, strict=False)
    ]


def dls_full(eta, js, d_theta, sdot, gain, limits):
    rhs = np.asarray(js) * sdot + np.asarray(gain) * np.asarray(eta)
    mu2 = damping(float(np.linalg.svd(d_theta, compute_uv=False)[-1]), limits)
    A = d_theta.T @ d_theta + mu2 * np.eye(len(rhs))
    return (-np.linalg.solve(A, d_theta.T @ rhs)).tolist()


#: Baselines: name -> (diagonal rate, full rate).
BASELINES = {
    "resolved-rate": (resolved_rate_diagonal, resolved_rate_full),
    "DLS": (dls_diagonal, dls_full),
}


@dataclass(frozen=True)
class Limits:
    """What counts as failing.

    Attributes
    ----------
    joint_speed : float
        Joint speed limit (rad/s for rotary actuators): exceeding it stops a run.
    path_tol : float
        ``|eta|`` above this after the transient means the method left the path.
    damping, damping_region : float
        DLS: largest damping ``mu_0`` and the singular value below which it acts
        (both in the units of the entries of ``D_theta phi``).
    ramp : float
        Seconds of the quintic start ramp of the baselines' time law.
    """

    joint_speed: float = 10.0
    path_tol: float = 1e-4
    damping: float = 0.1
    damping_region: float = 0.1
    ramp: float = 1.0


def baseline(name, mechanism, path, q0, run, law: TimeLaw, limits: Limits, progress=None):
    """Run one baseline along ``law``; ends early when the joint speed limit is exceeded."""
    kernel = point_kernel(mechanism, path)
    rate = BASELINES[name][0 if mechanism.diagonal else 1]
    gain = [float(g) for g in run.gain]

    def field(t, q):
        sdot = law.sdot(t)
        eta, js, d = kernel(q[0], q[1:])
        return [sdot] + rate(eta, js, d, sdot, gain, limits)

    peak = {}

    def stop(t, q, qdot):
        speed = max(abs(x) for x in qdot[1:])
        if speed > limits.joint_speed:
            peak.update(t=t, s=q[0], speed=speed)
            return (
                f"joint speed limit {limits.joint_speed:g} exceeded (|thetadot| = {speed:.4g})"
                f" at t = {t:.6g} s, s = {q[0]:.6g}"
            )
        return None

    sol = INTEGRATORS[run.integrator](
        field, q0, run.duration, run.rate, stop, progress, rtol=run.rtol, atol=run.atol
    )
    qdot = []
    for t, q in zip(sol.t, sol.q, strict=False):
        try:
            qdot.append(field(float(t), q.tolist()))
        except (ZeroDivisionError, np.linalg.LinAlgError):
            qdot.append([np.nan] * len(q))
    lin = sc.linearize(mechanism, path, sol.q)
    status = {"completed": "completed", "stopped": "stopped"}.get(sol.status, "failed")
    b = np.array([law.sdot(float(t)) for t in sol.t])
    extra = {"peak": peak, "integration": sol.status, "law": law}
    return TrackResult(
        name, sol.t, sol.q, np.array(qdot), lin.eta, lin.nu(), b, status, sol.message, [],
        run.transient, extra,
    )  # fmt: skip
