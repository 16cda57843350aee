"""Closed-loop singularity-consistent tracking along a path (paper section 5, eq. 19).

:func:`track` integrates ``qdot = -J^+ Lambda eta + b(t) nu(q)`` (see
:mod:`sccli.motion.controller`) from a start ``q0`` that may lie off the path-induced curve,
samples it at the control rate, finds the singular points passed
(:mod:`sccli.motion.passages`) and returns a :class:`TrackResult` with a status, like
``scipy.integrate.solve_ivp``:

* ``completed`` - the run reached its duration;
* ``stalled`` - it met a Type B point (S3/S4, ``nu = 0``), where ``qdot = b nu`` has a
  stationary point; the trajectory ends there, and the point itself is located as
  ``classify`` locates it (Gauss-Newton on ``[eta; nu] = 0`` from the last sample) and
  classified there, so both commands name it alike;
* ``failed`` - the integration could not go on (non-finite state, ``s`` left the
  path's ``s_range``); ``message`` says why and where.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass, fields

import numpy as np

from sccli.core import sc
from sccli.core.text import vector
from sccli.kernels.batched import evaluate, profile_values
from sccli.kernels.integrate import compiled_rk4, compiled_rk4_chunks
from sccli.motion.controller import sc_rate
from sccli.motion.fused import closed_loop
from sccli.motion.integrate import CHUNK, CHUNKED, INTEGRATORS, Integration, in_chunks, steps
from sccli.motion.passages import finish, raw_passages
from sccli.motion.result import StallPoint, TrackResult, TrackRun
from sccli.motion.samples import Collect, Return, RunStats, Samples, row_norms, wrapped

__all__ = [
    "Return",
    "StallPoint",
    "TrackResult",
    "TrackRun",
    "closest_return",
    "track",
    "track_stream",
    "wrapped",
]


def closest_return(t, q, transient: float, periods=None) -> Return:
    """The closest approach of ``q(t)`` to ``q(0)`` after ``transient``
    (:meth:`RunStats.closest_return` of the samples ``t``, ``q``)."""
    q = np.asarray(q, dtype=float)
    stats = RunStats(transient, periods)
    stats.update(np.asarray(t, dtype=float), q, np.zeros_like(q), np.zeros((len(q), 1)))
    return stats.closest_return()


def periods_of(mechanism, path) -> np.ndarray:
    """Period of each augmented coordinate: the path's in ``s``, ``2 pi`` for angles."""
    theta = 2 * np.pi if mechanism.periodic else np.inf
    return np.array([getattr(path, "period", np.inf)] + [theta] * mechanism.n)


def track(mechanism, path, q0, run, tol=sc.TOL, near_tol=sc.NEAR_TOL, progress=None, fast=True):
    """Simulate SC tracking (eq. 19) from ``q0`` with the settings ``run``.

    Parameters
    ----------
    mechanism, path
        A :class:`~sccli.mechanisms.Mechanism` and a path of :mod:`sccli.core.paths`.
    q0 : array_like, shape (n+1,)
        Start ``(s, theta)``; may lie off ``eta = 0``.
    run : sccli.spec.run.RunSettings
    tol, near_tol : float
        Classification tolerances for the events (see :mod:`sccli.core.sc`).
    progress : callable(fraction) or None
    fast : bool
        Use the compiled RK4 of :mod:`sccli.kernels` where it covers the mechanism and wins,
        else a fused field from :data:`sccli.motion.fused.FUSED` or a float kernel from
        :data:`sccli.motion.kernels.KERNELS` when one fits.

    Returns
    -------
    TrackResult
        The whole run in memory (:func:`memory_estimate`); :func:`track_stream` hands the
        samples to a sink instead.
    """
    keep = Collect()
    done = track_stream(mechanism, path, q0, run, keep, tol, near_tol, progress, fast)
    return TrackResult.join(done, keep.samples())


