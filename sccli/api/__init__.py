"""The public Python API: what ``scp`` does, as functions returning result objects.

Each function takes a loaded :class:`~sccli.spec.Scenario` or a scenario name or path, and the
options of the command of the same name; the results' ``to_dict()`` is the JSON the command
prints. ``sccli.classify(sc)`` gives the events of ``scp classify`` in the same order (the same
default direction: the way ``scp track`` first moves).

>>> import sccli
>>> sc = sccli.load_scenario("five_bar_paper")
>>> found = sccli.classify(sc)
>>> [(e.label, e.chains) for e in found.events]  # doctest: +NORMALIZE_WHITESPACE
[('S1', (2,)), ('S1', (1,)), ('P', (1, 2)), ('near-S2', (1, 2)), ('P', (1, 2)),
 ('S1', (2,)), ('S1', (1,))]
>>> found.events[3].kind, found.events[3].near
('S2', True)
>>> found.to_dict()["schema"], found.status
('sccli.classify/1', 'closed')
>>> run = sccli.track(sc, duration=2.0)
>>> [(e.label, round(e.t, 3)) for e in run.events]
[('S1', 0.595)]
>>> run.to_dict()["status"]
'completed'

Errors in a scenario or an option raise :class:`~sccli.spec.SpecError` naming the field, as
the CLI does (where it exits with code 2):

>>> try:
...     sccli.track("five_bar_paper", duration=-1)
... except sccli.SpecError as e:
...     print(e)
five_bar_paper (built-in): run.duration: expected a positive number, got -1
"""

from __future__ import annotations

import json
import math
import os

from sccli.api.results import Classification, Comparison, Tracking
from sccli.spec import Scenario, SpecError, build_scenario
from sccli.spec import load_scenario as _load_file
from sccli.spec.fields import Field
from sccli.spec.library import library_entry
from sccli.spec.overrides import apply_overrides

__all__ = [
    "Classification",
    "Comparison",
    "Scenario",
    "SpecError",
    "Tracking",
    "classify",
    "compare",
    "load_scenario",
    "track",
]

#: Run options of ``track`` and ``compare`` (each sets ``run.<name>``).
RUN_OPTIONS = ("duration", "b", "gain", "rate", "integrator")


def load_scenario(source, sets=()) -> Scenario:
    """A validated scenario from a built-in name, a YAML path, or a Scenario (with ``sets``).

    Parameters
    ----------
    source : str, os.PathLike or Scenario
    sets : sequence of str
        ``KEY=VALUE`` overrides, as ``--set`` on the command line (``"path.angle=120deg"``).

    Returns
    -------
    Scenario
    """
    if isinstance(source, Scenario):
        if not sets:
            return source
        document = apply_overrides(source.document, list(sets), library_entry)
        return build_scenario(Field(document, "", source.source), default_name=source.name)
    if not isinstance(source, (str, os.PathLike)):
        raise SpecError(f"expected a scenario, a scenario name or a path, got {source!r}")
    return _load_file(os.fspath(source), list(sets))


def with_run(source, sets=(), **run) -> Scenario:
    """The scenario with run options (``duration``, ``b``, ``gain``, ``rate``, ``integrator``;
    ``None`` = the scenario's) applied as ``--set run.<name>=...`` after ``sets``."""
    sets = list(sets)
    if run.get("b") is not None:
        first = load_scenario(source, sets)
        key = "run.b.value" if isinstance(first.run.value.get("b"), dict) else "run.b"
        sets.append(f"{key}={_yaml(run.pop('b'))}")
    sets += [f"run.{k}={_yaml(v)}" for k, v in run.items() if v is not None]
    return load_scenario(source, sets)


def _yaml(value) -> str:
    """A value as YAML text for an override (strings as given: the CLI's own text)."""
    if isinstance(value, str):
        return value
    if hasattr(value, "tolist"):
        value = value.tolist()
    return json.dumps(value)


def classify_settings(scenario: Scenario, where: str = "classify()", prefix: str = "", **given):
    """Settings of :func:`sccli.curve.classify.classify`: the scenario's ``classify`` block,
    overridden by those of ``direction``, ``tol``, ``near_tol``, ``max_arc`` given (not None).

    ``where`` and ``prefix`` name the options in errors (the CLI: ``command line``, ``--``).
    """
    from sccli.curve.classify import Settings
    from sccli.spec.classify import direction as read_direction

    values = dict(scenario.classify_options)

    def name(key):
        return prefix + (key.replace("_", "-") if prefix else key)

    for key, value in given.items():
        if value is None or value == "":
            continue
        if key == "direction":
            values[key] = read_direction(Field(value, name(key), where))
        elif key in ("tol", "near_tol", "max_arc"):
            values[key] = Field(value, name(key), where).positive()
        else:
            raise TypeError(f"unknown classify option {key!r}")
    if values["near_tol"] < values["tol"]:
        raise SpecError(
            f"{where}: {name('near_tol')}: near_tol ({values['near_tol']:g}) must not be below"
            f" tol ({values['tol']:g})"
        )
    return Settings(**values)


def classify(scenario, *, direction=None, tol=None, near_tol=None, max_arc=None, sets=()):
    """Every singularity along the path-induced curve (``scp classify``).

    Parameters
    ----------
    scenario : Scenario, str or os.PathLike
    direction : {+1, -1, "both"}, optional
        Default: the scenario's ``classify.direction``, else the way ``track`` first moves.
    tol, near_tol, max_arc : float, optional
        Default: the scenario's ``classify`` block, else 1e-6, 0.1, 100.
    sets : sequence of str
        ``KEY=VALUE`` overrides.

    Returns
    -------
    Classification
    """
    sc_ = load_scenario(scenario, sets)
    settings = classify_settings(sc_, direction=direction, tol=tol, near_tol=near_tol,
                                 max_arc=max_arc)  # fmt: skip
    return run_classify(sc_, settings)


