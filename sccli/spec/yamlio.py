"""Reading YAML safely, with syntax errors reported as ``file:line: message``.

A scenario file may come from anyone, so before a document is built its event stream
(PyYAML's parser is iterative: no recursion) is checked against two budgets: nesting at
most :data:`MAX_DEPTH` levels (the loader itself recurses once per level) and at most
:data:`MAX_VALUES` values once aliases are expanded (a "billion laughs" document is a few
lines that expand to 10^9 values). Files over :data:`MAX_BYTES` are not read.
"""

from __future__ import annotations

import marshal
import os
import sys
from functools import cache
from pathlib import Path

from sccli.spec.fields import SpecError

#: Deepest nesting of lists and mappings accepted (a scenario needs about 6).
MAX_DEPTH = 100
#: Most values (scalars, lists, mappings) a document may hold with its aliases expanded.
MAX_VALUES = 100_000
#: Largest file read (a scenario is a few kilobytes).
MAX_BYTES = 10_000_000


class YamlLimitError(SpecError):
    """A document over the nesting or size budget (refused before it is built)."""


#: The tag of YAML's merge key ``<<``.
MERGE = "tag:yaml.org,2002:merge"


@cache
def _loader():
    """The safe loader (libyaml's parser when PyYAML was built with it, about 10x faster than
    the pure-Python one, which is the fallback; both raise the same marked errors), refusing
    a key given twice in one mapping (YAML keeps the last). A merge key (``<<: *anchor``)
    brings in the anchored mapping's keys, which the mapping's own keys override, as YAML
    specifies. PyYAML is imported here, when a document is parsed: a built-in scenario read
    from its cache (:func:`read_builtin`) needs none of it (8 ms of imports)."""
    import yaml

    class UniqueKeyLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
        def construct_mapping(self, node, deep=False):
            seen = set()
            for key_node, _ in node.value:
                if key_node.tag == MERGE:  # `<<: *defaults`: merged by the safe loader
                    continue
                key = self.construct_object(key_node, deep=deep)
                try:
                    repeated = key in seen
                    seen.add(key)
                except TypeError:  # an unhashable key (a list or mapping)
                    raise yaml.constructor.ConstructorError(
                        None, None, "a key must be a plain value, not a list or mapping",
                        key_node.start_mark,
                    ) from None  # fmt: skip
                if repeated:
                    raise yaml.constructor.ConstructorError(
                        None, None, f"duplicate key {key!r}", key_node.start_mark
                    )
            return super().construct_mapping(node, deep=deep)

    return UniqueKeyLoader


def _where(source: str, event) -> str:
    mark = event.start_mark
    return f"{source}:{mark.line + 1}:{mark.column + 1}" if mark else source


def check_budget(text: str, source: str) -> None:
    """Refuse (:class:`YamlLimitError`) a document nested deeper than :data:`MAX_DEPTH` or
    holding more than :data:`MAX_VALUES` values with its aliases expanded."""
    opened: list[list] = []  # per open list/mapping: [expanded size so far, anchor]
    import yaml

    anchors: dict[str, int] = {}
    total = 0
    for event in yaml.parse(text, Loader=_loader()):
        if isinstance(event, yaml.CollectionStartEvent):
            if len(opened) >= MAX_DEPTH:
                raise YamlLimitError(
                    f"{_where(source, event)}: lists or mappings nested deeper than"
                    f" {MAX_DEPTH} levels"
                )
            opened.append([1, event.anchor])
            continue
        if isinstance(event, yaml.CollectionEndEvent):
            size, anchor = opened.pop()
        elif isinstance(event, yaml.ScalarEvent):
            size, anchor = 1, event.anchor
        elif isinstance(event, yaml.AliasEvent):
            size, anchor = anchors.get(event.anchor, 1), None
        else:
            continue
        if anchor:
            anchors[anchor] = size
        if opened:
            opened[-1][0] += size
            grown = opened[-1][0]
        else:
            total += size
            grown = total
        if grown > MAX_VALUES:
            raise YamlLimitError(
                f"{_where(source, event)}: the document expands to more than {MAX_VALUES}"
                " values (aliases repeating aliases?)"
            )


def parse_yaml(text: str, source: str):
    """Parse YAML text with the safe loader; errors become SpecError with file:line."""
    import yaml

    try:
        check_budget(text, source)
        return yaml.load(text, Loader=_loader())  # noqa: S506 (a SafeLoader subclass)
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        where = f"{source}:{mark.line + 1}:{mark.column + 1}" if mark else source
        if "maximum nesting depth" in str(e.problem):  # libyaml's own limit (1000 levels)
            raise YamlLimitError(
                f"{where}: lists or mappings nested deeper than {MAX_DEPTH} levels"
            ) from None
        raise SpecError(f"{where}: YAML syntax error: {e.problem or e.context}") from None
    except yaml.YAMLError as e:
        raise SpecError(f"{source}: YAML error: {e}") from None
    except (ValueError, OverflowError) as e:  # e.g. an integer of more than 4300 digits
        if isinstance(e, SpecError):
            raise
        raise SpecError(f"{source}: YAML value error: {str(e)[:200]}") from None
    except RecursionError:
        raise YamlLimitError(f"{source}: YAML nested too deeply") from None


def read_text(path: Path) -> str:
    """The UTF-8 text of a file, or a SpecError naming it."""
    path = Path(path)
    try:
        if path.stat().st_size > MAX_BYTES:
            raise SpecError(f"{path}: larger than {MAX_BYTES // 1_000_000} MB; not a scenario")
        return path.read_text(encoding="utf-8")
    except OSError as e:
        raise SpecError(f"{path}: cannot read: {e.strerror or e}") from None
    except UnicodeDecodeError:
        raise SpecError(f"{path}: not a UTF-8 text file") from None


def read_yaml(path: Path):
    return parse_yaml(read_text(path), str(path))


def read_builtin(path: Path):
    """:func:`read_yaml` of one of the package's own files (the mechanism library, a built-in
    scenario), parsed once per version of the file: the data is kept with :mod:`marshal` in
    ``__pycache__`` beside it (as Python keeps a module's bytecode), under the file's name,
    size and modification time, and read back from there (no PyYAML: 12 ms of a one-shot
    run). A cache that cannot be written (a read-only install) or read back (another Python,
    a torn file) is not used; a document marshal cannot hold (a YAML timestamp) is not kept."""
    path = Path(path)
    cache_file = path.parent / "__pycache__" / f"{path.name}.{sys.implementation.cache_tag}.yc"
    try:
        key = _version(path)
        with open(cache_file, "rb") as handle:
            stored, data = marshal.load(handle)
        if stored == key:
            return data
    except (OSError, EOFError, ValueError, TypeError):
        pass
    data = read_yaml(path)
    _keep(cache_file, path, data)
    return data


def _version(path: Path) -> tuple:
    stat = path.stat()
    return path.name, stat.st_size, stat.st_mtime_ns


def _keep(cache_file: Path, path: Path, data) -> None:
    """Write ``(version, data)`` to ``cache_file`` atomically; a failure leaves no file."""
    tmp = cache_file.with_name(f".{cache_file.name}.{os.getpid()}.tmp")
    try:
        blob = marshal.dumps((_version(path), data))
        cache_file.parent.mkdir(exist_ok=True)
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)  # (less the umask)
    except (OSError, ValueError):
        return
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(blob)
        os.replace(tmp, cache_file)
    except OSError:
        tmp.unlink(missing_ok=True)