def track_stream(
    mechanism, path, q0, run, sink, tol=sc.TOL, near_tol=sc.NEAR_TOL, progress=None, fast=True,
    chunk=CHUNK,
) -> TrackRun:  # fmt: skip
    """:func:`track` in bounded memory: the samples go to ``sink.write(Samples)`` chunk by
    chunk (``chunk`` samples, see :mod:`sccli.motion.samples`); events and summary figures
    are gathered as they go.

    Each sample is linearized and measured once (the stall test, the recorded rates and the
    passages share it), except two samples per chunk that overlap the previous chunk so that
    a passage between chunks is found.

    Returns
    -------
    TrackRun
    """

    def field():  # the float loops' field, built only where one runs (hexa: 0.7 ms)
        return closed_loop(mechanism, path, run.b, run.gain, run.normalize, fast)

    branch = _branch_run(mechanism, path, q0, run, field, progress, tol, chunk, fast)
    if branch is not None:
        chunks = branch.chunks
    else:  # the compiled RK4 where it covers the mechanism and wins, else the float loop
        stop = _range_stop(path)
        chunks = (
            compiled_rk4_chunks(mechanism, path, q0, run, stop, progress, chunk) if fast else None
        )
        if chunks is None:
            chunks = CHUNKED[run.integrator](
                field(), q0, run.duration, run.rate, stop, progress, chunk=chunk, rtol=run.rtol,
                atol=run.atol,
            )  # fmt: skip
    periods = periods_of(mechanism, path)
    stats, found, tail = RunStats(run.transient, periods), [], None
    stall, nu_max, last = None, 0.0, None
    for t, q in chunks:
        if tail is not None:  # the last two samples of the previous chunk, then this one's
            t, q = np.concatenate([tail.t, t]), np.concatenate([tail.q, q])
        old = 0 if tail is None else len(tail.t)
        lin = _evaluate(mechanism, path, q)
        m = sc.measures(lin)
        low = np.flatnonzero(m.nu[old:] < tol)
        if len(low):  # reached a Type B point: the trajectory ends there
            stall = old + int(low[0])
            cut = slice(0, stall + 1)
            t, q, lin, m = t[cut], q[cut], _take(lin, cut), _cut(m, cut)
        b = profile_samples(run.b, t[old:])
        if branch is not None:  # b's sign after each branch passage
            b = b * branch.sign[stats.samples : stats.samples + len(b)]
        new = slice(old, None)
        qdot = _record_rate(_take(lin, new), b, run.gain, run.normalize)
        if tail is not None:
            qdot = np.concatenate([tail.qdot, qdot])
        nu = lin.nu()
        samples = Samples(t[new], q[new], qdot[new], lin.eta[new], nu[new], b)
        sink.write(samples)
        stats.update(samples.t, samples.q, samples.qdot, samples.eta)
        nu_max = max(nu_max, float(row_norms(nu[new]).max()))
        found += raw_passages(mechanism, path, t, q, qdot, tol, near_tol, lin, m, max(old - 1, 0))
        tail, last = Samples(t[-2:], q[-2:], qdot[-2:], None, None, None), _take(lin, -1)
        if stall is not None:
            break
    # "stopped" is the s_range stop: the path ends there, which ends the run normally
    status = {"completed": "completed", "stopped": "path_end"}.get(chunks.status, "failed")
    message = chunks.message + (FAILED_HINT if status == "failed" else "")
    if branch is not None and branch.end is not None:
        status, message = branch.end
    if stall is None and float(np.linalg.norm(last.nu())) < STALL_RATIO * nu_max:
        # the run ends slowing down towards a Type B point it approaches without reaching
        end = sc.classify_point(last, tol, near_tol)
        stall = -1 if end.kind in ("S3", "S4") else None
    located = None
    if stall is not None:
        located = stall_point(mechanism, path, last.q, tol, near_tol)
        status = "stalled"
        p = located.point
        note = "" if branch is None else branch.note
        message = (
            f"stalled at a Type B point ({p.label}, chains {list(p.chains)}) at"
            f" s = {located.q[0]:.6g}, theta = {vector(located.q[1:])}, approached by"
            f" t = {stats.t_end:.6g} s: nu -> 0, qdot = b nu has a stationary point"
        ) + (f"; {note}" if note else "")
    events = finish(found, stats.t_end - stats.t_first, near_tol)
    extra = {}
    if branch is not None and branch.passages:
        # a branch passage is one step, not motion: what interpolation sees inside it (an S1
        # where a chain's mode flips across the step) is the passage itself
        steps_ = [(p.t, p.t + 1.0 / run.rate) for p in branch.passages]
        events = [e for e in events if not any(a < e.t < b for a, b in steps_)]
        extra = {"branch_passages": branch.passages}
    return TrackRun("SC", status, message, events, run.transient, stats, periods, located, extra)


