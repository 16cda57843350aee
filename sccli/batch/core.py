"""The batch core: one outcome per scenario, in order, as the one-by-one commands give it."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

#: What the one-by-one command exits with when the computation could not be completed.
EXIT_OK, EXIT_COMPUTE = 0, 3


@dataclass(frozen=True)
class Outcome:
    """One case of a batch.

    Attributes
    ----------
    status : str
        The result's status (``closed``, ``stalled``, ``completed``, ``path_end``, ``failed``,
        ...), ``failed`` when the case raised.
    exit_code : int
        0 or 3: what ``scp classify`` / ``scp track`` exits with before any check.
    message : str
    result : ClassifyResult or TrackResult or None
        None when the case raised.
    """

    status: str
    exit_code: int
    message: str
    result: object


def classify_many(scenarios: Sequence, *, progress: Callable[[int], None] | None = None):
    """Classify every scenario (as ``scp classify`` does with the scenario's own settings).

    Parameters
    ----------
    scenarios : sequence of Scenario
    progress : callable(done: int) or None
        Called after each case with the number of cases done.

    Returns
    -------
    list of Outcome

    Notes
    -----
    The batch uses the compiled tracer loops of :mod:`sccli.kernels` (shared by every case of
    the batch, whatever the mechanism's parameters) when the whole batch is long enough to
    pay for loading numba; the results are those of :func:`sccli.curve.classify.classify`
    either way (to 1e-12, tested).
    """
    from sccli.curve.classify import CLASSIFY_COST, Settings, classify
    from sccli.kernels.policy import warm

    scenarios = list(scenarios)
    work = sum(CLASSIFY_COST * getattr(s.mechanism, "n", 0) for s in scenarios)
    compiled = warm(work)  # one decision for the batch: numba loads once

    def one(sc_):
        settings = Settings(**sc_.classify_options)
        return classify(sc_.mechanism, sc_.path, sc_.q0, settings, compiled=compiled)

    return _run(scenarios, one, progress)


def track_many(scenarios: Sequence, *, progress: Callable[[int], None] | None = None):
    """Track every scenario (as ``scp track`` does with the scenario's ``run`` block).

    Parameters
    ----------
    scenarios : sequence of Scenario
    progress : callable(done: int) or None

    Returns
    -------
    list of Outcome

    Notes
    -----
    A batch long enough to pay for loading numba runs every case its kernels cover compiled
    (the same samples as the float loop, to 1e-12, tested).
    """
    from sccli.kernels.policy import warm
    from sccli.motion.track import track

    scenarios = list(scenarios)
    warm(sum(_numpy_seconds(s) for s in scenarios))  # numba loads once

    def one(sc_):
        tol, near_tol = sc_.tolerances
        return track(sc_.mechanism, sc_.path, sc_.q0, sc_.track_settings, tol, near_tol)

    return _run(scenarios, one, progress)


def _numpy_seconds(sc_) -> float:
    """The float loop's estimated seconds for a case's run (0 when the case is broken)."""
    from sccli.kernels.integrate import numpy_seconds

    try:
        return numpy_seconds(sc_.mechanism, sc_.path, sc_.track_settings)
    except Exception:  # a broken case fails in its own run, not here
        return 0.0


def _run(scenarios, one, progress) -> list[Outcome]:
    outcomes = []
    for done, sc_ in enumerate(scenarios, start=1):
        outcomes.append(_outcome(one, sc_))
        if progress is not None:
            progress(done)
    return outcomes


def _outcome(one, sc_) -> Outcome:
    try:
        result = one(sc_)
    except Exception as e:  # one broken case must not abort the batch
        where = getattr(sc_, "name", "scenario")
        return Outcome("failed", EXIT_COMPUTE, f"{where}: {type(e).__name__}: {e}", None)
    code = EXIT_OK if result.success else EXIT_COMPUTE
    return Outcome(result.status, code, result.message, result)
