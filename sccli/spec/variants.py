"""Many variants of one scenario: the YAML read and parsed once, ``--set`` overrides per variant.

This is what a sweep asks for: one scenario file and a list of variations (each a list of
``key=value`` assignments, as ``--set`` takes them). Each variant is built and validated on
its own; a variant that fails validation yields its :class:`~sccli.spec.fields.SpecError`
(its message names the field) in place of a scenario, so one bad variant does not stop the
others.
"""

from __future__ import annotations

from collections.abc import Sequence

from sccli.spec.fields import Field, SpecError
from sccli.spec.library import library_entry
from sccli.spec.overrides import Assignments, apply_overrides
from sccli.spec.scenario import Scenario, build_scenario, read_scenario


def load_variants(
    source: str, variations: Sequence[Sequence[str]], sets: Sequence[str] = ()
) -> list[Scenario | SpecError]:
    """One validated scenario (or the reason it is invalid) per variation.

    Parameters
    ----------
    source : str
        A scenario file or the name of a built-in scenario.
    variations : sequence of sequence of str
        Per variant, the ``--set`` assignments applied after ``sets``.
    sets : sequence of str
        Assignments common to every variant (applied first).

    Returns
    -------
    list of Scenario or SpecError
        In the order of ``variations``.

    Raises
    ------
    SpecError
        If the source itself cannot be read (no such file, not a mapping).
    """
    document, label, stem = read_scenario(source)
    out: list[Scenario | SpecError] = []
    built: dict = {}  # mechanisms and dynamics of equal blocks, built once
    parse = Assignments()  # each assignment's value read once
    for variation in variations:
        try:
            doc = apply_overrides(document, [*sets, *variation], library_entry, parse)
            out.append(build_scenario(Field(doc, "", label), default_name=stem, built=built))
        except SpecError as e:
            out.append(e)
    return out
