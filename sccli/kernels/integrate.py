"""The compiled RK4 run of ``track``: the samples of :func:`sccli.motion.integrate.rk4`.

:func:`compiled_rk4_chunks` yields the run in chunks of samples (bounded memory, for a
streamed run); :func:`compiled_rk4` returns it whole as an
:class:`~sccli.motion.integrate.Integration`. Both return None when the kernels do not cover
the mechanism, path or profile, or would not win (:func:`sccli.kernels.use_compiled`).
"""

from __future__ import annotations

import numpy as np

from sccli.kernels.batched import cached_model
from sccli.kernels.model import packed_profile
from sccli.motion.integrate import Integration, steps

#: Seconds a float-loop run costs per RK4 step and chain (measured; for the policy): the
#: composed field of :func:`sccli.motion.controller.sc_field`, and a fused one
#: (:mod:`sccli.motion.fused`; with the post-processing numba would also speed up; whole
#: ``scp track five_bar_paper`` processes break even at a run of 70-80 s).
NUMPY_STEP_COST = 1.5e-5
FUSED_STEP_COST = 6e-6
#: Samples per chunk.
CHUNK = 8192

_MESSAGES = {1: "float division by zero", 2: "math domain error"}


class CompiledChunks:
    """An iterator of ``(t, q)`` sample chunks, consecutive and not overlapping (the first
    starts with ``q0``); ``status`` and ``message`` are final once it is exhausted
    (``completed``, ``stopped`` or ``failed``, as :class:`~sccli.motion.integrate.Integration`)."""

    def __init__(self, m, prof, q0, run, stop, progress, chunk):
        self.status, self.message = "completed", "completed"
        self._it = self._run(m, prof, q0, run, stop, progress, chunk)

    def __iter__(self):
        return self._it

    def _run(self, m, prof, q0, run, stop, progress, chunk):
        from sccli.kernels import compiled

        n_steps, h = steps(run.duration, run.rate)
        lo, hi = (float(x) for x in run_range(stop))
        gain = np.array([float(g) for g in run.gain])
        state = np.array([float(x) for x in q0])
        k = 0
        first = 0  # the first chunk also holds q0 (its row 0)
        while True:
            buf = np.empty((min(chunk - 1 + first, n_steps - k) + 1, len(state)))
            buf[0] = state
            j, code = compiled.rk4(m.chains, m.u, gain, prof, run.normalize, lo, hi, h, k, buf)
            if j or not first:
                yield h * np.arange(k + first, k + j + 1), buf[first : j + 1]
            k, state, first = k + j, buf[j].copy(), 1
            if progress is not None:
                progress(k / n_steps)
            if code != compiled.OK:
                self._fail(code, k, h, state, stop)
                break
            if k >= n_steps:
                break
        if progress is not None:
            progress(1.0)

    def _fail(self, code, k, h, state, stop):
        from sccli.kernels import compiled

        if code == compiled.STOPPED:
            self.status, self.message = "stopped", stop(k * h, state.tolist(), None)
        elif code == compiled.NONFINITE:
            self.status = "failed"
            self.message = f"integration failed at t = {k * h + h:.6g} s: non-finite state"
        else:
            self.status = "failed"
            self.message = f"integration failed at t = {k * h:.6g} s: {_MESSAGES[code]}"


def numpy_seconds(mechanism, path, settings) -> float:
    """The float loop's estimated seconds for a run of ``settings`` (for the policy)."""
    from sccli.motion.fused import fused

    cost = FUSED_STEP_COST if fused(mechanism, path) else NUMPY_STEP_COST
    return steps(settings.duration, settings.rate)[0] * mechanism.n * cost


def run_range(stop) -> tuple[float, float]:
    """The ``s_range`` a ``stop`` callback of :func:`sccli.motion.track` checks (``bounds``)."""
    return getattr(stop, "bounds", (-np.inf, np.inf))


def compiled_rk4_chunks(mechanism, path, q0, run, stop=None, progress=None, chunk=CHUNK):
    """The RK4 run of eq. 19 on the compiled kernels as :class:`CompiledChunks`, or None.

    Parameters
    ----------
    mechanism, path, q0, run
        As for :func:`sccli.motion.track.track`.
    stop : callable(t, q, qdot) -> str or None, with ``bounds = (lo, hi)``
        Ends the run where ``s`` leaves ``[lo, hi]`` and formats the message.
    progress : callable(fraction) or None
    chunk : int
        Samples per chunk.
    """
    from sccli.kernels.policy import use_compiled

    if run.integrator != "rk4":
        return None
    m, prof = cached_model(mechanism, path), packed_profile(run.b)
    if m is None or prof is None or not use_compiled(numpy_seconds(mechanism, path, run)):
        return None
    return CompiledChunks(m, prof, q0, run, stop, progress, chunk)


def compiled_rk4(mechanism, path, q0, run, stop=None, progress=None) -> Integration | None:
    """:func:`compiled_rk4_chunks` joined into one :class:`~sccli.motion.integrate.Integration`."""
    chunks = compiled_rk4_chunks(mechanism, path, q0, run, stop, progress)
    if chunks is None:
        return None
    parts = list(chunks)
    t = np.concatenate([p[0] for p in parts])
    return Integration(t, np.concatenate([p[1] for p in parts]), chunks.status, chunks.message)
