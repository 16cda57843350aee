"""Hostile inputs for ``scp``: one generator for the test suite and the campaign runner.

A case mutates one built-in scenario (``sccli/scenarios/*.yaml``) or example
(``examples/*.yaml``) and picks a command to run on it. The mutation classes
(:data:`CLASSES`) are type confusion, non-finite and extreme numbers, wrong lengths, deep
nesting, alias bombs, degenerate geometry, hostile names, hostile output paths, hostile
SCENARIO arguments and hostile ``--set`` assignments.

Cases are drawn through a :class:`Draw` (``choice``, ``integer``), so that
``tests/test_hostile_inputs.py`` feeds them from hypothesis (shrinking, a fixed seed) and
``scripts/hostile_campaign.py`` from :class:`random.Random`. A case runs in its own folder
``sandbox/cwd`` beside an empty ``sandbox/outside``; :func:`judge` says what went wrong:
an exit code outside the allowed ones, a traceback, an exit 2 that names no file, field or
argument, a file written outside the output folder, a temporary file left behind.
"""

from __future__ import annotations

import copy
import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

import yaml

ROOT = Path(__file__).resolve().parent.parent
BUILTIN = sorted((ROOT / "sccli" / "scenarios").glob("*.yaml"))
#: Example scenarios (the ``sweep_*.yaml`` examples are sweep files, not scenarios).
EXAMPLES = sorted(p for p in (ROOT / "examples").glob("*.yaml") if not p.name.startswith("sweep_"))
#: Scenarios built on the planar five-bar (the only ones ``scp map`` draws, with 3-RRR).
MAPPABLE = {"five_bar_paper", "rrr3_spline"}
#: Short runs: the mutation is not about the run's length (unless it targets ``run``).
SHORT_RUN = {"duration": 0.2}
CLASSIFY_ARC = "3"


class Draw(Protocol):
    def choice(self, options: list): ...

    def integer(self, lo: int, hi: int) -> int: ...


@dataclass
class Case:
    """One command line and the files it needs.

    Attributes
    ----------
    kind : str
        The mutation class (a key of :data:`CLASSES`).
    args : list of str
        Arguments after ``scp``.
    files : dict
        Relative path (in ``cwd``) -> text, written before the run; a value None makes a
        folder.
    expect : frozenset of int
        Exit codes that are right for this case.
    outputs : list of str
        Paths (relative to ``cwd``) the command may write into or as.
    note : str
        What was mutated, for the tallies.
    """

    kind: str
    args: list[str]
    files: dict = field(default_factory=dict)
    expect: frozenset = frozenset({0, 2, 3})
    outputs: list[str] = field(default_factory=lambda: ["scp-out"])
    note: str = ""

    def describe(self) -> str:
        shown = " ".join(a if len(a) < 60 else a[:57] + "..." for a in self.args)
        return f"[{self.kind}] {self.note}: scp {shown}"


# -- hostile values --------------------------------------------------------------------

NON_FINITE = [math.nan, math.inf, -math.inf, ".nan", ".inf", "-.inf", "1e999", "nan"]
EXTREME = [1e308, -1e308, 1e300, -1e300, 1e-300, 5e-324, 0, -0.0, 10**30, -(10**40),
           99999999999, 1e12, -1e12, 1e-12, 10**400, -1]  # fmt: skip
TYPES = ["abc", "", [], {}, True, False, None, [1, "x"], {"a": 1}, "135deg", "1e308",
         "0x10", "2020-01-01", "\u00e9t\u00e9", "1_000", "~", [[1, 2], [3, 4]]]  # fmt: skip
NAMES = ["..", "../x", "../../outside/evil", "{outside}/abs", "", ".", "~", "a/b", "a\\b",
         "\0", "\ud800", "x" * 300, "[/]", "[bold]x", "-rf", "con", "a\nb", " ", "\x1b[2J",
         "../" * 20 + "etc", "scp-out", "*", "$HOME", "\u00fcber"]  # fmt: skip
