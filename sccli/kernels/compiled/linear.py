"""The linearization of :func:`sccli.core.sc.linearize` (``eta``, ``j_s``, ``D_theta phi``
and ``D_p phi``) at one or many points, compiled."""

from __future__ import annotations

from numba import njit

from sccli.kernels.compiled.field import chain
from sccli.kernels.compiled.measure import measures_one, null_space_one
from sccli.kernels.model import POSE


@njit(cache=True, error_model="numpy")
def linearize_one(chains, u, q, eta, js, d, d_pose):
    """``eta, js, d (n,)`` at ``q (n+1,)`` as :func:`~sccli.kernels.compiled.field.point`
    (:func:`~sccli.kernels.compiled.field.chain`), and the rows of ``D_p phi`` on the twist
    into ``d_pose (n, dof)``: the rod vector ``r_i`` (its first ``dof`` components) on a
    point platform, ``(r_i, (R a_i) x r_i)`` on a pose platform (planar: the z component
    of the cross product; :mod:`sccli.mechanisms.platforms`)."""
    dof = d_pose.shape[1]
    for i in range(chains.shape[0]):  # no row view: a view per chain costs more than the rest
        rx, ry, rz, eta[i], js[i], d[i] = chain(chains, u, q[0], q[1 + i], i)
        if chains[i, POSE] == 0.0:
            d_pose[i, 0] = rx
            if dof > 1:
                d_pose[i, 1] = ry
            if dof > 2:
                d_pose[i, 2] = rz
            continue
        lx, ly, lz = chains[i, 15], chains[i, 16], chains[i, 17]
        if dof == 3:  # planar pose: (rx, ry, lever x r)
            d_pose[i, 0], d_pose[i, 1] = rx, ry
            d_pose[i, 2] = lx * ry - ly * rx
        else:
            d_pose[i, 0], d_pose[i, 1], d_pose[i, 2] = rx, ry, rz
            d_pose[i, 3] = ly * rz - lz * ry
            d_pose[i, 4] = lz * rx - lx * rz
            d_pose[i, 5] = lx * ry - ly * rx


@njit(cache=True, error_model="numpy")
def linearize(chains, u, q, eta, js, d, d_pose):
    """:func:`linearize_one` at ``N`` points ``q (N, n+1)``."""
    for k in range(q.shape[0]):
        linearize_one(chains, u, q[k], eta[k], js[k], d[k], d_pose[k])


@njit(cache=True, error_model="numpy")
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
