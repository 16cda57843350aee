"""Fused fields: a float kernel and eq. 19's minimum-norm rate in one closure.

:func:`sccli.motion.controller.sc_field` composes three functions per evaluation (the float
kernel of :mod:`sccli.motion.kernels`, :func:`~sccli.motion.controller.sc_rate_diagonal`,
:func:`~sccli.motion.controller.min_norm_diagonal`) and passes lists between them; at 56,000
evaluations a run that is most of a one-shot ``scp track``. A fused field does the same
arithmetic, in the same order (so the samples are bit-identical), on local floats:

* :data:`FUSED` holds builders by ``(leg model kind, platform name, path kind, n)``;
* each returns an :class:`UnpackedField`: ``unpacked(t, s, theta_1, ..., theta_n)`` returns
  the tuple ``qdot``, which :func:`sccli.motion.integrate.rk4_chunks` steps without lists;
  calling the field as ``f(t, q)`` gives the list as any other field does.

:func:`closed_loop` picks a fused field where one fits and the composed one otherwise (any
``n``, full ``D_theta``, any path).
"""

from __future__ import annotations

import math

from sccli.motion.controller import sc_field
from sccli.motion.kernels import point_kernel


class UnpackedField:
    """A field ``f(t, q) -> list`` whose :attr:`unpacked` ``(t, *q) -> tuple`` is the same
    function with the state as separate float arguments (the integrators' inner loop)."""

    def __init__(self, unpacked):
        self.unpacked = unpacked

    def __call__(self, t, q):
        return list(self.unpacked(t, *q))


def _planar_chain(mechanism, i: int) -> tuple[float, float, float, float]:
    """``(P_i(0) - B_i, l_i, m_i^2 / 2)`` of planar chain ``i`` (as the float kernel)."""
    legs = mechanism.legs
    return (
        float(mechanism.attach[i, 0] - legs.base[i, 0]),
        float(mechanism.attach[i, 1] - legs.base[i, 1]),
        float(legs.arm[i]),
        0.5 * float(legs.rod[i]) ** 2,
    )


def planar_two_on_line(mechanism, path, profile, gain, normalize):
    """Eq. 19 for two planar rotary-arm-plus-rod chains on a point platform along a line.

    Chain ``i``: :func:`sccli.motion.kernels.planar_rotary_rod_on_line`,
    ``r_i = P_i - B_i - l_i e_i``, ``eta_i = (|r_i|^2 - m_i^2) / 2``, ``j_i = r_i . u``,
    ``d_i = -l_i (e_i x r_i)``. With ``v_i = Lambda_i eta_i`` the closed form of
    :mod:`sccli.motion.controller` for ``n = 2`` (``P_1 = d_2``, ``P_2 = d_1``, ``Q_12 = 1``):
    ``nu = (d_1 d_2, -j_1 d_2, -j_2 d_1)``, ``c = j_2 v_1 - j_1 v_2``,

        x_0 = (j_1 d_2^2 v_1 + j_2 d_1^2 v_2) / |nu|^2,
        x_1 = d_1 (d_2^2 v_1 + j_2 c) / |nu|^2,   x_2 = d_2 (d_1^2 v_2 - j_1 c) / |nu|^2,

    and ``qdot = b nu - x`` (``b / |nu|`` when ``normalize``). Raises ZeroDivisionError
    where ``nu = 0``, as the composed field does.
    """
    o1x, o1y, arm1, half1 = _planar_chain(mechanism, 0)
    o2x, o2y, arm2, half2 = _planar_chain(mechanism, 1)
    p0x, p0y = (float(x) for x in path.start)
    ux, uy = (float(x) for x in path.direction)
    g1, g2 = (float(g) for g in gain)
    constant = getattr(profile, "constant", None)  # b does not depend on t: no call

    # The constants are keyword defaults, so the body reads them as fast locals (a closure's
    # cells cost 6% of these 56,000 calls); ``-l_i`` is negated once (``-l * x`` is
    # ``(-l) * x``: the same bits).
    def unpacked(t, s, th1, th2, p0x=p0x, p0y=p0y, ux=ux, uy=uy, o1x=o1x, o1y=o1y,
                 arm1=arm1, neg1=-arm1, half1=half1, o2x=o2x, o2y=o2y, arm2=arm2, neg2=-arm2,
                 half2=half2, g1=g1, g2=g2, constant=constant, profile=profile,
                 normalize=normalize, cos=math.cos, sin=math.sin, sqrt=math.sqrt):  # fmt: skip
        px, py = p0x + s * ux, p0y + s * uy
        c, sn = cos(th1), sin(th1)
        rx, ry = px + o1x - arm1 * c, py + o1y - arm1 * sn
        e1 = 0.5 * (rx * rx + ry * ry) - half1
        j1, d1 = rx * ux + ry * uy, neg1 * (c * ry - sn * rx)
        c, sn = cos(th2), sin(th2)
        rx, ry = px + o2x - arm2 * c, py + o2y - arm2 * sn
        e2 = 0.5 * (rx * rx + ry * ry) - half2
        j2, d2 = rx * ux + ry * uy, neg2 * (c * ry - sn * rx)
        v1, v2 = g1 * e1, g2 * e2
        nu0, nu1, nu2 = d1 * d2, -j1 * d2, -j2 * d1
        nn = nu0 * nu0 + nu1 * nu1 + nu2 * nu2
        a1, a2 = d2 * d2 * v1, d1 * d1 * v2
        x0 = 0.0 + j1 * a1 + j2 * a2
        cross = j2 * v1 - j1 * v2
        a1, a2 = a1 + j2 * cross, a2 - j1 * cross
        inv = 1.0 / nn
        b = profile(t) if constant is None else constant
        if normalize:
            b = b / sqrt(nn)
        return b * nu0 - x0 * inv, b * nu1 - d1 * a1 * inv, b * nu2 - d2 * a2 * inv

    return UnpackedField(unpacked)


#: Fused field builders by ``(leg model kind, platform name, path kind, n)``.
FUSED = {
    ("planar_rotary_rod", "point2", "line", 2): planar_two_on_line,
}


def _key(mechanism, path) -> tuple:
    return (mechanism.kind, mechanism.platform.name, getattr(path, "kind", ""), mechanism.n)


def fused(mechanism, path) -> bool:
    """A :data:`FUSED` field covers ``mechanism`` on ``path``."""
    return mechanism.diagonal and _key(mechanism, path) in FUSED


def closed_loop(mechanism, path, profile, gain, normalize: bool, fast: bool = True):
    """The field ``f(t, q)`` of eq. 19 for an integrator: a :data:`FUSED` one where it
    covers the mechanism and path (and ``fast``), else :func:`sc_field` of
    :func:`point_kernel` (``fast=False``: of the generic kernel)."""
    builder = FUSED.get(_key(mechanism, path)) if fast and mechanism.diagonal else None
    if builder is not None:
        return builder(mechanism, path, profile, gain, normalize)
    kernel = point_kernel(mechanism, path, fast)
    return sc_field(kernel, profile, gain, normalize, mechanism.diagonal)