ARGUMENTS = ["*.yaml", ".", "x" * 300, "x" * 300 + ".yaml", "missing.yaml", "binary.yaml",
             "empty.yaml", "null.yaml", "list.yaml", "bom.yaml", "-", "..", "folder.yaml",
             "../outside", "two_docs.yaml", "five_bar_paper/../x", "[abc]"]  # fmt: skip
OUTS = ["", "-", ".", "a_file", "deep/er/folder", "x" * 300, "[/]", "blocked", "-rf"]


def number_text(x) -> str:
    """YAML text of a number (Python's repr is YAML for finite floats and ints)."""
    if isinstance(x, float) and math.isnan(x):
        return ".nan"
    if isinstance(x, float) and math.isinf(x):
        return ".inf" if x > 0 else "-.inf"
    return repr(x)


# -- documents -------------------------------------------------------------------------


def load(path: Path) -> dict:
    return yaml.safe_load(path.read_text())


def inline_mechanism(doc: dict) -> dict:
    """The document with a library mechanism copied inline (so its fields can be mutated)."""
    from sccli.spec.library import library_entry

    doc = copy.deepcopy(doc)
    if isinstance(doc.get("mechanism"), str):
        doc["mechanism"] = copy.deepcopy(library_entry(doc["mechanism"]))
    return doc


def shorten(doc: dict) -> dict:
    """Short runs for every command: 0.2 s (ramps scaled to fit)."""
    run = doc.setdefault("run", {})
    run.update(SHORT_RUN)
    b = run.get("b")
    if isinstance(b, dict) and "ramp" in b:
        b["ramp"] = [0.05, 0.05]
    return doc


def field_paths(value, prefix=()) -> list[tuple]:
    """Every key path into a document (mappings and lists), parents before children."""
    out = [prefix] if prefix else []
    if isinstance(value, dict):
        for k, v in value.items():
            out += field_paths(v, prefix + (k,))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            out += field_paths(v, prefix + (i,))
    return out


def get(doc, path):
    for k in path:
        doc = doc[k]
    return doc


def put(doc, path, value):
    node = doc
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value


def dotted(path) -> str:
    return ".".join(str(k) for k in path)


#: Placeholder replaced by raw YAML text (structures too deep for yaml.safe_dump).
RAW = "@@RAW@@"


def dump(doc: dict, raw: str | None = None) -> str:
    text = yaml.safe_dump(doc, sort_keys=False, allow_unicode=False, width=10**6)
    return text.replace(f"'{RAW}'", raw).replace(RAW, raw) if raw is not None else text


def deep_text(draw: Draw) -> str:
    depth = draw.choice([60, 150, 1000, 3000])
    if draw.choice([True, False]):
        return "[" * depth + "1" + "]" * depth
    return "{a: " * depth + "1" + "}" * depth


def bomb_text(draw: Draw) -> str:
    """A "billion laughs" flow sequence: level k repeats level k-1 ``width`` times."""
    width, levels = draw.choice([(9, 9), (10, 8), (4, 16), (2, 40)])
    parts = [f"&a0 [{', '.join(['lol'] * width)}]"]
    for k in range(1, levels):
        parts.append(f"&a{k} [{', '.join([f'*a{k - 1}'] * width)}]")
    return "[" + ", ".join(parts) + "]"


# -- mutations -------------------------------------------------------------------------
# Each returns (doc, raw, note, expect): raw is None or text for RAW; expect None = default.


def _target(draw: Draw, doc: dict, numeric: bool = False):
    paths = field_paths(doc)
    if numeric:
        paths = [p for p in paths if isinstance(get(doc, p), (int, float, list))] or paths
    return draw.choice(paths)


def m_types(draw, doc):
    path = _target(draw, doc)
    value = draw.choice(TYPES)
    put(doc, path, copy.deepcopy(value))
    return doc, None, f"{dotted(path)} = {value!r}", None


def m_non_finite(draw, doc):
    path = _target(draw, doc, numeric=True)
    value = draw.choice(NON_FINITE)
    if isinstance(get(doc, path), list) and get(doc, path) and draw.choice([True, False]):
        path = path + (draw.integer(0, len(get(doc, path)) - 1),)
    put(doc, path, value)
    return doc, None, f"{dotted(path)} = {value!r}", frozenset({2})


