"""Integrators for ``qdot = f(t, q)`` sampled at a control rate.

``f`` takes and returns plain lists of floats (see :mod:`sccli.motion.kernels` for why). Every
integrator returns an :class:`Integration` sampled at ``t_k = k h``, ``h = duration / N``,
``N = round(duration * rate)``:

* ``rk4`` - classical fixed-step Runge-Kutta at the control rate: the discrete
  controller a robot runs (error O(h^4)). A field with an ``unpacked`` form
  (:class:`sccli.motion.fused.UnpackedField`) of a state length in :data:`UNROLLED` is
  stepped by a loop on separate floats instead of lists (the same samples, bit for bit).
* ``adaptive`` - :func:`scipy.integrate.solve_ivp` (DOP853) with dense output, sampled
  at the same instants.

``stop(t, q, qdot) -> str | None`` is checked before every step (with the step's first
stage); a message ends the run with status ``"stopped"``. Non-finite states end it with
``"failed"``. ``progress(fraction)`` is called now and then.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sccli.core.sc import NUMERIC_ERRORS


@dataclass(frozen=True)
class Integration:
    """Sampled solution.

    Attributes
    ----------
    t : ndarray, shape (N+1,) or fewer when the run ended early
    q : ndarray, shape (len(t), n+1)
    status : str
        ``completed``, ``stopped`` (by ``stop``) or ``failed``.
    message : str
    """

    t: np.ndarray
    q: np.ndarray
    status: str
    message: str


def steps(duration: float, rate: float) -> tuple[int, float]:
    """Number of steps and step length for a run."""
    n = max(1, round(duration * rate))
    return n, duration / n


#: The adaptive integrator gives up after this many right-hand-side evaluations per output
#: sample: far beyond what a smooth run needs (about 1), so it means stiff or exploding motion.
MAX_EVALS_PER_SAMPLE = 50


class _TooManyEvaluations(Exception):
    pass


#: Samples per chunk of :func:`rk4_chunks`: small enough to bound memory, large enough that
#: the per-chunk numpy work (linearize, measures, CSV text) runs at batch speed.
CHUNK = 8192


class Chunks:
    """An iterator of ``(t, q)`` sample chunks; ``status`` and ``message`` are final once it is
    exhausted (``completed``, ``stopped`` or ``failed``, as :class:`Integration`)."""

    def __init__(self, generator_function, *args):
        self.status, self.message = "completed", "completed"
        self._it = generator_function(self, *args)

    def __iter__(self):
        return self._it

    def stop(self, reason: str) -> None:
        """The run ended at a ``stop`` callback's ``reason``."""
        self.status, self.message = "stopped", reason

    def fail(self, t: float, error: Exception | None = None) -> None:
        """The integration failed at ``t``: on ``error``, or on a non-finite state."""
        why = "non-finite state" if error is None else error
        self.status, self.message = "failed", f"integration failed at t = {t:.6g} s: {why}"


def rk4_chunks(f, q0, duration, rate, stop=None, progress=None, chunk=CHUNK, **_) -> Chunks:
    """Fixed-step classical RK4 as :func:`rk4`, its samples yielded in chunks of ``chunk``.

    Yields ``(t, q)``: ``t`` shape ``(m,)``, ``q`` shape ``(m, n+1)``, consecutive and not
    overlapping (the first chunk starts with ``q0``). The samples are those of :func:`rk4`.
    """
    loop = UNROLLED.get(len(q0), _rk4_chunks) if hasattr(f, "unpacked") else _rk4_chunks
    return Chunks(loop, f, q0, duration, rate, stop, progress, chunk)


def _rk4_chunks(state, f, q0, duration, rate, stop, progress, chunk):
    n_steps, h = steps(duration, rate)
    h2, h6 = 0.5 * h, h / 6.0
    q = [float(x) for x in q0]
    batches = _Batches(q, h, n_steps, chunk, progress)
    isfinite = math.isfinite
    for k in range(n_steps):
        t = k * h
        try:
            k1 = f(t, q)
            if stop is not None:
                reason = stop(t, q, k1)
                if reason:
                    state.stop(reason)
                    break
            k2 = f(t + h2, [a + h2 * b for a, b in zip(q, k1, strict=False)])
            k3 = f(t + h2, [a + h2 * b for a, b in zip(q, k2, strict=False)])
            k4 = f(t + h, [a + h * b for a, b in zip(q, k3, strict=False)])
        except NUMERIC_ERRORS as e:
            state.fail(t, e)
            break
        q = [
            a + h6 * (b1 + 2.0 * (b2 + b3) + b4)
            for a, b1, b2, b3, b4 in zip(q, k1, k2, k3, k4, strict=False)
        ]
        if not isfinite(sum(q)):  # a NaN or inf anywhere makes the sum non-finite
            state.fail(t + h)
            break
        if batches.add(q, k):
            yield batches.take()
    yield from batches.finish()


