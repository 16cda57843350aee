"""Compiled versions of the numpy evaluations of a run (linearize, measures, rates, ``b``).

Used only when numba is already loaded in the process (a run or batch that paid for it), not
forbidden (``SCCLI_KERNELS=numpy``) and, for batches, the batch is large; each returns None when
it does not apply, and the caller keeps numpy.
The numbers equal numpy's to about ``1e-15`` (tests hold them to 1e-12).
"""

from __future__ import annotations

import numpy as np

from sccli.core import platform, sc
from sccli.kernels import policy

#: Fewest points for which the compiled batch beats numpy's batched calls.
MIN_POINTS = 64
#: Models of the last mechanisms and paths linearized, by identity (kept alive with them).
_MODELS: dict = {}


def cached_model(mechanism, path):
    """:func:`sccli.kernels.model.model` of ``mechanism`` on ``path``, kept for the next call
    with the same objects (hexa: 0.27 ms a model)."""
    from sccli.kernels.model import model

    key = (id(mechanism), id(path))
    if key not in _MODELS:
        if len(_MODELS) > 64:
            _MODELS.clear()
        _MODELS[key] = (mechanism, path, model(mechanism, path))
    return _MODELS[key][2]


def loaded_model(mechanism, path):
    """The compiled kernels' :class:`~sccli.kernels.model.Model` of ``mechanism`` on ``path``,
    or None (numba not loaded, or a mechanism or path they do not cover)."""
    return cached_model(mechanism, path) if loaded() else None


def linearize(mechanism, path, q):
    """:func:`sccli.core.sc.linearize` on the compiled kernels, or None (not loaded, or
    a mechanism or path they do not cover)."""
    m = loaded_model(mechanism, path)
    if m is None:
        return None
    from sccli.kernels.trace import linearization

    return linearization(m, mechanism, path, q)


def evaluate(mechanism, path, q):
    """:func:`sccli.core.sc.linearize` of the samples ``q (N, n+1)`` with their ``nu`` and
    :func:`sccli.core.sc.measures` computed in the same compiled pass (the Linearization's
    ``known_nu`` and ``known_measures``), or None (as :func:`linearize`)."""
    q = np.asarray(q, dtype=float)
    if not loaded() or q.ndim != 2:
        return None
    m = cached_model(mechanism, path)
    if m is None:
        return None
    from sccli.kernels.compiled.samples import evaluate as compiled_evaluate

    count, n, dof = len(q), m.n, len(m.tangent)
    eta, js, d = np.empty((count, n)), np.empty((count, n)), np.empty((count, n))
    d_pose, nu = np.empty((count, n, dof)), np.empty((count, n + 1))
    theta, s_chain, scalars = np.empty((count, n)), np.empty((count, n)), np.empty((4, count))
    compiled_evaluate(
        m.chains, m.u, np.ascontiguousarray(q), m.tangent, m.weights, m.scale, eta, js, d,
        d_pose, nu, theta, s_chain, scalars,
    )  # fmt: skip
    known = sc.Measures(theta, None, s_chain, *scalars)
    tangent = np.broadcast_to(m.tangent, (count, dof))
    return sc.Linearization(
        q, eta, js, d, d_pose, tangent, True, m.weights, m.scale, nu, known
    )  # fmt: skip


def loaded() -> bool:
    return policy.loaded() and policy.choice() != "numpy"


def _applies(lin) -> bool:
    return loaded() and lin.diagonal and lin.eta.ndim == 2 and len(lin.eta) >= MIN_POINTS


def measures(lin):
    """:func:`sccli.core.sc.measures` of a diagonal linearization (one point or a batch), or
    None."""
    if not (loaded() and lin.diagonal and lin.eta.ndim in (1, 2)):
        return None
    from sccli.kernels import compiled

    if lin.eta.ndim == 1:  # one point: one call, no batch axes (the location loops' case)
        n = lin.n
        out = np.empty(2 * n + 4)
        compiled.measures_one(*_point_arrays(lin), out)
        s, nu, p, p_det = out[2 * n :]
        return sc.Measures(out[:n], None, out[n : 2 * n], s, nu, p, p_det)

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
    p, p_det = np.empty(count), np.empty(count)
    dp_hat = np.ascontiguousarray(platform.platform_matrix(lin), dtype=float)
    compiled.platform(dp_hat, p, p_det)
    return sc.Measures(theta, None, s_chain, s, nu, p, p_det)


def _point_arrays(lin):
    """The arrays of a one-point diagonal linearization as the compiled kernels take them."""
    return (
        _floats(lin.d_pose), _floats(lin.tangent), _floats(lin.j_s), _floats(lin.d_theta),
        _floats(lin.twist_weights), _floats(lin.actuator_scale),
    )  # fmt: skip


def _floats(x):
    return np.ascontiguousarray(x, dtype=float)


def platform_measures(lin):
    """``(p, p_det)`` of :func:`sccli.core.platform.platform_measures` at one point, or None."""
    if not (loaded() and lin.eta.ndim == 1):
        return None
    from sccli.kernels import compiled

    p, p_det = compiled.platform_one(_floats(lin.d_pose), _floats(lin.twist_weights))
    return np.float64(p), np.float64(p_det)


def null_space(lin):
    """:meth:`sccli.core.sc.Linearization.nu` at one point (diagonal), or None."""
    if not (loaded() and lin.diagonal and lin.eta.ndim == 1):
        return None
    from sccli.kernels import compiled

    out = np.empty(lin.n + 1)
    compiled.null_space_one(_floats(lin.j_s), _floats(lin.d_theta), out)
    return out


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