def m_extreme(draw, doc):
    path = _target(draw, doc, numeric=True)
    target = get(doc, path)
    if isinstance(target, list) and target:
        path = path + (draw.integer(0, len(target) - 1),)
    value = draw.choice(EXTREME)
    put(doc, path, value)
    return doc, None, f"{dotted(path)} = {number_text(value)[:30]}", None


def m_lengths(draw, doc):
    lists = [p for p in field_paths(doc) if isinstance(get(doc, p), list)]
    path = draw.choice(lists)
    items = get(doc, path)
    how = draw.choice(["empty", "one", "short", "long", "many", "scalar", "nested"])
    new = {
        "empty": [],
        "one": items[:1],
        "short": items[:-1],
        "long": items + items[-1:],
        "many": (items * 50)[:100],
        "scalar": items[0] if items else 1,
        "nested": [items],
    }[how]
    put(doc, path, copy.deepcopy(new))
    return doc, None, f"{dotted(path)} {how}", None


def m_nesting(draw, doc):
    path = _target(draw, doc)
    put(doc, path, RAW)
    raw = deep_text(draw)
    return doc, raw, f"{dotted(path)} nested {raw.count(raw[0])} deep", frozenset({2})


def m_alias(draw, doc):
    path = _target(draw, doc)
    put(doc, path, RAW)
    return doc, bomb_text(draw), f"{dotted(path)} = alias bomb", frozenset({2})


def m_geometry(draw, doc):
    doc = inline_mechanism(doc)
    mech = doc["mechanism"]
    legs = mech.get("legs")
    how = draw.choice(["one_attach", "one_base", "tiny", "small", "huge", "equal_legs",
                       "zero_direction", "start_at_base", "tiny_range", "same_waypoints",
                       "zero_axis", "far_start"])  # fmt: skip
    path = doc["path"]
    dim = len(path.get("start") or path.get("waypoints", [[0, 0]])[0])
    if how in ("one_attach", "one_base", "tiny", "small", "huge", "equal_legs") and legs:
        point = [0.0] * (3 if mech.get("platform") in ("point3", "spatial_pose") else 2)
        for i, leg in enumerate(legs):
            if how == "one_attach":
                leg["attach"] = list(point)
            elif how == "one_base":
                leg["base"] = [0.3] + point[1:]
            elif how == "equal_legs":
                legs[i] = copy.deepcopy(legs[0])
            else:
                size = {"tiny": 1e-9, "small": 1e-5, "huge": 1e5}[how]
                for key in ("arm", "rod"):
                    if key in leg:
                        leg[key] = size
                for key in ("base", "attach"):
                    if isinstance(leg.get(key), list):
                        leg[key] = [size * x for x in leg[key]]
    elif how == "zero_direction" and "direction" in path:
        path["direction"] = [0.0] * len(path["direction"])
    elif how == "start_at_base" and legs and isinstance(legs[0].get("base"), list):
        k = len(legs[0]["base"])
        if "start" in path:
            path["start"][:k] = legs[0]["base"]
    elif how == "tiny_range":
        path["s_range"] = [0.0, 1e-12]
    elif how == "same_waypoints" and "waypoints" in path:
        path["waypoints"] = [path["waypoints"][0]] * 3
    elif how == "zero_axis":
        path["axis"] = [0.0, 0.0, 0.0]
    elif how == "far_start" and "start" in path:
        path["start"][0] = 1e5
    return doc, None, f"{how} (dim {dim})", None


def m_names(draw, doc):
    name = draw.choice(NAMES)
    doc["name"] = name
    return doc, None, f"name = {name[:40]!r}", None


MUTATIONS = {
    "types": m_types,
    "non_finite": m_non_finite,
    "extreme": m_extreme,
    "lengths": m_lengths,
    "nesting": m_nesting,
    "alias": m_alias,
    "geometry": m_geometry,
    "names": m_names,
}
#: Every class: the document mutations, then output paths, arguments and --set texts.
CLASSES = list(MUTATIONS) + ["outputs", "arguments", "overrides"]