def _rk4_chunks_3(state, f, q0, duration, rate, stop, progress, chunk):
    """:func:`_rk4_chunks` for a state of three floats ``(s, a, b)`` (two chains) and an
    unpacked field (:class:`sccli.motion.fused.UnpackedField`): the same stage arithmetic
    element by element, without lists, so the samples are bit-identical. A stop with
    ``bounds = (lo, hi)`` (the ``s_range`` stop of :mod:`sccli.motion.track`, which speaks
    exactly when ``s`` leaves ``[lo, hi]``) is called only then."""
    n_steps, h = steps(duration, rate)
    h2, h6 = 0.5 * h, h / 6.0
    field = f.unpacked
    s, a, b = (float(x) for x in q0)
    batches = _Batches((s, a, b), h, n_steps, chunk, progress)
    isfinite = math.isfinite
    lo, hi = getattr(stop, "bounds", (math.nan, math.nan))  # NaN: call it at every step
    for k in range(n_steps):
        t = k * h
        try:
            k1s, k1a, k1b = field(t, s, a, b)
            if stop is not None and not lo <= s <= hi:
                reason = stop(t, [s, a, b], [k1s, k1a, k1b])
                if reason:
                    state.stop(reason)
                    break
            k2s, k2a, k2b = field(t + h2, s + h2 * k1s, a + h2 * k1a, b + h2 * k1b)
            k3s, k3a, k3b = field(t + h2, s + h2 * k2s, a + h2 * k2a, b + h2 * k2b)
            k4s, k4a, k4b = field(t + h, s + h * k3s, a + h * k3a, b + h * k3b)
        except NUMERIC_ERRORS as e:
            state.fail(t, e)
            break
        s = s + h6 * (k1s + 2.0 * (k2s + k3s) + k4s)
        a = a + h6 * (k1a + 2.0 * (k2a + k3a) + k4a)
        b = b + h6 * (k1b + 2.0 * (k2b + k3b) + k4b)
        if not isfinite(s + a + b):
            state.fail(t + h)
            break
        if batches.add((s, a, b), k):
            yield batches.take()
    yield from batches.finish()


