"""Builder for mechanism entries of ``type: equations``: constraints written out.

Format (YAML)::

    mechanism:
      type: equations
      outputs: [x, y]                 # output coordinates = the pose, in path order
      actuators: [t1, t2]             # one per output (non-redundant)
      params: {a: 1.0, l: 1.0, m: 1.12}
      constraints:                    # phi_i(p, theta) = 0, one per chain
        - 0.5*((x - a - l*cos(t1))**2 + (y - l*sin(t1))**2 - m**2)
        - 0.5*((x + a - l*cos(t2))**2 + (y - l*sin(t2))**2 - m**2)
      scale: 1.0                      # optional: length per unit actuator coordinate

Expressions go through the whitelist of :mod:`sccli.spec.expressions`; sympy is imported
only here, when such an entry is built.
"""

from __future__ import annotations

import keyword
import re

import numpy as np

from sccli.mechanisms.equations import (
    DerivativeTooLarge,
    EquationMechanism,
    OutputCoordinates,
    compile_equations,
)
from sccli.spec.expressions import RESERVED, ExpressionError, evaluate, parse, to_sympy
from sccli.spec.fields import Field
from sccli.spec.registry import defaults, keys

_FIELDS = keys("mechanism.equations")
_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")
#: Largest expression (in nodes) given to ``sympy.simplify``; larger ones are only expanded.
MAX_SIMPLIFY_NODES = 500


def build_equations(f: Field, name: str) -> EquationMechanism:
    """Validate an ``equations`` entry, parse its constraints safely, compile them."""
    f.mapping(_FIELDS)
    seen: dict[str, str] = {}
    outputs = [_name(item, seen) for item in f["outputs"].items()]
    actuators = [_name(item, seen) for item in f["actuators"].items()]
    n = len(outputs)
    if len(actuators) != n:
        raise f["actuators"].error(
            f"{len(actuators)} actuators for {n} output coordinates; a non-redundant"
            " mechanism has one actuator per output coordinate"
        )
    params = {}
    for key in f.get("params", {}).mapping().value:
        item = f["params"].get(key)
        params[_name(Field(key, item.path, item.file), seen)] = item.number()
    items = f["constraints"].items()
    if len(items) != n:
        raise f["constraints"].error(f"expected {n} constraints (one per chain), got {len(items)}")
    trees = []
    for item in items:
        try:
            trees.append(parse(item.string(), outputs + actuators, params))
        except ExpressionError as e:
            raise item.error(str(e)) from None
    return EquationMechanism(
        name=name,
        description=f.get("description", "").string(),
        platform=OutputCoordinates(tuple(outputs)),
        actuators=tuple(actuators),
        constraints=tuple(item.value for item in items),
        compiled=_compile(trees, outputs, actuators, items),
        actuator_scale=f.get("scale", defaults("mechanism.equations")["scale"]).lengths(n),
        source=f.get("source", "").string(),
        params=params,
    )


#: Compiled constraint sets already checked, by (trees, outputs, actuators): loading one
#: scenario twice (``--b``, ``scp map --scenario``, a test suite) compiles it once.
_COMPILED: dict = {}
#: Most constraint sets kept.
MAX_COMPILED = 32


def _compile(trees, outputs, actuators, items):
    key = (tuple(trees), tuple(outputs), tuple(actuators))
    if key not in _COMPILED:
        if len(_COMPILED) >= MAX_COMPILED:
            _COMPILED.pop(next(iter(_COMPILED)))
        _COMPILED[key] = _compile_checked(trees, outputs, actuators, items)
    return _COMPILED[key]


def _compile_checked(trees, outputs, actuators, items):
    import sympy

    # Internal symbol names: the code lambdify generates never contains a user's string.
    p = [sympy.Symbol(f"p_{i}", real=True) for i in range(len(outputs))]
    t = [sympy.Symbol(f"theta_{i}", real=True) for i in range(len(actuators))]
    symbols = dict(zip(outputs + actuators, p + t, strict=True))
    exprs = []
    for item, tree in zip(items, trees, strict=True):
        e = to_sympy(tree, symbols)
        if e.has(sympy.zoo, sympy.nan, sympy.oo, -sympy.oo):
            raise item.error("the expression is undefined (a division by zero?)")
        exprs.append(e)
    try:
        compiled = compile_equations(p, t, exprs)  # first: bounds the size of what follows
    except DerivativeTooLarge as e:
        raise items[e.index].error(str(e)) from None
    points = _probe_points(p + t)
    names = outputs + actuators
    # Exact (40-digit) probes only where every intermediate value of the constraint fits in
    # float64: an argument beyond it (exp(exp(exp(exp(x))))) makes exact evaluation unbounded.
    usable = [[pt for pt in points if _finite(tree, names, pt)] for tree in trees]
    for i, (item, e) in enumerate(zip(items, exprs, strict=True)):
        probes = usable[i]
        for kind, coords in (("actuator", t), ("output", p)):
            if all(_identically_zero(sympy.diff(e, c), probes) for c in coords):
                raise item.error(
                    f"constraint {i + 1} does not depend on any {kind} coordinate (its"
                    f" derivative with respect to every {kind} coordinate simplifies to 0)"
                )
    for j in range(len(exprs)):
        for i in range(j):
            probes = [pt for pt in usable[j] if pt in usable[i]]
            factor = _constant_ratio(exprs[j], exprs[i], probes)
            if factor is not None:
                same = "is identical to" if factor == 1 else f"equals {factor:.6g} times"
                raise items[j].error(
                    f"constraint {j + 1} {same} constraint {i + 1} ({items[i].path}) after"
                    " simplification; the constraints must be independent (else J is"
                    " singular everywhere)"
                )
    return compiled