# -- commands --------------------------------------------------------------------------


def command(draw: Draw, scenario: str, stem: str) -> tuple[list[str], list[str], bool]:
    """``(args, outputs, check)``: a command on ``scenario`` with short settings."""
    options = ["show", "show", "classify", "classify", "track", "track", "compare"]
    if stem in MAPPABLE:
        options.append("map")
    cmd = draw.choice(options)
    if cmd == "show":
        return ["show", scenario] + draw.choice([[], ["-f", "json"]]), [], False
    if cmd == "classify":
        args = ["classify", scenario, "--max-arc", CLASSIFY_ARC]
        extra = draw.choice([[], ["-f", "json"], ["--out", "res"], ["--fail-on", "S1,B"]])
        return args + extra, ["res", "scp-out"], "--fail-on" in extra
    if cmd == "track":
        extra = draw.choice([[], ["-f", "json"], ["--out", "res"], ["--max-error", "1e-3"]])
        return ["track", scenario] + extra, ["res", "scp-out"], "--max-error" in extra
    if cmd == "compare":
        return ["compare", scenario, "--ramp", "0.05"], [], False
    return ["map", "five_bar_paper", "-r", "20", "--out", "map.png"], ["map.png"], False


def make_case(draw: Draw, kind: str | None = None) -> Case:
    """A case of class ``kind`` (default: drawn too)."""
    kind = kind or draw.choice(CLASSES)
    source = draw.choice(BUILTIN + EXAMPLES)
    stem = source.stem
    base = shorten(load(source))
    if kind == "arguments":
        return _argument_case(draw, stem)
    if kind == "outputs":
        return _output_case(draw, base, stem)
    if kind == "overrides":
        return _override_case(draw, base, stem)
    doc, raw, note, expect = MUTATIONS[kind](draw, copy.deepcopy(base))
    args, outputs, check = command(draw, "case.yaml", stem)
    if args[0] == "map":
        args = ["map", "case.yaml", "--scenario", "case.yaml", "-r", "20", "--out", "map.png"]
        if not isinstance(doc.get("mechanism"), dict):
            args = ["map", str(doc.get("mechanism")), "--scenario", "case.yaml"] + args[4:]
    text = dump(doc, raw)
    if "{outside}" in text:
        text = text.replace("{outside}", "OUTSIDE")
    allowed = expect if expect is not None else frozenset({0, 2, 3})
    if check and expect is None:
        allowed = allowed | {1}
    return Case(kind, args, {"case.yaml": text}, allowed, outputs, f"{stem}: {note}")


def _argument_case(draw: Draw, stem: str) -> Case:
    arg = draw.choice(ARGUMENTS)
    files = {
        "binary.yaml": "\udcff\udcfe\x00\x01garbage",  # written with surrogateescape
        "empty.yaml": "",
        "null.yaml": "null\n",
        "list.yaml": "- 1\n- 2\n",
        "bom.yaml": "\ufeffname: x\nmechanism: five_bar_paper\n",
        "two_docs.yaml": "name: a\n---\nname: b\n",
        "folder.yaml": None,
    }
    cmd = draw.choice(["show", "classify", "track", "scenarios", "map"])
    if cmd == "scenarios":
        args = ["scenarios", arg]
    elif cmd == "map":
        args = ["map", arg, "-r", "20", "--out", "map.png"]
    else:
        args = [cmd, arg]
    return Case("arguments", args, files, frozenset({0, 2}), ["scp-out", "map.png"], arg[:40])


def _output_case(draw: Draw, doc: dict, stem: str) -> Case:
    out = draw.choice(OUTS)
    files = {"case.yaml": dump(doc), "a_file": "keep me\n"}
    cmd = draw.choice(["track", "classify", "classify --plot", "map"])
    if out == "blocked":  # a folder where an output file goes
        files.update({"blocked/events.csv": None, "blocked/trajectory.csv": None})
    if cmd == "map":
        target = "blocked/events.csv" if out == "blocked" else out
        args = ["map", "five_bar_paper", "-r", "20", "--out", target]
    else:
        args = cmd.split() + ["case.yaml", "--out", out]
        if cmd.startswith("classify"):
            args += ["--max-arc", CLASSIFY_ARC]
    return Case("outputs", args, files, frozenset({0, 2, 3}), [out or "."], f"--out {out[:40]!r}")


