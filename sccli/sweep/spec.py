"""Sweep files: which scenario, which of its fields vary and how, what to run.

Format (YAML)::

    scenario: five_bar_paper            # a built-in name, or a scenario file (beside this one,
                                        # else relative to the current folder)
    vary:                               # any dotted scenario key, as with --set
      path.angle: {from: 0deg, to: 180deg, num: 361}   # a grid (numbers or angles)
      path.start.1: [-1.8, -1.5, -1.2]                 # a list of values (any YAML value)
      mechanism.legs.0.rod: {uniform: [1.0, 1.3]}      # random draws
    samples: 1000                       # how many random draws (needed with uniform:)
    seed: 1                             # of the random draws [0]
    run: classify                       # or track

Grids and lists form the Cartesian product (the last key varies fastest); the random
variables together form one more factor of ``samples`` draws, at the place of the first of
them. Values whose ends are both written in ``deg`` stay in degrees (the column is named
``KEY_deg``); other angles are in radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sccli.spec.fields import Field, SpecError
from sccli.spec.overrides import apply_overrides, parse_assignment
from sccli.spec.yamlio import read_yaml

TOP = ("name", "description", "scenario", "vary", "samples", "seed", "run")
#: What a sweep may run on each case, with the batch function's name.
RUNS = ("classify", "track")
#: Most cases one sweep may hold (a typo in ``num`` should not allocate for hours).
MAX_CASES = 10_000_000
_GRID = ("from", "to", "num")


@dataclass(frozen=True)
class Variable:
    """One varied scenario key.

    Attributes
    ----------
    key : str
        Dotted scenario field, as ``--set`` takes it.
    kind : str
        ``grid``, ``list`` or ``uniform``.
    unit : str
        ``deg`` when the values are degrees (set as ``<value>deg``), else ``""``.
    values : tuple
        Grid and list values (empty for ``uniform``).
    bounds : tuple of float
        ``(low, high)`` of a uniform variable.
    """

    key: str
    kind: str
    unit: str = ""
    values: tuple = ()
    bounds: tuple = ()

    @property
    def column(self) -> str:
        """The CSV column of this variable (``path.angle_deg`` for degrees)."""
        return f"{self.key}_{self.unit}" if self.unit else self.key

    @property
    def random(self) -> bool:
        return self.kind == "uniform"

    def describe(self) -> dict:
        out = {"key": self.key, "kind": self.kind, "column": self.column, "unit": self.unit}
        if self.random:
            out["uniform"] = list(self.bounds)
        elif self.kind == "grid":
            out.update({"from": self.values[0], "to": self.values[-1], "num": len(self.values)})
        else:
            out["values"] = list(self.values)
        return out


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep file.

    Attributes
    ----------
    name : str
    scenario : str
        The scenario's file path (resolved against the sweep file's folder) or built-in name.
    variables : tuple of Variable
    samples : int
        Random draws (0 when no variable is random).
    seed : int
    run : str
        ``classify`` or ``track``.
    sets : tuple of str
        ``--set`` assignments applied to every case before its own values.
    source : str
        The sweep file.
    document : dict
        The parsed sweep file (recorded in ``sweep.json``).
    """

    name: str
    description: str
    scenario: str
    variables: tuple
    samples: int
    seed: int
    run: str
    sets: tuple
    source: str
    document: dict

    @property
    def columns(self) -> list[str]:
        return [v.column for v in self.variables]

    @property
    def size(self) -> int:
        """Number of cases."""
        fixed = math.prod(len(v.values) for v in self.variables if not v.random)
        return fixed * (self.samples if any(v.random for v in self.variables) else 1)


def load_sweep(path: str | Path, sets=(), overrides=()) -> SweepSpec:
    """Read and validate a sweep file.

    Parameters
    ----------
    path : str or Path
    sets : sequence of str
        Scenario ``--set`` assignments applied to every case.
    overrides : sequence of str
        Assignments to the sweep file itself (``samples=50``, ``vary.path.angle.num=11``).

    Raises
    ------
    SpecError
        Naming the file and the field.
    """
    path = Path(path)
    if not path.is_file():
        raise SpecError(f"{path}: no such sweep file")
    document = read_yaml(path)
    if not isinstance(document, dict):
        raise SpecError(f"{path}: expected a mapping of sweep fields at the top level")
    document = _override(document, overrides)
    f = Field(document, "", str(path)).mapping(TOP)
    for text in sets:
        parse_assignment(text)  # a malformed --set is refused before any work
    variables = _variables(f["vary"])
    random = any(v.random for v in variables)
    samples = f.get("samples", 0).integer(minimum=0)
    if random and samples < 1:
        raise (f["samples"] if f.has("samples") else f).error(
            "random variables (uniform:) need 'samples: N', the number of draws"
        )
    if not random and f.has("samples"):
        raise f["samples"].error("'samples' counts random draws, but no variable is random")
    spec = SweepSpec(
        name=f.get("name", path.stem).string(),
        description=f.get("description", "").string(),
        scenario=_scenario(f["scenario"], path),
        variables=tuple(variables),
        samples=samples if random else 0,
        seed=f.get("seed", 0).integer(minimum=0),
        run=f.get("run", "classify").choice(RUNS),
        sets=tuple(sets),
        source=str(path),
        document=document,
    )
    if spec.size > MAX_CASES:
        raise f["vary"].error(f"{spec.size} cases; at most {MAX_CASES} per sweep")
    return spec