@dataclass(frozen=True)
class _Branched:
    """A run through Type B points onto chosen branches (``run.branch``), held whole:
    its samples as :class:`~sccli.motion.integrate.Chunks`, the sign of ``b`` at each sample,
    the passages, and the ``(status, message)`` the passages end the run with (or None)."""

    chunks: object
    sign: np.ndarray
    passages: list
    note: str
    end: tuple | None


def branching(run) -> bool:
    """The run passes Type B points onto chosen branches (``run.branch`` other than stall):
    its samples are held in memory (:func:`sccli.branches.passage.pass_branches`)."""
    return any(c != "stall" for c in getattr(run, "branch", ("stall",)))


def _branch_run(mechanism, path, q0, run, field, progress, tol, chunk, fast=True):
    """The whole run with its branch passages (:func:`branching`, a :class:`_Branched`), or
    None when it has none. A passage resumes with the float field after a compiled run;
    ``field()`` builds the float loop's field where no compiled run covers it."""
    if not branching(run):
        return None
    from sccli.branches.passage import pass_branches

    integrate = INTEGRATORS[run.integrator]
    sol = compiled_rk4(mechanism, path, q0, run, _range_stop(path), progress) if fast else None
    if sol is None:
        sol = integrate(
            field(), q0, run.duration, run.rate, _range_stop(path), progress, rtol=run.rtol,
            atol=run.atol,
        )  # fmt: skip
    resume = _resumer(mechanism, path, run, integrate, fast)
    t, q, sign, end, text, passages, note = pass_branches(mechanism, path, run, sol.t, sol.q,
                                                          resume, tol)  # fmt: skip
    whole = Integration(t, q, sol.status, sol.message)
    return _Branched(in_chunks(whole, chunk), sign, passages, note,
                     None if end is None else (end, text))  # fmt: skip


def memory_estimate(run, n: int) -> int:
    """Bytes a run of ``n`` chains needs when its samples are kept in memory (:func:`track`,
    ``scp compare``, figures): the arrays of :class:`TrackResult` and their chunks, joined."""
    samples = steps(run.duration, run.rate)[0] + 1
    return 2 * samples * 8 * (2 + 3 * (n + 1) + n)


def stall_point(mechanism, path, q_end, tol, near_tol) -> StallPoint:
    """The Type B point a run stalled towards, located from its last sample ``q_end`` as
    ``classify`` locates one (:func:`sccli.curve.events.polish_type_b`) and classified at
    the located point; the last sample itself if the refinement does not converge."""
    from sccli.curve.events import polish_type_b  # the curve tracer: only for a stalled run
    from sccli.curve.trace import Curve

    curve = Curve(mechanism, path, q_end)
    u = polish_type_b(curve, curve.to_u(q_end), reach=0.1 * curve.length, iters=30)
    q = curve.to_q(u)
    return StallPoint(q, sc.classify_point(sc.linearize(mechanism, path, q), tol, near_tol))