class _Batches:
    """The RK4 loops' samples gathered into chunks of ``chunk`` (the first starts with the
    start state), with the run's ``progress`` reported about every 1% of its ``n_steps``."""

    def __init__(self, start, h: float, n_steps: int, chunk: int, progress):
        self.out, self.first = [start], 0
        self.h, self.n_steps, self.chunk, self.progress = h, n_steps, chunk, progress
        self.every = max(1, n_steps // 100)

    def add(self, sample, k: int) -> bool:
        """Keep the sample after step ``k``; True when a chunk is full (:meth:`take` it)."""
        self.out.append(sample)
        if self.progress is not None and k % self.every == 0:
            self.progress(k / self.n_steps)
        return len(self.out) == self.chunk

    def take(self):
        """``(t, q)`` of the samples kept since the last chunk."""
        out, first = self.out, self.first
        self.out, self.first = [], first + len(out)
        return self.h * np.arange(first, first + len(out)), np.array(out)

    def finish(self):
        """The last, partial chunk (if any), after the final progress report."""
        if self.progress is not None:
            self.progress(1.0)
        if self.out:
            yield self.take()


#: RK4 loops unrolled for an unpacked field, by the length of the state.
UNROLLED = {3: _rk4_chunks_3}


def rk4(f, q0, duration, rate, stop=None, progress=None, **_) -> Integration:
    """Fixed-step classical RK4 sampled at every step."""
    return collect(rk4_chunks(f, q0, duration, rate, stop, progress))


def collect(chunks: Chunks) -> Integration:
    """The whole :class:`Integration` of a :class:`Chunks` iterator."""
    parts = list(chunks)
    t = np.concatenate([p[0] for p in parts])
    return Integration(t, np.concatenate([p[1] for p in parts]), chunks.status, chunks.message)


def in_chunks(integration: Integration, chunk: int = CHUNK) -> Chunks:
    """A whole :class:`Integration` as a :class:`Chunks` iterator (for :func:`adaptive`)."""

    def pieces(state):
        state.status, state.message = integration.status, integration.message
        for k in range(0, len(integration.t), chunk):
            yield integration.t[k : k + chunk], integration.q[k : k + chunk]

    return Chunks(pieces)


def adaptive(f, q0, duration, rate, stop=None, progress=None, rtol=1e-10, atol=1e-12):
    """:func:`scipy.integrate.solve_ivp` (DOP853), dense output sampled at the rate.

    ``stop`` is checked on the samples afterwards; the run is cut at the first hit.
    """
    from scipy.integrate import solve_ivp

    n_steps, h = steps(duration, rate)

    budget = [MAX_EVALS_PER_SAMPLE * (n_steps + 1) + 1000]

    def rhs(t, y):
        budget[0] -= 1
        if budget[0] < 0:
            raise _TooManyEvaluations(t)
        if progress is not None:
            progress(min(t / duration, 1.0))
        return np.array(f(t, y.tolist()))

    try:
        with np.errstate(all="ignore"):
            sol = solve_ivp(rhs, (0.0, duration), np.asarray(q0, float), "DOP853",
                            dense_output=True, rtol=rtol, atol=atol)  # fmt: skip
    except NUMERIC_ERRORS as e:
        return Integration(np.zeros(1), np.asarray(q0, float)[None], "failed", str(e))
    except _TooManyEvaluations as e:
        message = (
            f"adaptive integration gave up at t = {e.args[0]:.6g} s after"
            f" {MAX_EVALS_PER_SAMPLE} evaluations per output sample: the motion is stiff or"
            " exploding (a very large b or gain?); try rk4 or smaller values"
        )
        return Integration(np.zeros(1), np.asarray(q0, float)[None], "failed", message)
    if len(sol.t) < 2:  # no step taken
        message = f"integration failed at t = 0 s: solve_ivp: {sol.message}"
        return Integration(np.zeros(1), np.asarray(q0, float)[None], "failed", message)
    t = h * np.arange(n_steps + 1)
    t = t[t <= sol.t[-1] + 1e-12]
    q = sol.sol(t).T
    status = "completed" if sol.status == 0 else "failed"
    message = "completed" if sol.status == 0 else f"solve_ivp: {sol.message}"
    good = np.all(np.isfinite(q), axis=1)
    if not good.all():
        cut = max(int(np.argmin(good)), 1)  # the start is always kept
        t, q = t[:cut], np.vstack([np.asarray(q0, float)[None], q[1:cut]])
        status, message = "failed", f"integration failed near t = {t[-1]:.6g} s: non-finite state"
    if stop is not None:
        for k in range(len(t)):
            try:
                reason = stop(float(t[k]), q[k].tolist(), f(float(t[k]), q[k].tolist()))
            except NUMERIC_ERRORS as e:
                t, q = t[: k + 1], q[: k + 1]
                status, message = "failed", f"integration failed at t = {t[-1]:.6g} s: {e}"
                break
            if reason:
                t, q = t[:k + 1], q[:k + 1]  # fmt: skip
                status, message = "stopped", reason
                break
    if progress is not None:
        progress(1.0)
    return Integration(t, q, status, message)


def adaptive_chunks(f, q0, duration, rate, stop=None, progress=None, chunk=CHUNK, **options):
    """:func:`adaptive` as a :class:`Chunks` iterator (the whole run is held in memory)."""
    return in_chunks(adaptive(f, q0, duration, rate, stop, progress, **options), chunk)


#: Integrators by the name used in ``run.integrator`` and ``--integrator``.
INTEGRATORS = {"rk4": rk4, "adaptive": adaptive}
#: The same, as iterators of sample chunks (bounded memory for ``rk4``).
CHUNKED = {"rk4": rk4_chunks, "adaptive": adaptive_chunks}
#: Integrators whose memory does not grow with the run (:data:`CHUNKED` streams them).
STREAMED = ("rk4",)
