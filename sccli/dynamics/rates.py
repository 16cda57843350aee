"""Exact time derivatives along a motion: of the Jacobians, of the path, and of the SC flow.

The accelerations of a tracked run come from the flow itself: with ``qdot = f(t, q)`` of
eq. 19 (:func:`sccli.motion.controller.sc_rate`), ``qddot = df/dt + D_q f . qdot``. ``f`` is an
algebraic function of ``J``, ``eta`` and ``b(t)``, so :func:`flow_acceleration` takes its
directional derivative by the complex step (exact to rounding, no subtraction) after the
analytic time derivatives of ``J`` (:func:`jacobian_rate`), of ``eta`` (``J qdot``) and of
``b`` (:data:`PROFILE_RATES`). No sampled rate is differenced.

``jacobian_rate`` needs, per leg model, the rate of the point gradient ``g_i = dphi_i/dP_i``
and of ``d_ii`` (:data:`LEG_RATES`), per platform the attachment points' velocities and the
rate of the rows ``[g_i, rho_i x g_i]`` (:data:`ROW_RATES`), and per path the rate of its
tangent ``dgamma'/ds`` (:func:`tangent_rate`).
"""

from __future__ import annotations

import contextlib

import numpy as np

from sccli.core import paths, sc
from sccli.motion import profiles

#: Complex step (any tiny number: the step has no subtraction error).
STEP = 1e-30