def _finite(tree, names, point) -> bool:
    """Every intermediate value of ``tree`` at the probe ``point`` is finite in float64."""
    return evaluate(tree, dict(zip(names, point.values(), strict=True))) is not None


def _probe_points(symbols, count=3):
    """A few fixed pseudo-random points (irrational-looking values in (0.3, 1.3))."""
    rng = np.random.default_rng(20240607)
    return [
        dict(zip(symbols, rng.uniform(0.3, 1.3, len(symbols)), strict=True)) for _ in range(count)
    ]


def _value(e, point):
    """``e`` at ``point`` in 40-digit arithmetic (a sympy Float: no overflow), or None where
    it is not a finite real number."""
    try:
        v = e.evalf(40, subs=point)
    except (TypeError, ValueError, ArithmeticError):
        return None
    if not v.is_Number:
        v = v.as_real_imag()
        if not (v[0].is_Number and v[1].is_Number) or abs(v[1]) > 1e-20 * max(1, abs(v[0])):
            return None
        v = v[0]
    return v if v.is_finite else None


def _identically_zero(d, probes) -> bool:
    """``d`` is 0 for all arguments: quick numeric probes, then ``sympy.simplify`` decides.

    Without a usable probe (the constraint leaves the float64 range at every one) only an
    exact structural zero counts: simplifying such expressions has no time bound."""
    if d == 0:
        return True
    if not probes:
        return False
    values = [_value(d, point) for point in probes]
    if any(v is not None and abs(v) > 1e-20 for v in values):
        return False
    return _simplify(d) == 0


def _constant_ratio(a, b, probes):
    """The constant ``k`` with ``a = k b`` identically (after simplification), else None.

    Quick refusal first: ``a = k b`` needs ``grad a = k grad b`` too, so ``(a, grad a)`` and
    ``(b, grad b)`` must be proportional at every probe point (to 1e-15 relative).
    """
    if not probes:  # see _identically_zero
        return None
    symbols = sorted(a.free_symbols | b.free_symbols, key=str)
    for point in probes:
        va = [_value(e, point) for e in [a] + [a.diff(s) for s in symbols]]
        vb = [_value(e, point) for e in [b] + [b.diff(s) for s in symbols]]
        if None in va or None in vb or not any(vb):
            continue
        r = max(range(len(vb)), key=lambda c: abs(vb[c]))
        k = va[r] / vb[r]
        if any(abs(x - k * y) > 1e-15 * (abs(x) + abs(k * y)) for x, y in zip(va, vb, strict=True)):
            return None  # not proportional at this probe
    k = _simplify(a / b)
    if k.free_symbols or not k.is_number:
        return None
    k = complex(k)
    if k.imag or not np.isfinite(k.real) or k.real == 0:
        return None
    return k.real


def _simplify(e):
    """``sympy.simplify`` for expressions of moderate size, plain expansion beyond that."""
    import sympy

    if sum(1 for _ in sympy.preorder_traversal(e)) > MAX_SIMPLIFY_NODES:
        return sympy.expand(e)
    return sympy.simplify(e)


def _name(item: Field, seen: dict) -> str:
    """A declared name: an identifier, not reserved, not declared twice."""
    name = item.value
    if not isinstance(name, str) or not _NAME.match(name):
        raise item.error(
            f"expected a name (a letter, then letters, digits or '_'), got {name!r}"[:120]
        )
    if keyword.iskeyword(name) or name in RESERVED:
        raise item.error(f"{name!r} is reserved (a function, constant or Python keyword)")
    if name in seen:
        raise item.error(f"{name!r} is already declared at {seen[name]}")
    seen[name] = item.path
    return name
