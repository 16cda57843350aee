"""The gates of ``scp check`` (and ``scp classify --fail-on``): what a CI job asserts.

A :class:`Gate` reads the evidence of one scenario (its classification and, when a gate needs
it, its tracking run) and returns an :class:`Outcome`. :data:`GATES` is the registry: a new
gate (``--max-torque`` from the dynamics work, for one) is one entry here, with ``needs``
naming the evidence it reads, plus one option of ``scp check`` passing its value in the
``gates`` mapping of :func:`sccli.check.check_scenario`; the runner, the one-line report and
the JUnit file then handle it with no further change.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from sccli.spec import SpecError

#: Tokens accepted by --fail-on: kinds, relations, and their near- variants.
FAIL_TOKENS = ("S1", "S2", "S3", "S4", "P", "A", "B")
#: Outcome statuses, best first.
PASS, FAIL, ERROR = "pass", "fail", "error"


@dataclass(frozen=True)
class Evidence:
    """What the gates of one scenario read: ``classification`` always, ``tracking`` (an
    :class:`sccli.api.Tracking`) when a gate needs ``"track"``."""

    classification: object
    tracking: object = None


@dataclass(frozen=True)
class Outcome:
    """One gate's verdict on one scenario: ``gate`` (e.g. ``fail-on S3,S4``), ``status``
    (:data:`PASS`, :data:`FAIL` or :data:`ERROR`: could not be decided) and why."""

    gate: str
    status: str
    message: str


@dataclass(frozen=True)
class Gate:
    """A check: ``option`` (its CLI flag), ``needs`` (``classify`` or ``track``), ``parse``
    (the flag's text or value -> a validated value, SpecError otherwise) and ``judge``
    (value, Evidence -> Outcome)."""

    option: str
    needs: str
    parse: Callable
    judge: Callable


def fail_tokens(text: str) -> frozenset[str]:
    """``"S3,S4,near-S2"`` -> ``{"S3", "S4", "near-S2"}``; unknown tokens are usage errors."""
    tokens = set()
    for raw in filter(None, (t.strip() for t in str(text).replace(" ", ",").split(","))):
        near = raw.lower().startswith("near-")
        base = raw[5:].upper() if near else raw.upper()
        if base not in FAIL_TOKENS:
            raise SpecError(
                f"--fail-on: unknown kind {raw!r}; expected S1, S2, S3, S4, P, A or B,"
                " optionally as near-S2 etc."
            )
        tokens.add(f"near-{base}" if near else base)
    return frozenset(tokens)


def matches(event, wanted) -> bool:
    """Whether ``event`` is of a kind or relation named in ``wanted`` (near-events only when
    named as such)."""
    prefix = "near-" if event.near else ""
    return f"{prefix}{event.kind}" in wanted or f"{prefix}{event.relation}" in wanted


def _show(tokens) -> str:
    return ",".join(sorted(tokens))


def _judge_fail_on(tokens, ev: Evidence) -> Outcome:
    name = f"fail-on {_show(tokens)}"
    hits = [e for e in ev.classification.events if matches(e, tokens)]
    if not hits:
        return Outcome(name, PASS, f"no {_show(tokens)} event")
    found = ", ".join(f"{e.label} at s = {e.s:.6g}" for e in hits)
    return Outcome(name, FAIL, f"--fail-on {_show(tokens)}: found {found}")


def _positive(option: str):
    def parse(value) -> float:
        if not value > 0:
            raise SpecError(f"{option}: expected a positive number, got {value:g}")
        return float(value)

    return parse


def _judge_max_error(limit: float, ev: Evidence) -> Outcome:
    run = ev.tracking.result
    error, after = run.max_eta_after_transient, run.transient
    if error is None:
        reason = f"--max-error cannot be checked: {run.after_transient_reason}"
        return Outcome(f"max-error {limit:g}", ERROR, reason + " (lower run.transient)")
    text = f"max |eta| after {after:g} s = {error:.3g}"
    if error > limit:
        return Outcome(f"max-error {limit:g}", FAIL, f"{text} > --max-error {limit:g}")
    return Outcome(f"max-error {limit:g}", PASS, f"{text} <= {limit:g}")


#: The gates by name (the ``gates`` keys of :func:`sccli.check.check_scenario`).
GATES = {
    "fail_on": Gate("--fail-on", "classify", fail_tokens, _judge_fail_on),
    "max_error": Gate("--max-error", "track", _positive("--max-error"), _judge_max_error),
}