def _cross2(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _perp(a):
    return np.stack([-a[..., 1], a[..., 0]], axis=-1)


# -- legs: (g, gdot, d, ddot) from points, theta and their rates ------------------------------


def _planar_leg(legs, P, Pdot, theta, thetadot):
    e = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
    de = _perp(e) * thetadot[..., None]
    r = P - legs.base - legs.arm[:, None] * e
    rdot = Pdot - legs.arm[:, None] * de
    d = -legs.arm * _cross2(e, r)
    ddot = -legs.arm * (_cross2(de, r) + _cross2(e, rdot))
    return r, rdot, d, ddot


def _spatial_leg(legs, P, Pdot, theta, thetadot):
    e = legs.arm_direction(theta)
    de = np.cross(legs.axis, e) * thetadot[..., None]
    r = P - legs.base - legs.arm[:, None] * e
    rdot = Pdot - legs.arm[:, None] * de
    d = -legs.arm * np.einsum("...i,...i->...", legs.axis, np.cross(e, r))
    ddot = -legs.arm * np.einsum("...i,...i->...", legs.axis, np.cross(de, r) + np.cross(e, rdot))
    return r, rdot, d, ddot


def _prismatic_leg(legs, P, Pdot, theta, thetadot):
    return P - legs.base, Pdot, -theta, -thetadot


#: Per leg model: ``(g, dg/dt, d, dd/dt)`` with ``g = dphi/dP`` and ``d`` the diagonal of
#: ``D_theta phi``; shapes ``(..., n, dim)`` and ``(..., n)``.
LEG_RATES = {
    "planar_rotary_rod": _planar_leg,
    "spatial_rotary_rod": _spatial_leg,
    "prismatic": _prismatic_leg,
}


# -- platforms: attachment velocities and the rate of the rows of D_p phi --------------------


def _point_rows(pose, P, twist, g=None, gdot=None):
    """Point platform: ``Pdot = v``; rows ``g``, so their rate is ``gdot``."""
    if g is None:
        return np.broadcast_to(twist[..., None, :], P.shape)
    return gdot


def _planar_rows(pose, P, twist, g=None, gdot=None):
    """Planar pose: ``Pdot = v + omega perp(rho)``; rows ``[g, rho x g]``."""
    rho = P - pose[..., None, :2]
    rhodot = twist[..., None, 2:3] * _perp(rho)
    if g is None:
        return twist[..., None, :2] + rhodot
    turn = _cross2(rhodot, g) + _cross2(rho, gdot)
    return np.concatenate([gdot, turn[..., None]], axis=-1)


def _spatial_rows(pose, P, twist, g=None, gdot=None):
    """Spatial pose: ``Pdot = v + omega x rho``; rows ``[g, rho x g]``."""
    rho = P - pose[..., None, :3]
    rhodot = np.cross(twist[..., None, 3:], rho)
    if g is None:
        return twist[..., None, :3] + rhodot
    return np.concatenate([gdot, np.cross(rhodot, g) + np.cross(rho, gdot)], axis=-1)


#: Per platform: ``f(pose, P, twist)`` is the attachment points' velocity ``Pdot``
#: ``(..., n, dim)``; ``f(pose, P, twist, g, gdot)`` the rate of ``D_p phi`` ``(..., n, dof)``.
ROW_RATES = {
    "point2": _point_rows,
    "point3": _point_rows,
    "planar_pose": _planar_rows,
    "spatial_pose": _spatial_rows,
}


def linearize_rate(mechanism, pose, theta, twist, thetadot):
    """Time derivatives of ``D_p phi`` and of the diagonal of ``D_theta phi`` along a motion.

    Parameters
    ----------
    pose : ndarray, shape (..., pose_size)
    theta, thetadot : ndarray, shape (..., n)
    twist : ndarray, shape (..., dof)

    Returns
    -------
    d_pose_rate : ndarray, shape (..., n, dof)
    d_theta_rate : ndarray, shape (..., n)
    """
    pose = np.asarray(pose, dtype=float)
    twist = np.asarray(twist, dtype=float)
    rows = ROW_RATES[mechanism.platform.name]
    P = mechanism.points(pose)
    Pdot = rows(pose, P, twist)
    g, gdot, _, ddot = LEG_RATES[mechanism.kind](mechanism.legs, P, Pdot, theta, thetadot)
    return rows(pose, P, twist, g, gdot), ddot


# -- paths: d tangent / ds ------------------------------------------------------------------


def _zero(curve, s):
    return np.zeros(np.shape(s) + np.shape(curve.rate(0.0)))


def _arc(curve, s):
    rate = curve.rate(s)
    if curve.axis is None:
        return _perp(rate) / curve.radius
    return np.cross(curve.axis, rate) / curve.radius


def _spline(curve, s):
    return curve._spline(s, 2)


def _rotvec_linear(curve, s):
    """``d/ds (J_l(r0 + s rdot) rdot)`` by the complex step on an analytic ``J_l``."""
    s = np.asarray(s, dtype=float)
    r = curve.start + np.multiply.outer(s + 1j * STEP, curve.rdot)
    return (_left_jacobian_analytic(r) @ curve.rdot).imag / STEP


def _left_jacobian_analytic(r):
    a2 = np.sum(r * r, axis=-1)
    a = np.sqrt(a2 + 0j)
    small = np.abs(a) < 1e-3
    a_safe = np.where(small, 1.0, a)
    c1 = np.where(small, 0.5 - a2 / 24 + a2**2 / 720, (1 - np.cos(a_safe)) / a_safe**2)
    c2 = np.where(small, 1 / 6 - a2 / 120 + a2**2 / 5040, (a_safe - np.sin(a_safe)) / a_safe**3)
    z = np.zeros_like(r[..., 0])
    K = np.stack(
        [
            np.stack([z, -r[..., 2], r[..., 1]], -1),
            np.stack([r[..., 2], z, -r[..., 0]], -1),
            np.stack([-r[..., 1], r[..., 0], z], -1),
        ],
        -2,
    )
    return np.eye(3) + c1[..., None, None] * K + c2[..., None, None] * (K @ K)


def _spline_orientation(curve, s):
    if curve.values.shape[-1] == 1:
        return curve._spline(s, 2)
    flat = np.ravel(s)
    body = curve._spline(flat, 2).reshape(-1, 3)  # d omega_body / ds; world = R (that)
    world = np.einsum("kij,kj->ki", curve._spline(flat).as_matrix(), body)
    return world.reshape(np.shape(s) + (3,))


#: ``d rate / ds`` of position and orientation curves, by class.
CURVE_RATES = {
    paths.LinePosition: _zero,
    paths.ArcPosition: _arc,
    paths.SplinePosition: _spline,
    paths.ConstantOrientation: _zero,
    paths.AxisTurn: _zero,
    paths.RotvecLinear: _rotvec_linear,
    paths.SplineOrientation: _spline_orientation,
}


def tangent_rate(path, s) -> np.ndarray:
    """``d tangent / ds`` (the twist rate per unit ``s^2``), shape ``(..., dof)``."""
    if isinstance(path, paths.Line):
        return np.zeros(np.shape(s) + path.direction.shape)
    if isinstance(path, paths.PosePath):
        parts = [CURVE_RATES[type(c)](c, s) for c in (path.position, path.orientation)]
        return np.concatenate(parts, axis=-1)
    raise TypeError(f"no tangent rate for path type {type(path).__name__}")


# -- b(t) ------------------------------------------------------------------------------------


def _constant_rate(profile, t):
    return 0.0


def _quintic_rate(profile, t):
    """Derivative of the quintic ramp: the active ramp's ``30 x^2 (1 - x)^2 / T``."""
    bump = lambda x: 30.0 * x * x * (1.0 - x) ** 2 if 0.0 < x < 1.0 else 0.0  # noqa: E731
    up = bump(t / profile.up) / profile.up if profile.up > 0 and t < profile.up else 0.0
    r_up = profiles.smoothstep5(t / profile.up) if profile.up > 0 and t < profile.up else 1.0
    start_down = profile.duration - profile.down
    if profile.down > 0 and t > start_down:
        x = (profile.duration - t) / profile.down
        if profiles.smoothstep5(x) < r_up:
            return -profile.sign * profile.value * bump(x) / profile.down
    return profile.sign * profile.value * up


#: ``db/dt`` of each profile class.
PROFILE_RATES = {profiles.Constant: _constant_rate, profiles.Quintic: _quintic_rate}


# -- the flow ----------------------------------------------------------------------------------


def _null_diagonal(js, d):
    """Eq. 9 on complex arrays: ``nu_0 = prod d``, ``nu_i = -j_i prod_{j != i} d_j``."""
    n = d.shape[-1]
    out = [np.prod(d, axis=-1)]
    for i in range(n):
        others = np.prod(np.delete(d, i, axis=-1), axis=-1)
        out.append(-js[..., i] * others)
    return np.stack(out, axis=-1)


def _solve_rows(A, rhs):
    """``A x = rhs`` per sample; NaN where ``A`` is singular (``nu = 0``: a stalled run's end)."""
    try:
        return np.linalg.solve(A, rhs[..., None])[..., 0]
    except np.linalg.LinAlgError:
        out = np.full(rhs.shape, np.nan, dtype=np.result_type(A, rhs))
        for k in np.ndindex(rhs.shape[:-1]):
            with contextlib.suppress(np.linalg.LinAlgError):
                out[k] = np.linalg.solve(A[k], rhs[k])
        return out


def _field(js, d, eta, b, gain, normalize):
    """Eq. 19 for diagonal ``J_theta`` on (complex) arrays, like :func:`controller.sc_rate`."""
    n = d.shape[-1]
    J = np.concatenate([js[..., None], d[..., :, None] * np.eye(n)], axis=-1)
    nu = _null_diagonal(js, d)
    A = np.concatenate([J, nu[..., None, :]], axis=-2)
    rhs = np.concatenate([gain * eta, np.zeros_like(eta[..., :1])], axis=-1)
    x = _solve_rows(A, rhs)
    scale = b / np.sqrt(np.sum(nu * nu, axis=-1)) if normalize else b
    return -x + scale[..., None] * nu


def flow_acceleration(mechanism, path, run, t, q, qdot) -> np.ndarray:
    """``qddot`` of the SC flow (eq. 19) at samples of a run, shape ``(N, n+1)``.

    Parameters
    ----------
    run : sccli.spec.run.RunSettings
        Its ``b`` profile, ``gain`` and ``normalize`` are those of the run.
    t : ndarray, shape (N,)
    q, qdot : ndarray, shape (N, n+1)
        Samples of the run and eq. 19 at them.
    """
    if not mechanism.diagonal:
        raise TypeError("accelerations need a diagonal D_theta phi")
    lin = sc.linearize(mechanism, path, q)
    djs, dd = jacobian_rate(mechanism, path, lin, qdot)
    sdot = qdot[:, 0]
    deta = lin.j_s * sdot[:, None] + lin.d_theta * qdot[:, 1:]
    b = np.array([run.b(float(x)) for x in t])
    rate = PROFILE_RATES[type(run.b)]
    db = np.array([rate(run.b, float(x)) for x in t])
    h = 1j * STEP
    out = _field(lin.j_s + h * djs, lin.d_theta + h * dd, lin.eta + h * deta, b + h * db,
                 np.asarray(run.gain, float), run.normalize)  # fmt: skip
    return out.imag / STEP


def jacobian_rate(mechanism, path, lin: sc.Linearization, qdot):
    """``(d j_s/dt, d d_theta/dt)`` along ``qdot`` at ``lin.q``, each of shape ``(N, n)``."""
    q = lin.q
    s, sdot = q[:, 0], qdot[:, 0]
    twist = lin.tangent * sdot[:, None]
    dA, dd = linearize_rate(mechanism, path.gamma(s), q[:, 1:], twist, qdot[:, 1:])
    djs = np.einsum("kij,kj->ki", dA, lin.tangent)
    djs = djs + np.einsum("kij,kj->ki", lin.d_pose, tangent_rate(path, s)) * sdot[:, None]
    return djs, dd