def _override_case(draw: Draw, doc: dict, stem: str) -> Case:
    paths = field_paths(inline_mechanism(doc))
    path = dotted(draw.choice(paths))
    value = draw.choice(
        [
            deep_text(draw),
            bomb_text(draw),
            "1" + "0" * draw.choice([20, 400, 5000]),
            "[1, 2",
            "{a: 1, a: 2}",
            "&x [*x]",
            "!!python/object:os.system ['echo hi']",
            "x" * 5000,
            ".nan",
            "",
        ]
    )
    key = draw.choice(
        [path, path + ".99999999999999", "a" + ".a" * 300, "", "path..x", "run", "²", "-1"]
    )
    cmd = draw.choice(["show", "track", "classify"])
    args = [cmd, stem, "--set", f"{key}={value}"]
    if cmd != "show":
        args += ["--set", "run.duration=0.2"] + (["--max-arc", CLASSIFY_ARC] * (cmd == "classify"))
        if stem == "hexa_paper":
            args += ["--set", "run.b.ramp=[0.05,0.05]"]
    if stem not in {p.stem for p in BUILTIN}:
        args[1] = str(ROOT / "examples" / f"{stem}.yaml")
    return Case("overrides", args, {}, frozenset({0, 2, 3}), ["scp-out"], f"--set {key[:30]}=...")


# -- running and judging ---------------------------------------------------------------


def prepare(case: Case, sandbox: Path) -> Path:
    """Write the case's files under ``sandbox/cwd``; returns that folder."""
    cwd, outside = sandbox / "cwd", sandbox / "outside"
    cwd.mkdir(parents=True)
    outside.mkdir()
    for rel, text in case.files.items():
        target = cwd / rel
        if text is None:
            target.mkdir(parents=True, exist_ok=True)
            continue
        target.parent.mkdir(parents=True, exist_ok=True)
        text = text.replace("OUTSIDE", str(outside))
        target.write_bytes(text.encode("utf-8", "surrogateescape"))
    return cwd


def snapshot(sandbox: Path) -> set[str]:
    return {str(p.relative_to(sandbox)) for p in sandbox.rglob("*") if p.is_file()}


#: An exit-2 message names what is wrong: a file, a built-in scenario, an option or argument.
NAMED = re.compile(
    r"(\.ya?ml|\(built-in\)|--[a-z]|SCENARIO|MECHANISM|Invalid value|No such option"
    r"|Missing argument|Got unexpected|command line)"
)


@dataclass
class Outcome:
    code: int | None  # None: killed after the timeout
    stdout: str
    stderr: str
    seconds: float


def judge(case: Case, outcome: Outcome, before: set[str], after: set[str]) -> list[str]:
    """Problems of one run (empty when the case was answered well)."""
    problems = []
    text = outcome.stdout + outcome.stderr
    if outcome.code is None:
        return [f"hang (killed after {outcome.seconds:.0f} s)"]
    if "Traceback (most recent call last)" in text:
        return ["traceback: " + text.strip().splitlines()[-1][:160]]
    if outcome.code not in case.expect:
        problems.append(f"wrong exit code {outcome.code} (expected {sorted(case.expect)})")
    if outcome.code == 2 and not NAMED.search(outcome.stderr):
        problems.append("exit 2 names no file, field or argument: " + outcome.stderr[:160])
    allowed = [os.path.normpath(os.path.join("cwd", o)) for o in case.outputs]
    for rel in sorted(after - before):
        inside = any(rel == a or rel.startswith(a.rstrip("/") + os.sep) for a in allowed)
        if not inside or os.path.basename(rel).endswith(".tmp"):
            problems.append(f"escape: wrote {rel}")
    return problems
