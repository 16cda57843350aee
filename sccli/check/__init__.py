"""``scp check``: classify (and track where a gate asks) many scenarios in one process and
apply the gates of :mod:`sccli.check.gates` to each.

:func:`check_scenario` returns a :class:`ScenarioCheck` whose ``outcomes`` hold one
:class:`~sccli.check.gates.Outcome` per step and gate: ``classify`` (the trace completed),
``track`` when tracked (the run completed), then one per gate given.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

from sccli.check.gates import ERROR, FAIL, GATES, PASS, Evidence, Outcome
from sccli.spec import SpecError

SUFFIXES = (".yaml", ".yml")


@dataclass(frozen=True)
class ScenarioCheck:
    """The checks of one scenario: ``source`` as given, its ``name`` (once loaded), the
    ``outcomes`` in order and the ``seconds`` they took. ``status`` is the worst outcome's:
    ``error`` if the file is bad input (``input_error``) or a step could not complete."""

    source: str
    name: str
    outcomes: list = field(default_factory=list)
    seconds: float = 0.0
    input_error: bool = False

    @property
    def status(self) -> str:
        statuses = {o.status for o in self.outcomes}
        return next((s for s in (ERROR, FAIL) if s in statuses), PASS)

    def line(self, every: bool = False) -> str:
        """One line: status, source and the reasons (only the failing ones when it failed,
        unless ``every``)."""
        shown = self.outcomes if every else [o for o in self.outcomes if o.status == self.status]
        reasons = "; ".join(o.message for o in shown)
        return f"{self.status.upper():<5} {self.source}: {reasons}"


def scenario_files(sources) -> list[str]:
    """Files and built-in names as given, folders expanded to their ``*.yaml`` / ``*.yml``
    files (recursively, sorted); a folder without any is a SpecError."""
    out = []
    for source in sources:
        path = Path(source)
        if path.is_dir():
            found = sorted(p for p in path.rglob("*") if p.suffix in SUFFIXES and p.is_file())
            if not found:
                raise SpecError(f"{source}: no scenario files (*.yaml, *.yml) in this folder")
            out += [str(p) for p in found]
        else:
            out.append(str(source))
    return out


def parse_gates(given: dict) -> dict:
    """``{name: raw value}`` (None: not asked) -> ``{name: validated value}``."""
    return {k: GATES[k].parse(v) for k, v in given.items() if v is not None and v != ""}


def check_scenario(source: str, gates: dict, progress=None) -> ScenarioCheck:
    """Load, classify (and track if a gate needs it) one scenario and judge every gate."""
    from sccli import api

    start = time.perf_counter()
    try:
        scenario = api.load_scenario(source)
    except SpecError as e:
        outcome = Outcome("load", ERROR, str(e))
        return ScenarioCheck(source, Path(source).stem, [outcome], 0.0, input_error=True)
    found = api.run_classify(scenario, api.classify_settings(scenario))
    outcomes = [_classified(found)]
    tracking = None
    if any(GATES[k].needs == "track" for k in gates) and found.success:
        tracking = api.run_track(scenario, progress)
        ok = tracking.result.success
        message = f"tracked {tracking.result.t[-1]:g} s: {tracking.result.status}"
        if not ok:
            message += f": {tracking.result.message}"
        outcomes.append(Outcome("track", PASS if ok else ERROR, message))
    evidence = Evidence(found, tracking)
    for key, value in gates.items():
        gate = GATES[key]
        if not found.success or (gate.needs == "track" and not tracking.result.success):
            outcomes.append(
                Outcome(
                    gate.option[2:], ERROR, f"{gate.option} not judged: the run did not complete"
                )
            )
            continue
        outcomes.append(gate.judge(value, evidence))
    return ScenarioCheck(source, scenario.name, outcomes, time.perf_counter() - start)


def _classified(found) -> Outcome:
    from sccli.report.events import summary_counts

    if not found.success:
        return Outcome("classify", ERROR, f"the trace could not be completed: {found.message}")
    return Outcome("classify", PASS, f"{summary_counts(found.result)} (trace {found.status})")
