"""Statics and inverse dynamics on the mechanism's own Jacobians (virtual work).

Signs (see :mod:`sccli.dynamics`): with ``A = D_p phi`` (rows on the twist) and ``B =
D_theta phi`` (diagonal ``d``), the chain multipliers solve ``A^T lambda = -w_net`` and the
actuator efforts are

    tau = -B^T lambda + J thetaddot - tau_gravity,arm,

with ``w_net = w_ext + w_gravity - w_inertial`` the net wrench on the platform body
(:func:`sccli.dynamics.model.platform_state`) and ``J`` the effective actuator inertias.
Statics is the case of zero velocity and acceleration.

Power balance. Along the tracked motion ``A xi + B thetadot = d eta/dt = -Lambda eta``
(eq. 19 makes ``J qdot = -Lambda eta``), so

    tau . thetadot = dE/dt - w_ext . xi + lambda . Lambda eta,

``E`` the kinetic plus potential energy of the lumped model. The last term is the power the
chain forces spend on the constraint error (zero on the path-induced curve); it is reported
so that the balance closes exactly (:attr:`Torques.drift_power`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sccli.core import sc
from sccli.dynamics import model as lm
from sccli.dynamics.rates import flow_acceleration, tangent_rate

#: Relative residual below which an exactly singular ``A^T lambda = -w`` counts as consistent.
CONSISTENT = 1e-9


@dataclass(frozen=True)
class Torques:
    """Actuator efforts along a run (N m for rotary, N for prismatic actuators).

    Attributes
    ----------
    t : ndarray, shape (N,)
    tau : ndarray, shape (N, n)
        Efforts for the full lumped model (inverse dynamics).
    static : ndarray, shape (N, n)
        Holding efforts at the same poses (gravity and external wrench only).
    power : ndarray, shape (N, n)
        ``tau_i thetadot_i`` (W).
    chain : ndarray, shape (N, n)
        Chain multipliers ``lambda``.
    energy : ndarray, shape (N,)
        Kinetic plus potential energy of the lumped model (J).
    external_power, drift_power : ndarray, shape (N,)
        ``w_ext . xi`` and ``lambda . Lambda eta`` (W).
    qddot : ndarray, shape (N, n+1)
    """

    t: np.ndarray
    tau: np.ndarray
    static: np.ndarray
    power: np.ndarray
    chain: np.ndarray
    energy: np.ndarray
    external_power: np.ndarray
    drift_power: np.ndarray
    qddot: np.ndarray


def solve_chain(A: np.ndarray, w: np.ndarray) -> np.ndarray:
    """``lambda`` with ``A^T lambda = -w``, shape ``(..., n)``.

    Where ``A`` is exactly singular (LAPACK finds a zero pivot) the minimum-norm solution is
    returned when the system is consistent (the wrench is balanced along the singular
    direction; the multipliers are then not unique) and ``inf`` when it is not: no finite
    effort holds the load there.
    """
    At = np.swapaxes(A, -1, -2)
    try:
        return np.linalg.solve(At, -w[..., None])[..., 0]
    except np.linalg.LinAlgError:
        pass
    flat_A, flat_w = At.reshape(-1, *At.shape[-2:]), w.reshape(-1, w.shape[-1])
    out = np.empty((len(flat_w), A.shape[-2]))
    for k in range(len(flat_w)):
        lam = np.linalg.lstsq(flat_A[k], -flat_w[k], rcond=None)[0]
        miss = np.linalg.norm(flat_A[k] @ lam + flat_w[k])
        out[k] = lam if miss <= CONSISTENT * max(np.linalg.norm(flat_w[k]), 1e-300) else np.inf
    return out.reshape(w.shape[:-1] + (A.shape[-2],))


def efforts(mechanism, model: lm.LumpedModel, lin: sc.Linearization, pose, xi, xi_rate, thetadot,
            thetaddot):  # fmt: skip
    """``(tau, lambda, platform state)`` at ``lin`` (pose ``pose``), moving with ``xi``.

    Shapes: ``pose`` ``(..., pose_size)``, ``xi`` and ``xi_rate`` ``(..., dof)``, ``thetadot``
    and ``thetaddot`` ``(..., n)``.
    """
    f = lm.frame(mechanism.platform, pose, xi, xi_rate)
    state = lm.platform_state(mechanism.platform, model.platform, model.gravity, f)
    w_net = model.wrench(lin.q[..., 0]) + state.gravity - state.inertial
    lam = solve_chain(lin.d_pose, w_net)
    tau = -lin.d_theta * lam + lm.effective_inertia(mechanism, model) * thetaddot
    tau = tau - lm.arm_gravity_torque(mechanism, model, lin.q[..., 1:])
    return tau, lam, state


def holding(mechanism, model: lm.LumpedModel, path, q) -> np.ndarray:
    """Static holding efforts at augmented points ``q`` (no motion), shape ``(..., n)``."""
    q = np.asarray(q, dtype=float)
    lin = sc.linearize(mechanism, path, q)
    zero, still = np.zeros(lin.tangent.shape), np.zeros(lin.eta.shape)
    return efforts(mechanism, model, lin, path.gamma(q[..., 0]), zero, zero, still, still)[0]


def along(mechanism, path, model: lm.LumpedModel, run, result) -> Torques:
    """Inverse dynamics along a tracked run (a :class:`~sccli.motion.track.TrackResult`)."""
    t, q, qdot = result.t, result.q, result.qdot
    qddot = flow_acceleration(mechanism, path, run, t, q, qdot)
    lin = sc.linearize(mechanism, path, q)
    sdot, sddot = qdot[:, :1], qddot[:, :1]
    xi = lin.tangent * sdot
    xi_rate = tangent_rate(path, q[:, 0]) * sdot**2 + lin.tangent * sddot
    tau, lam, state = efforts(
        mechanism, model, lin, path.gamma(q[:, 0]), xi, xi_rate, qdot[:, 1:], qddot[:, 1:]
    )
    static = holding(mechanism, model, path, q)
    theta, thetadot = q[:, 1:], qdot[:, 1:]
    j = lm.effective_inertia(mechanism, model)
    energy = state.kinetic + state.potential + 0.5 * np.sum(j * thetadot**2, axis=-1)
    energy = energy + lm.arm_potential(mechanism, model, theta)
    external = np.sum(model.wrench(q[:, 0]) * xi, axis=-1)
    drift = np.sum(lam * np.asarray(run.gain) * lin.eta, axis=-1)
    return Torques(t, tau, static, tau * thetadot, lam, energy, external, drift, qddot)