def _resumer(mechanism, path, run, integrate, fast):
    """``resume(q_start, t_start, factor)`` for :func:`sccli.branches.passage.pass_branches`:
    the same closed loop from ``q_start`` at ``t_start`` to the end, ``b`` times ``factor``."""
    from sccli.branches.passage import Shifted

    def resume(q_start, t_start, factor):
        rest = run.duration - t_start
        if rest <= 0:
            return np.zeros(0), np.zeros((0, len(q_start))), "completed", "the run's end"
        b = Shifted(run.b, t_start, factor)
        f = closed_loop(mechanism, path, b, run.gain, run.normalize, fast)
        sol = integrate(f, q_start, rest, run.rate, _range_stop(path), None, rtol=run.rtol,
                        atol=run.atol)  # fmt: skip
        status = {"completed": "completed", "stopped": "path_end"}.get(sol.status, "failed")
        return t_start + sol.t, sol.q, status, sol.message

    return resume


#: Added to the message of a run whose integration broke down.
FAILED_HINT = (
    "; |nu| sets the speed (qdot = b nu), so a large b or a large mechanism can make the"
    " motion explode: try a smaller b, run.normalize: true (then b is the speed along the"
    " curve), or a smaller gain"
)

#: A run ending with ``|nu|`` below this fraction of its largest value has slowed to a stop.
STALL_RATIO = 1e-2


def profile_samples(profile, t: np.ndarray) -> np.ndarray:
    """``b`` at the sample times ``t``, shape ``(m,)``: compiled when the kernels are loaded,
    else the profile's own ``values`` (the same arithmetic on arrays), else one call a time."""
    b = profile_values(profile, t)
    if b is None and hasattr(profile, "values"):
        b = profile.values(t)
    return np.array([profile(float(x)) for x in t]) if b is None else b


def _record_rate(lin, b, gain, normalize) -> np.ndarray:
    """Eq. 19 at every sample (batched); NaN where ``nu = 0`` exactly."""
    try:
        with np.errstate(all="ignore"):
            return sc_rate(lin, b, gain, normalize)
    except np.linalg.LinAlgError:
        out = np.full(lin.q.shape, np.nan)
        for k in range(len(b)):
            with contextlib.suppress(np.linalg.LinAlgError):
                out[k] = sc_rate(_take(lin, k), b[k], gain, normalize)
        return out


def _evaluate(mechanism, path, q) -> sc.Linearization:
    """The samples' linearization, with their ``nu`` and measures when the compiled kernels
    evaluate them in one pass (:func:`sccli.kernels.batched.evaluate`)."""
    lin = evaluate(mechanism, path, q)
    return sc.linearize(mechanism, path, q) if lin is None else lin


def _take(lin: sc.Linearization, k) -> sc.Linearization:
    """The linearization at sample(s) ``k`` (an index or a slice), with its known ``nu`` and
    measures, if any."""
    known_nu = None if lin.known_nu is None else lin.known_nu[k]
    known = None if lin.known_measures is None else _cut(lin.known_measures, k)
    return sc.Linearization(
        lin.q[k], lin.eta[k], lin.j_s[k], lin.d_theta[k], lin.d_pose[k], lin.tangent[k],
        lin.diagonal, lin.twist_weights, lin.actuator_scale, known_nu, known,
    )  # fmt: skip


def _cut(m: sc.Measures, k) -> sc.Measures:
    """The measures at sample(s) ``k`` (an index or a slice); None fields stay None."""
    return sc.Measures(
        **{f.name: None if (v := getattr(m, f.name)) is None else v[k] for f in fields(m)}
    )


def _range_stop(path):
    """A ``stop`` callback that ends the run when ``s`` leaves ``path.s_range``."""
    lo, hi = path.s_range
    if not (np.isfinite(lo) or np.isfinite(hi)):
        return None

    def stop(t, q, qdot):
        if not lo <= q[0] <= hi:
            return f"s = {q[0]:.6g} left the path's s_range [{lo:g}, {hi:g}] at t = {t:.6g} s"
        return None

    stop.bounds = (lo, hi)
    return stop
