"""``--set key=value`` overrides, applied to a scenario document before validation.

Keys are dotted field paths (``path.angle``, ``start.theta``, ``mechanism.legs.0.rod``);
values are read as YAML (``[0.1, -0.2]`` is a list, ``120deg`` a string). Setting a
field inside ``mechanism`` when the scenario names a library mechanism first copies
that entry inline, so library mechanisms can be varied too.
"""

from __future__ import annotations

import copy
import re

from sccli.spec.fields import SpecError
from sccli.spec.yamlio import MAX_DEPTH, YamlLimitError, parse_yaml

_INDEX = re.compile(r"^-?[0-9]{1,9}$")


def parse_assignment(text: str) -> tuple[list[str], object]:
    """``"path.angle=120deg"`` -> ``(["path", "angle"], "120deg")``."""
    key, sep, raw = text.partition("=")
    keys = [k.strip() for k in key.split(".")]
    if not sep or not all(keys):
        raise SpecError(f"--set {quoted(text)}: expected key=value, e.g. path.angle=120deg")
    if len(keys) > MAX_DEPTH:
        raise SpecError(f"--set {quoted(text)}: a key of more than {MAX_DEPTH} parts")
    try:
        value = parse_yaml(raw, "value") if raw.strip() else None
    except YamlLimitError as e:
        raise SpecError(f"--set {quoted(text)}: {e}") from None
    except SpecError:  # not YAML: the text itself
        value = raw
    return keys, value


def quoted(text: str) -> str:
    """``text`` quoted for a message, cut to 80 characters."""
    shown = repr(text)
    return shown if len(shown) <= 80 else shown[:77] + "..."


def apply_overrides(document: dict, assignments: list[str], expand=None, parse=None) -> dict:
    """A copy of ``document`` with every assignment applied in order.

    ``expand(name) -> dict`` turns a library mechanism name into its entry; ``parse(text) ->
    (keys, value)`` reads an assignment (:func:`parse_assignment`; many variants of one
    document pass a :class:`Assignments` memo).
    """
    doc = copy_document(document)
    for text in assignments:
        keys, value = (parse or parse_assignment)(text)
        named = isinstance(doc.get("mechanism"), str)
        if keys[0] == "mechanism" and len(keys) > 1 and named and expand is not None:
            doc["mechanism"] = copy.deepcopy(expand(doc["mechanism"]))
        _assign(doc, keys, value, text)
    return doc


class Assignments:
    """:func:`parse_assignment` with each text read once (a sweep repeats each value over
    the other variations); every call returns its own copy of a list or mapping value."""

    def __init__(self):
        self._read: dict[str, tuple[list[str], object]] = {}

    def __call__(self, text: str) -> tuple[list[str], object]:
        if text not in self._read:  # an invalid text raises, every time it is given
            self._read[text] = parse_assignment(text)
        keys, value = self._read[text]
        return list(keys), copy_document(value)


def copy_document(node):
    """A copy of parsed YAML data that an assignment may change.

    Mappings and lists are copied and scalars (immutable) shared, several times faster than
    ``copy.deepcopy``; a document in which one mapping or list appears twice (a YAML alias)
    is deep-copied, which keeps the aliases shared as they were.
    """
    try:
        return _plain_copy(node, set())
    except _Shared:
        return copy.deepcopy(node)


class _Shared(Exception):
    """A mapping or list met twice while copying."""


def _plain_copy(node, seen: set):
    if isinstance(node, (dict, list)):
        if id(node) in seen:
            raise _Shared
        seen.add(id(node))
        if isinstance(node, dict):
            return {k: _plain_copy(v, seen) for k, v in node.items()}
        return [_plain_copy(v, seen) for v in node]
    if isinstance(node, (str, int, float, bool, type(None))):
        return node
    return copy.deepcopy(node)  # anything else YAML makes (dates, sets, bytes)


def _assign(doc, keys: list[str], value, text: str) -> None:
    node = doc
    for depth, key in enumerate(keys):
        last = depth == len(keys) - 1
        where = ".".join(keys[: depth + 1])
        if isinstance(node, list):
            if not _INDEX.match(key) or not -len(node) <= int(key) < len(node):
                raise SpecError(f"--set {quoted(text)}: {where}: no list element {key!r}")
            key = int(key)
        elif not isinstance(node, dict):
            raise SpecError(f"--set {quoted(text)}: {where}: cannot set a field inside a value")
        if last:
            node[key] = value
        else:
            if isinstance(node, dict) and not isinstance(node.get(key), (dict, list)):
                node[key] = {}
            node = node[key]
