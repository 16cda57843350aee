"""The linearization of :func:`sccli.core.sc.linearize` (``eta``, ``j_s``, ``D_theta phi``
and ``D_p phi``) at one or many points, compiled."""

from __future__ import annotations

import math

from numba import njit

from sccli.kernels.compiled.measure import measures_one, null_space_one
from sccli.kernels.model import ARM, HALF_ROD2, POSE, PRISMATIC


@njit(cache=True)
def linearize_one(chains, u, q, eta, js, d, d_pose):
    """:func:`point` at ``q (n+1,)`` into ``eta, js, d (n,)`` (the same formulas, sharing the
    rod vectors), and the rows of ``D_p phi`` on
    the twist into ``d_pose (n, dof)``: the rod vector ``r_i`` (its first ``dof`` components)
    on a point platform, ``(r_i, (R a_i) x r_i)`` on a pose platform (planar: the z component
    of the cross product; :mod:`sccli.mechanisms.platforms`)."""
    dof = d_pose.shape[1]
    s = q[0]
    for i in range(chains.shape[0]):
        c = chains[i]
        th = q[1 + i]
        if c[PRISMATIC] != 0.0:
            rx, ry, rz = c[0] + s * u[0], c[1] + s * u[1], c[2] + s * u[2]
            eta[i] = 0.5 * (rx * rx + ry * ry + rz * rz - th * th)
            d[i] = -th
        else:
            cs, sn = math.cos(th), math.sin(th)
            ex, ey, ez = cs * c[3] + sn * c[6], cs * c[4] + sn * c[7], cs * c[5] + sn * c[8]
            arm = c[ARM]
            rx = c[0] + s * u[0] - arm * ex
            ry = c[1] + s * u[1] - arm * ey
            rz = c[2] + s * u[2] - arm * ez
            eta[i] = 0.5 * (rx * rx + ry * ry + rz * rz) - c[HALF_ROD2]
            cx, cy, cz = ey * rz - ez * ry, ez * rx - ex * rz, ex * ry - ey * rx
            d[i] = -arm * (c[9] * cx + c[10] * cy + c[11] * cz)
        js[i] = rx * u[0] + ry * u[1] + rz * u[2]
        if c[POSE] == 0.0:
            d_pose[i, 0] = rx
            if dof > 1:
                d_pose[i, 1] = ry
            if dof > 2:
                d_pose[i, 2] = rz
            continue
        lx, ly, lz = c[15], c[16], c[17]
        if dof == 3:  # planar pose: (rx, ry, lever x r)
            d_pose[i, 0], d_pose[i, 1] = rx, ry
            d_pose[i, 2] = lx * ry - ly * rx
        else:
            d_pose[i, 0], d_pose[i, 1], d_pose[i, 2] = rx, ry, rz
            d_pose[i, 3] = ly * rz - lz * ry
            d_pose[i, 4] = lz * rx - lx * rz
            d_pose[i, 5] = lx * ry - ly * rx


@njit(cache=True)
def linearize(chains, u, q, eta, js, d, d_pose):
    """:func:`linearize_one` at ``N`` points ``q (N, n+1)``."""
    for k in range(q.shape[0]):
        linearize_one(chains, u, q[k], eta[k], js[k], d[k], d_pose[k])


@njit(cache=True)
def evaluate_one(chains, u, q, tangent, w, scale, buf):
    """Everything the location loops ask of one point, in one call, into ``buf`` (one array:
    numba checks each argument of a call) as ``eta, j_s, d (n each), nu (n + 1)``, the
    measures ``(2n + 4)`` of :func:`~sccli.kernels.compiled.measure.measures_one` and
    ``D_p phi (n * dof)``: :func:`linearize_one`, then
    :func:`~sccli.kernels.compiled.measure.null_space_one` and ``measures_one``."""
    n, dof = chains.shape[0], len(tangent)
    eta, js, d = buf[:n], buf[n : 2 * n], buf[2 * n : 3 * n]
    nu, out = buf[3 * n : 4 * n + 1], buf[4 * n + 1 : 6 * n + 5]
    d_pose = buf[6 * n + 5 :].reshape(n, dof)
    linearize_one(chains, u, q, eta, js, d, d_pose)
    null_space_one(js, d, nu)
    measures_one(d_pose, tangent, js, d, w, scale, out)
