"""Result types of the public API: one per command, each with the document the CLI prints.

Every ``to_dict()`` here (plain JSON values: lists, floats, ``None`` for non-finite) is the
one place a command's JSON document is built: ``scp classify --format json`` prints
:meth:`Classification.to_dict`, ``scp track`` writes :meth:`Tracking.to_dict` as
``summary.json``, ``scp compare --format json`` prints :meth:`Comparison.to_dict`.
Attributes not defined here are those of the wrapped low-level result (``result``), so
``classification.curve`` or ``tracking.t`` work as well.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from sccli.report.files import plain

if TYPE_CHECKING:  # a command loads only the layers it runs (start-up time)
    from sccli.curve.classify import ClassifyResult
    from sccli.motion.compare import Comparison as LowComparison
    from sccli.motion.track import TrackResult
    from sccli.spec import Scenario
    from sccli.spec.run import RunSettings

TRACK_SCHEMA = "sccli.track/1"
COMPARE_SCHEMA = "sccli.compare/1"

# CLASSIFY_SCHEMA comes from the module's __getattr__ (ruff does not see it)
__all__ = ["CLASSIFY_SCHEMA", "COMPARE_SCHEMA", "TRACK_SCHEMA", "Classification", "Comparison",  # noqa: F822
           "Tracking"]  # fmt: skip


def __getattr__(name: str):
    """``CLASSIFY_SCHEMA``, from the classifier when it is asked for."""
    if name == "CLASSIFY_SCHEMA":
        from sccli.curve.classify import SCHEMA

        return SCHEMA
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


class _Wrapped:
    """Attribute access falls through to the low-level ``result``."""

    def __getattr__(self, name):
        if name.startswith("__") or name == "result":
            raise AttributeError(name)
        return getattr(self.result, name)


@dataclass(frozen=True, repr=False)
class Classification(_Wrapped):
    """The singularities along a scenario's path (``scp classify``).

    Attributes
    ----------
    scenario : Scenario
    result : sccli.curve.classify.ClassifyResult
        ``events`` (each with ``kind``, ``label``, ``relation``, ``near``, ``s``, ``arc``,
        ``theta``, ``chains``, ``measure``), ``status``, ``message``, ``success``, ``curve``.
    """

    scenario: Scenario
    result: ClassifyResult

    @property
    def events(self) -> list:
        return self.result.events

    def __repr__(self) -> str:
        labels = ", ".join(e.label for e in self.events) or "no singularity"
        return f"<Classification {self.scenario.name}: {labels}; {self.result.status}>"

    def to_dict(self) -> dict:
        """The ``sccli.classify/1`` document, exactly as ``scp classify --format json``."""
        from sccli.report.events import event_meaning

        sc_ = self.scenario
        data = self.result.to_dict(sc_.name, sc_.mechanism.name, sc_.path.describe())
        for entry, event in zip(data["events"], self.result.events, strict=True):
            entry["meaning"] = event_meaning(event)
        return plain(data)


@dataclass(frozen=True, repr=False)
class Tracking(_Wrapped):
    """An SC tracking run (``scp track``).

    Attributes
    ----------
    scenario : Scenario
        The scenario with the run's overrides applied.
    settings : RunSettings
    result : sccli.motion.track.TrackResult or TrackRun
        ``t`` (N,), ``q``/``qdot`` (N, n+1), ``eta`` (N, n), ``events`` (passages, each with
        ``t``, ``kind``, ``label``, ``s``, ``chains``...), ``status``, ``message``; a
        streamed run (:func:`sccli.api.stream_track`) has no samples, only ``stats``.
    """

    scenario: Scenario
    settings: RunSettings
    result: TrackResult

    @property
    def events(self) -> list:
        return self.result.events

    def __repr__(self) -> str:
        labels = ", ".join(e.label for e in self.events) or "no singular point"
        return f"<Tracking {self.scenario.name}: {self.result.status}; passed {labels}>"

    def to_dict(self) -> dict:
        """The ``sccli.track/1`` document (``summary.json`` of ``scp track``)."""
        result, sc_ = self.result, self.scenario
        stats = result.stats  # gathered as the run went (a streamed run keeps no samples)
        eta = {
            "initial": stats.initial_eta,
            "max": result.max_eta,
            "max_after_transient": result.max_eta_after_transient,
            "final": result.final_eta,
            "transient": result.transient,
        }
        if eta["max_after_transient"] is None:  # every null carries its reason
            eta["max_after_transient_reason"] = result.after_transient_reason
        summary = {
            "schema": TRACK_SCHEMA,
            "scenario": sc_.name,
            "mechanism": sc_.mechanism.name,
            "path": sc_.path.describe(),
            "start": sc_.start_note,
            "settings": self.settings.to_dict(),
            "status": result.status,
            "message": result.message,
            "samples": stats.samples,
            "t_end": stats.t_end,
            "events": [e.to_dict() for e in result.events],
            "eta": eta,
            "max_joint_speed": result.max_joint_speed,
            "max_sdot": stats.max_sdot,
            "closest_return_to_start": result.closest_return().to_dict(),
        }
        passages = result.extra.get("branch_passages", [])
        if passages:  # only runs with run.branch continue/switch that passed a Type B point
            from sccli.branches.passage import passage_summary

            summary["branch_passages"] = [passage_summary(result, p) for p in passages]
        if result.stall is not None:
            summary["stall"] = result.stall.to_dict()
        return plain(summary)


@dataclass(frozen=True, repr=False)
class Comparison(_Wrapped):
    """SC against resolved rate and damped least squares (``scp compare``).

    Attributes
    ----------
    scenario : Scenario
    result : sccli.motion.compare.Comparison
        ``runs`` (SC first), ``rows`` (one assessment per method), ``law``, ``limits``.
    """

    scenario: Scenario
    result: LowComparison

    def __repr__(self) -> str:
        passed = [r["method"] for r in self.result.rows if r["passed_first_singular_point"]]
        return f"<Comparison {self.scenario.name}: passed the first S1: {', '.join(passed)}>"

    def to_dict(self) -> dict:
        """The ``sccli.compare/1`` document, exactly as ``scp compare --format json``."""
        law, lim = self.result.law, self.result.limits
        data = {
            "schema": COMPARE_SCHEMA,
            "scenario": self.scenario.name,
            "first_singular_s": self.result.first_s,
            "time_law": {"speed": law.speed, "ramp": law.ramp, "direction": law.sign},
            "limits": {
                "joint_speed": lim.joint_speed,
                "path_tol": lim.path_tol,
                "damping": lim.damping,
                "damping_region": lim.damping_region,
            },
            "methods": self.result.rows,
        }
        if self.result.first_s is None:
            data["first_singular_s_reason"] = "the SC run passed no S1 point"
        return plain(data)
