"""Per-point kernels for the integrators' inner loop: ``(s, theta) -> (eta, j_s, D_theta phi)``.

A 14 s run at 1 kHz with RK4 evaluates the controller 56 000 times; numpy's per-call
overhead on arrays of two or six elements (about 1 us a call) would dominate. So the
inner loop works on plain Python floats:

* :data:`KERNELS` holds closed-form float kernels for (leg model, platform, path)
  combinations; each evaluates exactly the model of :mod:`sccli.mechanisms` and
  :mod:`sccli.core.paths` (tests compare them with :func:`sccli.core.sc.linearize` to 1e-12).
* Any other mechanism goes through :meth:`Mechanism.linearize` once per evaluation
  (:func:`generic_kernel`), which works for every ``n`` and for full ``D_theta``.

A kernel returns ``(eta, j_s, d_theta)``: lists of ``n`` floats, and ``d_theta`` either
the list of diagonal elements (``mechanism.diagonal``) or an ``(n, n)`` array.
:mod:`sccli.motion.fused` fuses a kernel with eq. 19's rate where that pays (the five-bar).
"""

from __future__ import annotations

import math

import numpy as np

from sccli.kernels.model import translation


def planar_rotary_rod_on_line(mechanism, path):
    """Float kernel for planar rotary-arm-plus-rod legs on a point platform along a line.

    Same formulas as :class:`sccli.mechanisms.PlanarRotaryRod` (eq. 11-12 sign):
    ``r_i = P_i - B_i - l_i e_i``, ``eta_i = (|r_i|^2 - m_i^2) / 2``,
    ``j_s,i = r_i . u`` and ``d_ii = -l_i (e_i x r_i)``.
    """
    legs = mechanism.legs
    chains = [
        (
            float(mechanism.attach[i, 0] - legs.base[i, 0]),
            float(mechanism.attach[i, 1] - legs.base[i, 1]),
            float(legs.arm[i]),
            0.5 * float(legs.rod[i]) ** 2,
        )
        for i in range(legs.n)
    ]
    p0x, p0y = (float(x) for x in path.start)
    ux, uy = (float(x) for x in path.direction)
    cos, sin = math.cos, math.sin

    def kernel(s, theta):
        px, py = p0x + s * ux, p0y + s * uy
        eta, js, d = [], [], []
        for (ox, oy, arm, half_rod2), th in zip(chains, theta, strict=False):
            c, sn = cos(th), sin(th)
            rx, ry = px + ox - arm * c, py + oy - arm * sn
            eta.append(0.5 * (rx * rx + ry * ry) - half_rod2)
            js.append(rx * ux + ry * uy)
            d.append(-arm * (c * ry - sn * rx))
        return eta, js, d

    return kernel


def spatial_rotary_rod_translating(mechanism, path):
    """Float kernel for spatial rotary-arm-plus-rod legs whose platform translates along a line.

    Serves HEXA on a line at constant orientation and Delta on a line. The attachment
    points move as ``P_i(s) = P_i(0) + s u``; with the formulas of
    :class:`sccli.mechanisms.SpatialRotaryRod`: ``r_i = P_i - B_i - l_i e_i``,
    ``e_i = cos theta e0_i + sin theta w_i``, ``j_s,i = r_i . u`` (the twist per unit
    ``s`` is ``(u, 0)``) and ``d_ii = -l_i u_i . (e_i x r_i)``. Returns None when the
    orientation changes along the path (the generic kernel is used then).
    """
    direction = translation(path)
    if direction is None:
        return None
    legs = mechanism.legs
    start = mechanism.points(path.gamma(0.0)) - legs.base
    chains = [
        (
            *(float(x) for x in start[i]),
            *(float(x) for x in legs.zero[i]),
            *(float(x) for x in legs.normal[i]),
            *(float(x) for x in legs.axis[i]),
            float(legs.arm[i]),
            0.5 * float(legs.rod[i]) ** 2,
        )
        for i in range(legs.n)
    ]
    ux, uy, uz = (float(x) for x in direction)
    cos, sin = math.cos, math.sin

    def kernel(s, theta):
        eta, js, d = [], [], []
        for (ox, oy, oz, zx, zy, zz, wx, wy, wz, ax, ay, az, arm, half_rod2), th in zip(
            chains, theta, strict=False
        ):
            c, sn = cos(th), sin(th)
            ex, ey, ez = c * zx + sn * wx, c * zy + sn * wy, c * zz + sn * wz
            rx = ox + s * ux - arm * ex
            ry = oy + s * uy - arm * ey
            rz = oz + s * uz - arm * ez
            eta.append(0.5 * (rx * rx + ry * ry + rz * rz) - half_rod2)
            js.append(rx * ux + ry * uy + rz * uz)
            cx, cy, cz = ey * rz - ez * ry, ez * rx - ex * rz, ex * ry - ey * rx
            d.append(-arm * (ax * cx + ay * cy + az * cz))
        return eta, js, d

    return kernel


def generic_kernel(mechanism, path):
    """Kernel for any mechanism and path through :meth:`Mechanism.linearize` (one call)."""
    diagonal = mechanism.diagonal

    def kernel(s, theta):
        pose, tangent = path.gamma(s), path.tangent(s)
        eta, d_pose, d_theta = mechanism.linearize(pose, np.asarray(theta, dtype=float))
        js = d_pose @ tangent
        return eta.tolist(), js.tolist(), d_theta.tolist() if diagonal else d_theta

    return kernel


#: Float kernels by ``(leg model kind, platform name, path kind)``.
KERNELS = {
    ("planar_rotary_rod", "point2", "line"): planar_rotary_rod_on_line,
    ("spatial_rotary_rod", "point3", "line"): spatial_rotary_rod_translating,
    ("spatial_rotary_rod", "spatial_pose", "line"): spatial_rotary_rod_translating,
}


def point_kernel(mechanism, path, fast: bool = True):
    """The fastest kernel available for this mechanism and path (``fast=False``: generic)."""
    key = (mechanism.kind, mechanism.platform.name, getattr(path, "kind", ""))
    builder = KERNELS.get(key) if fast and mechanism.diagonal else None
    kernel = builder(mechanism, path) if builder else None
    return kernel or generic_kernel(mechanism, path)
