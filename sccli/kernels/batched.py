"""Compiled versions of the batched numpy post-processing of a run (measures, rates, ``b``).

Used only when numba is already loaded in the process (a run or batch that paid for it) and
the batch is large; each returns None when it does not apply, and the caller keeps numpy.
The numbers equal numpy's to about ``1e-15`` (tests hold them to 1e-12).
"""

from __future__ import annotations

import numpy as np

from sccli.kernels.policy import loaded

#: Fewest points for which the compiled batch beats numpy's batched calls.
MIN_POINTS = 64


def _applies(lin) -> bool:
    return loaded() and lin.diagonal and lin.eta.ndim == 2 and len(lin.eta) >= MIN_POINTS


def measures(lin):
    """:func:`sccli.core.sc.measures` of a batched diagonal linearization, or None."""
    if not _applies(lin):
        return None
    from sccli.core import sc
    from sccli.kernels import compiled

    count, n = lin.eta.shape
    theta, s_chain, s, nu = (
        np.empty((count, n)),
        np.empty((count, n)),
        np.empty(count),
        np.empty(count),
    )
    tangent = np.ascontiguousarray(np.broadcast_to(lin.tangent, (count, lin.d_pose.shape[-1])))
    compiled.measures_diagonal(
        np.ascontiguousarray(lin.d_pose, dtype=float), tangent, np.ascontiguousarray(lin.j_s),
        np.ascontiguousarray(lin.d_theta), np.asarray(lin.twist_weights, dtype=float),
        np.asarray(lin.actuator_scale, dtype=float), theta, s_chain, s, nu,
    )  # fmt: skip
    return sc.Measures(theta, None, s_chain, s, nu)


def rates(lin, b, gain, normalize: bool):
    """:func:`sccli.motion.controller.sc_rate` at batched points (diagonal), or None."""
    if not _applies(lin):
        return None
    from sccli.kernels import compiled

    out = np.empty(lin.q.shape)
    b = np.broadcast_to(np.asarray(b, dtype=float), lin.eta.shape[:1]).copy()
    gain = np.broadcast_to(np.asarray(gain, dtype=float), lin.eta.shape[1:]).copy()
    compiled.rates(
        np.ascontiguousarray(lin.eta), np.ascontiguousarray(lin.j_s),
        np.ascontiguousarray(lin.d_theta), gain, b, bool(normalize), out,
    )  # fmt: skip
    return out


def profile_values(profile, t: np.ndarray):
    """``profile(t)`` at every ``t`` (a packed built-in profile), or None."""
    if not loaded() or len(t) < MIN_POINTS:
        return None
    from sccli.kernels import compiled
    from sccli.kernels.model import packed_profile

    p = packed_profile(profile)
    if p is None:
        return None
    out = np.empty(len(t))
    compiled.profiles(p, np.ascontiguousarray(t, dtype=float), out)
    return out
