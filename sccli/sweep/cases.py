"""The cases of a sweep: the Cartesian product of its grids and lists, times its random draws.

Case ``i`` is computed from ``i`` alone (mixed-radix digits, the last factor fastest, as
:func:`itertools.product` orders them), so a sweep of millions of cases is never held in
memory and any subset of cases can be rebuilt on any machine. The random draws come from
``numpy.random.default_rng(seed)``: for each random variable in the file's order,
``samples`` uniform draws, so the same file and seed give the same cases.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import yaml

from sccli.sweep.spec import SweepSpec, Variable


@dataclass(frozen=True)
class Case:
    """One case of a sweep.

    Attributes
    ----------
    index : int
        0-based, in the sweep's order.
    values : tuple
        The value of each variable (numbers, or the YAML value of a list entry).
    sets : tuple of str
        The ``--set`` assignments that make the case from the scenario.
    """

    index: int
    values: tuple
    sets: tuple


class Cases:
    """The cases of a sweep, as a sequence (``len``, indexing, iteration)."""

    def __init__(self, spec: SweepSpec):
        self.spec = spec
        self.variables = spec.variables
        rng = np.random.default_rng(spec.seed)
        self.draws = {
            v.key: rng.uniform(v.bounds[0], v.bounds[1], spec.samples)
            for v in self.variables
            if v.random
        }
        first_random = next((v.key for v in self.variables if v.random), None)
        # factors in order: (size, variables of the factor)
        self.factors = []
        for v in self.variables:
            if not v.random:
                self.factors.append((len(v.values), (v,)))
            elif v.key == first_random:
                self.factors.append((spec.samples, tuple(w for w in self.variables if w.random)))

    def __len__(self) -> int:
        return self.spec.size

    def __getitem__(self, index: int) -> Case:
        if not 0 <= index < len(self):
            raise IndexError(index)
        digits = {}
        rest = index
        for size, group in reversed(self.factors):
            rest, digit = divmod(rest, size)
            for v in group:
                digits[v.key] = digit
        values = tuple(self._value(v, digits[v.key]) for v in self.variables)
        sets = tuple(assignment(v, x) for v, x in zip(self.variables, values, strict=True))
        return Case(index, values, sets)

    def __iter__(self):
        return (self[i] for i in range(len(self)))

    def _value(self, v: Variable, digit: int):
        if v.random:
            return float(self.draws[v.key][digit])
        return v.values[digit]


def assignment(v: Variable, value) -> str:
    """The ``--set`` text that gives ``v.key`` the value (it reads back exactly)."""
    if v.unit == "deg":
        return f"{v.key}={float(value)!r}deg"
    return f"{v.key}={yaml_text(value)}"


def yaml_text(value) -> str:
    """``value`` as one line of flow-style YAML that :func:`yaml.safe_load` reads back equal
    (floats included: PyYAML writes ``1e-05`` as ``1.0e-05``, which it reads as a float)."""
    if isinstance(value, (np.floating, np.integer)):
        value = value.item()
    text = yaml.safe_dump(value, default_flow_style=True, width=float("inf")).strip()
    return text.removesuffix("...").strip()
