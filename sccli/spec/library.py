"""The built-in mechanism library (``mechanisms.yaml``) and mechanism builders.

A mechanism entry names a ``type`` (a builder in :data:`MECHANISM_TYPES`), a
``platform`` (a key of :data:`sccli.spec.builders.PLATFORMS`) and its legs. Builders validate every
value through :class:`~sccli.spec.fields.Field`, so errors name the field.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

from sccli.mechanisms import Mechanism
from sccli.spec.builders import build_planar_rotary_rod, build_prismatic, build_spatial_rotary_rod
from sccli.spec.fields import Field, SpecError
from sccli.spec.yamlio import read_builtin


@cache
def library_path() -> Path:
    """``mechanisms.yaml``: inside the installed package, else at the source checkout's root
    (looked up once: every scenario built names it)."""
    here = Path(__file__).resolve().parent.parent
    for candidate in (here / "mechanisms.yaml", here.parent / "mechanisms.yaml"):
        if candidate.is_file():
            return candidate
    raise SpecError("the built-in library mechanisms.yaml is missing from this installation")


@cache
def library() -> dict:
    """The raw library: ``{name: entry}``."""
    path = library_path()
    return Field(read_builtin(path), "", path.name).mapping().value


def known_mechanisms() -> list[str]:
    return sorted(library())


def library_entry(name: str, where: Field | None = None) -> dict:
    """The raw entry of a library mechanism, or a SpecError listing the known names."""
    entries = library()
    if name not in entries:
        message = f"unknown mechanism {name!r}; known: {', '.join(known_mechanisms())}"
        raise where.error(message) if where else SpecError(message)
    return entries[name]


def build_mechanism(f: Field, name: str = "inline") -> Mechanism:
    """Build a mechanism from a library name (string) or an inline mapping."""
    if isinstance(f.value, str):
        entry = library_entry(f.value, f)
        return build_mechanism(Field(entry, f.value, library_path().name), f.value)
    kind = f.mapping()["type"].choice(sorted(MECHANISM_TYPES))
    return MECHANISM_TYPES[kind](f, name)


def build_equations(f: Field, name: str) -> Mechanism:
    """:func:`sccli.spec.equations.build_equations`, imported when a mechanism needs it (the
    expression parser and the equation model are not loaded for the built-in leg models)."""
    from sccli.spec.equations import build_equations as build

    return build(f, name)


#: Mechanism builders by the ``type`` used in mechanism entries.
MECHANISM_TYPES = {
    "planar_rotary_rod": build_planar_rotary_rod,
    "spatial_rotary_rod": build_spatial_rotary_rod,
    "prismatic": build_prismatic,
    "equations": build_equations,
}