def _override(document: dict, overrides) -> dict:
    """``--sweep-set`` assignments; under ``vary`` the dotted varied keys are kept whole
    (``vary.path.angle.num=19`` sets ``num`` of ``path.angle``)."""
    doc = document
    try:
        for text in overrides:
            keys, _ = parse_assignment(text)
            varied = doc.get("vary") if isinstance(doc.get("vary"), dict) else {}
            rest = ".".join(keys[1:])
            key = max((k for k in varied if rest == k or rest.startswith(f"{k}.")), key=len,
                      default=None)  # fmt: skip
            if keys[0] != "vary" or len(keys) == 1:
                doc = apply_overrides(doc, [text])
                continue
            raw = text.partition("=")[2]
            doc = dict(doc, vary=dict(varied))
            if key is None or rest == key:  # a new varied key, or a whole entry replaced
                doc["vary"][rest] = parse_assignment(f"x={raw}")[1]
                continue
            entry = apply_overrides({"entry": varied[key]}, [f"entry.{rest[len(key) + 1 :]}={raw}"])
            doc["vary"][key] = entry["entry"]
        return doc
    except SpecError as e:
        raise SpecError(str(e).replace("--set", "--sweep-set", 1)) from None


def _scenario(f: Field, sweep_file: Path) -> str:
    """A scenario file relative to the sweep file, or a built-in name."""
    text = f.string()
    for candidate in (sweep_file.parent / text, Path(text)):
        if candidate.is_file():
            return str(candidate)
    if Path(text).suffix in (".yaml", ".yml"):
        raise f.error(f"no such scenario file {text!r} (beside {sweep_file} or here)")
    from sccli.spec import known_scenarios

    if text not in known_scenarios():
        raise f.error(
            f"unknown scenario {text!r}: not a file and not built in;"
            f" built-in scenarios: {', '.join(known_scenarios())}"
        )
    return text


def _variables(f: Field) -> list[Variable]:
    f.mapping()
    if not f.value:
        raise f.error("expected at least one varied key, e.g. path.angle: {from: 0, to: 1, num: 5}")
    out = []
    for key in f.value:
        where = f.get(key)
        if not isinstance(key, str) or not all(k.strip() for k in key.split(".")):
            raise where.error("expected a dotted scenario key, e.g. path.angle")
        out.append(_variable(key, where))
    return out


def _variable(key: str, f: Field) -> Variable:
    v = f.value
    if isinstance(v, list):
        if not v:
            raise f.error("expected a non-empty list of values")
        return Variable(key, "list", values=tuple(v))
    if isinstance(v, dict) and "uniform" in v:
        f.mapping(("uniform",))
        bounds = f["uniform"]
        if not isinstance(bounds.value, list) or len(bounds.value) != 2:
            raise bounds.error("expected [low, high]")
        unit, (lo, hi) = _numbers([bounds[0], bounds[1]])
        if not lo <= hi:
            raise bounds.error(f"low ({lo:g}) must not be above high ({hi:g})")
        return Variable(key, "uniform", unit, bounds=(lo, hi))
    if isinstance(v, dict):
        f.mapping(_GRID)
        unit, (lo, hi) = _numbers([f["from"], f["to"]])
        num = f["num"].integer(minimum=1)
        if num > MAX_CASES:
            raise f["num"].error(f"expected at most {MAX_CASES} values, got {num}")
        values = np.linspace(lo, hi, num) if num > 1 else np.array([lo])
        return Variable(key, "grid", unit, values=tuple(float(x) for x in values))
    raise f.error(
        "expected a grid {from: A, to: B, num: N}, a list of values, or {uniform: [A, B]}"
    )


def _numbers(fields: list[Field]) -> tuple[str, list[float]]:
    """Numbers, or angles: all in degrees if every one is written ``...deg``, else radians."""
    if all(isinstance(x.value, str) and x.value.strip().endswith("deg") for x in fields):
        values = []
        for x in fields:
            text = x.value.strip()[:-3]
            try:
                values.append(float(text))
            except ValueError:
                raise x.error(f"expected an angle like '135deg', got {x.value!r}") from None
            if not math.isfinite(values[-1]):
                raise x.error(f"expected a finite angle, got {x.value!r}")
        return "deg", values
    return "", [x.angle() if isinstance(x.value, str) else x.number() for x in fields]