def run_classify(scenario: Scenario, settings) -> Classification:
    """:func:`classify` with validated settings (what the CLI calls after its checks)."""
    from sccli.curve.classify import classify as low_classify

    return Classification(
        scenario, low_classify(scenario.mechanism, scenario.path, scenario.q0, settings)
    )


def track(scenario, *, duration=None, b=None, gain=None, rate=None, integrator=None, sets=(),
          progress=None) -> Tracking:  # fmt: skip
    """Simulate singularity-consistent tracking (paper eq. 19; ``scp track``).

    Parameters
    ----------
    scenario : Scenario, str or os.PathLike
    duration, b, gain, rate, integrator : optional
        Override ``run.<name>`` (``b`` sets ``run.b.value`` of a profile); ``gain`` may be
        one number or one per chain.
    sets : sequence of str
        ``KEY=VALUE`` overrides, applied first.
    progress : callable, optional
        Called with the fraction done, in ``[0, 1]``.

    Returns
    -------
    Tracking
    """
    sc_ = with_run(scenario, sets, duration=duration, b=b, gain=gain, rate=rate,
                   integrator=integrator)  # fmt: skip
    return run_track(sc_, progress)


def run_track(scenario: Scenario, progress=None) -> Tracking:
    """:func:`track` of a scenario whose run settings are final."""
    from sccli.motion.track import track as low_track

    settings, (tol, near) = scenario.track_settings, scenario.tolerances
    result = low_track(scenario.mechanism, scenario.path, scenario.q0, settings, tol, near,
                       progress)  # fmt: skip
    return Tracking(scenario, settings, result)


def stream_track(scenario: Scenario, sink, progress=None) -> Tracking:
    """:func:`run_track` in bounded memory: each chunk of samples goes to
    ``sink.write(samples)`` (:class:`sccli.motion.samples.Samples`) as the run goes, and the
    result keeps none of them (:class:`sccli.motion.track.TrackRun`)."""
    from sccli.motion.track import track_stream

    settings, (tol, near) = scenario.track_settings, scenario.tolerances
    result = track_stream(scenario.mechanism, scenario.path, scenario.q0, settings, sink, tol,
                          near, progress)  # fmt: skip
    return Tracking(scenario, settings, result)


#: ``compare`` options and their defaults (the CLI option is ``--joint-speed-limit`` etc.).
COMPARE_OPTIONS = {
    "joint_speed_limit": 10.0,
    "path_tol": 1e-4,
    "damping": 0.1,
    "damping_region": 0.1,
    "ramp": 1.0,
}


def compare_limits(scenario: Scenario, prefix: str = "", **given):
    """Validated :class:`~sccli.motion.baselines.Limits` from the ``compare`` options given
    (None: the default of :data:`COMPARE_OPTIONS`); ``prefix="--"`` names CLI options."""
    from sccli.motion.baselines import Limits

    values = {k: (given.get(k) if given.get(k) is not None else v)
              for k, v in COMPARE_OPTIONS.items()}  # fmt: skip
    unknown = set(given) - set(COMPARE_OPTIONS)
    if unknown:
        raise TypeError(f"unknown compare option {sorted(unknown)[0]!r}")

    def name(key):
        return prefix + (key.replace("_", "-") if prefix else key)

    for key, value in values.items():
        if key == "ramp":
            if not 0 <= value < math.inf:
                raise SpecError(f"{name(key)}: expected a finite number >= 0, got {value:g}")
        elif not 0 < value < math.inf:
            raise SpecError(f"{name(key)}: expected a positive finite number, got {value:g}")
    duration = scenario.track_settings.duration
    if values["ramp"] >= duration:
        raise SpecError(
            f"{name('ramp')}: the start ramp ({values['ramp']:g} s) must be shorter than the run"
            f" ({duration:g} s)"
        )
    return Limits(values["joint_speed_limit"], values["path_tol"], values["damping"],
                  values["damping_region"], values["ramp"])  # fmt: skip


def compare(scenario, *, duration=None, gain=None, rate=None, integrator=None, sets=(),
            progress=None, **limits) -> Comparison:  # fmt: skip
    """SC against resolved-rate and damped-least-squares tracking (``scp compare``).

    Parameters
    ----------
    scenario : Scenario, str or os.PathLike
    duration, gain, rate, integrator : optional
        As for :func:`track`.
    sets : sequence of str
    progress : callable, optional
    **limits
        ``joint_speed_limit`` (10 rad/s), ``path_tol`` (1e-4), ``damping`` (0.1),
        ``damping_region`` (0.1), ``ramp`` (1 s): see ``scp compare --help``.

    Returns
    -------
    Comparison
    """
    sc_ = with_run(scenario, sets, duration=duration, gain=gain, rate=rate, integrator=integrator)
    return run_compare(sc_, compare_limits(sc_, **limits), progress)


def run_compare(scenario: Scenario, limits, progress=None) -> Comparison:
    """:func:`compare` with final run settings and validated limits."""
    from sccli.motion.compare import compare as low_compare

    tol, near = scenario.tolerances
    result = low_compare(scenario.mechanism, scenario.path, scenario.q0,
                         scenario.track_settings, limits, tol, near, progress)  # fmt: skip
    return Comparison(scenario, result)
