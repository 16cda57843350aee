"""The compiled RK4 run of ``track`` (:func:`sccli.motion.integrate.rk4`, same samples)."""

from __future__ import annotations

import numpy as np

from sccli.kernels.model import model, packed_profile
from sccli.motion.integrate import Integration, steps

#: Seconds the numpy / plain-float RK4 loop spends per step and chain (measured; for the policy).
NUMPY_STEP_COST = 1.5e-5
#: Progress is reported after each of this many chunks of the run.
CHUNKS = 50

_MESSAGES = {1: "float division by zero", 2: "math domain error"}


def compiled_rk4(mechanism, path, q0, run, stop=None, progress=None) -> Integration | None:
    """The RK4 run of eq. 19 by the compiled kernels, or None when they do not cover it or
    would not win (:func:`sccli.kernels.use_compiled`).

    Parameters
    ----------
    mechanism, path, q0, run
        As for :func:`sccli.motion.track.track`.
    stop : callable(t, q, qdot) -> str or None
        Formats the message when ``s`` leaves ``path.s_range``.
    progress : callable(fraction) or None
    """
    from sccli.kernels.policy import use_compiled

    if run.integrator != "rk4":
        return None
    m, prof = model(mechanism, path), packed_profile(run.b)
    n_steps, h = steps(run.duration, run.rate)
    if m is None or prof is None or not use_compiled(n_steps * m.n * NUMPY_STEP_COST):
        return None
    from sccli.kernels import compiled

    lo, hi = (float(x) for x in path.s_range)
    gain = np.array([float(g) for g in run.gain])
    out = np.empty((n_steps + 1, len(q0)))
    out[0] = [float(x) for x in q0]
    k, code, chunk = 0, compiled.OK, max(1, -(-n_steps // CHUNKS))
    while k < n_steps and code == compiled.OK:
        end = min(n_steps, k + chunk)
        k, code = compiled.rk4(m.chains, m.u, gain, prof, run.normalize, lo, hi, h, k, end, out)
        if progress is not None:
            progress(k / n_steps)
    status, message, last = "completed", "completed", k
    if code == compiled.STOPPED:
        t = k * h
        status, message = "stopped", stop(t, out[k].tolist(), None)
    elif code == compiled.NONFINITE:
        status, message = "failed", f"integration failed at t = {k * h + h:.6g} s: non-finite state"
    elif code != compiled.OK:
        status, message = "failed", f"integration failed at t = {k * h:.6g} s: {_MESSAGES[code]}"
    if progress is not None:
        progress(1.0)
    return Integration(h * np.arange(last + 1), out[: last + 1], status, message)
