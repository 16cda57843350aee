"""Safe parsing of constraint expressions: a whitelist over Python's ``ast``, then sympy.

A spec can come from anyone, so an expression string is never evaluated, never passed to
``eval``, ``sympy.sympify`` or ``sympy.parse_expr``. The steps are:

1. text checks: a string, printable ASCII only, at most :data:`MAX_LENGTH` characters,
   brackets nested at most :data:`MAX_DEPTH` deep;
2. ``ast.parse(text, mode="eval")`` - parsing only, nothing runs;
3. a whitelist walk over the *whole* tree that turns it into a small expression tree of our
   own (:class:`Expr`): numbers, declared names, ``pi``, ``+ - * / **``, unary ``+ -`` and
   calls of :data:`FUNCTIONS` with plain positional arguments. Anything else is refused
   with an :class:`ExpressionError` naming the offending token and its column. Constant
   sub-expressions (numbers, parameters, ``pi``) are folded in floating point and must be
   finite; exponents must be constants with ``|value| <= MAX_EXPONENT``;
4. :func:`to_sympy` builds a sympy expression from that checked tree by hand.

Grammar, in words: ``expr := number | name | pi | expr (+|-|*|/|**) expr | (+|-) expr |
(expr) | f(expr, ...)`` with ``f`` in ``sin cos tan atan2 exp log sqrt abs``.
"""

from __future__ import annotations

import ast
import math
from dataclasses import dataclass

#: Longest expression accepted, in characters.
MAX_LENGTH = 2000
#: Deepest nesting accepted (brackets, and operators of different kinds inside each other).
MAX_DEPTH = 50
#: Largest ``|exponent|`` accepted in ``a ** b`` (``b`` must be a constant).
MAX_EXPONENT = 100

#: Callable functions and their number of arguments.
FUNCTIONS = {
    "sin": 1,
    "cos": 1,
    "tan": 1,
    "atan2": 2,
    "exp": 1,
    "log": 1,
    "sqrt": 1,
    "abs": 1,
}
#: Names with a fixed value.
CONSTANTS = {"pi": math.pi}
#: Names a spec may not declare.
RESERVED = frozenset(FUNCTIONS) | frozenset(CONSTANTS)

_MATH = {
    "sin": math.sin,
    "cos": math.cos,
    "tan": math.tan,
    "atan2": math.atan2,
    "exp": math.exp,
    "log": math.log,
    "sqrt": math.sqrt,
    "abs": abs,
}
_REFUSED = {
    ast.Attribute: "attribute access",
    ast.Subscript: "subscript",
    ast.Lambda: "lambda",
    ast.ListComp: "comprehension",
    ast.SetComp: "comprehension",
    ast.DictComp: "comprehension",
    ast.GeneratorExp: "comprehension",
    ast.NamedExpr: "assignment expression",
    ast.Starred: "starred argument",
    ast.Compare: "comparison",
    ast.BoolOp: "boolean operator",
    ast.IfExp: "conditional expression",
    ast.Tuple: "tuple",
    ast.List: "list",
    ast.Dict: "dict",
    ast.Set: "set",
    ast.JoinedStr: "f-string",
    ast.Await: "await",
    ast.Slice: "slice",
}
_OPERATORS = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}


class ExpressionError(ValueError):
    """An expression outside the whitelist, with the offending token and its position.

    Attributes
    ----------
    problem : str
    token : str
    column : int or None
        1-based position of the token in the expression text (line breaks count as one).
    """

    def __init__(self, problem: str, token: str = "", column=None):
        self.problem, self.token, self.column = problem, token, column
        where = "" if column is None else f" at column {column}"
        shown = token if len(token) <= 40 else token[:37] + "..."
        super().__init__(f"{problem}: {shown!r}{where}" if token else f"{problem}{where}")


@dataclass(frozen=True)
class Expr:
    """A checked expression tree (built only by :func:`parse`).

    ``kind`` is one of ``num`` (``value``), ``var`` (``name``), ``sum`` (``terms``: pairs
    ``(sign, Expr)``), ``prod`` (``terms``: pairs ``(+1 multiply | -1 divide, Expr)``),
    ``pow`` (``terms[0][1]`` raised to the constant ``value``) and ``call`` (``name`` of a
    function in :data:`FUNCTIONS`, ``terms``: ``(1, argument)`` pairs).
    """

    kind: str
    value: float = 0.0
    name: str = ""
    terms: tuple = ()

    def names(self) -> set[str]:
        """The declared variables the expression depends on."""
        if self.kind == "var":
            return {self.name}
        return set().union(*(t.names() for _, t in self.terms)) if self.terms else set()


def parse(text, variables, constants=None) -> Expr:
    """Check ``text`` against the whitelist and return its :class:`Expr` tree.

    Parameters
    ----------
    text : str
    variables : iterable of str
        Declared names that stay symbolic (output and actuator coordinates).
    constants : dict of str to float, optional
        Declared names with values (parameters); ``pi`` is always known.

    Raises
    ------
    ExpressionError
        For anything outside the whitelist, with the offending token and column.
    """
    if not isinstance(text, str):
        raise ExpressionError(f"expected an expression string, got {type(text).__name__}")
    _check_text(text)
    # Line breaks (YAML block scalars) are plain spaces; columns count in the whole text.
    text = text.replace("\r", " ").replace("\n", " ").replace("\t", " ")
    try:
        tree = ast.parse(f"({text})", mode="eval")  # brackets: leading spaces are fine
    except SyntaxError as e:
        raise _syntax_error(text, e) from None
    except (ValueError, RecursionError, MemoryError):
        raise ExpressionError("the expression could not be parsed") from None
    names = {**CONSTANTS, **(constants or {})}
    return _Checker(text, frozenset(variables), names).node(tree.body, 1)


def to_sympy(expr: Expr, symbols: dict):
    """Build the sympy expression of a checked tree; ``symbols`` maps names to sympy symbols."""
    import sympy

    functions = {
        "sin": sympy.sin,
        "cos": sympy.cos,
        "tan": sympy.tan,
        "atan2": sympy.atan2,
        "exp": sympy.exp,
        "log": sympy.log,
        "sqrt": sympy.sqrt,
        "abs": sympy.Abs,
    }

    def build(e: Expr):
        if e.kind == "num":
            return sympy.Float(e.value)
        if e.kind == "var":
            return symbols[e.name]
        terms = [(s, build(t)) for s, t in e.terms]
        if e.kind == "sum":
            return sympy.Add(*(p if s > 0 else -p for s, p in terms))
        if e.kind == "prod":
            return sympy.Mul(*(p if s > 0 else 1 / p for s, p in terms))
        if e.kind == "pow":
            exponent = sympy.Integer(int(e.value)) if e.value.is_integer() else e.value
            return sympy.Pow(terms[0][1], exponent)
        return functions[e.name](*(p for _, p in terms))

    return build(expr)


def evaluate(expr: Expr, values: dict) -> float | None:
    """The value of a checked tree in float64 at ``values`` (name -> float), or None when
    any intermediate value is not a finite real number (overflow, outside a domain)."""
    try:
        x = _evaluate(expr, values)
    except (ArithmeticError, ValueError, TypeError):
        return None
    return x if math.isfinite(x) else None


def _evaluate(e: Expr, values: dict) -> float:
    if e.kind == "num":
        return e.value
    if e.kind == "var":
        return float(values[e.name])
    args = [_evaluate(t, values) for _, t in e.terms]
    if e.kind == "sum":
        x = math.fsum(s * a for (s, _), a in zip(e.terms, args, strict=True))
    elif e.kind == "prod":
        x = 1.0
        for (s, _), a in zip(e.terms, args, strict=True):
            x = x * a if s > 0 else x / a
    elif e.kind == "pow":
        x = math.pow(args[0], e.value)
    else:
        x = float(_MATH[e.name](*args))
    if not math.isfinite(x):
        raise OverflowError
    return x


class _Checker:
    """One whitelist walk: every node is either turned into an :class:`Expr` or refused."""

    def __init__(self, text: str, variables: frozenset, constants: dict):
        self.text, self.variables, self.constants = f"({text})", variables, constants

    def refuse(self, problem: str, node) -> ExpressionError:
        token = ast.get_source_segment(self.text, node) or type(node).__name__
        col = getattr(node, "col_offset", None)  # 0-based in "(text)": 1-based in text
        return ExpressionError(problem, token, col)

    def node(self, node, depth: int) -> Expr:
        if depth > MAX_DEPTH:
            raise self.refuse(f"nested deeper than {MAX_DEPTH} levels", node)
        if isinstance(node, ast.Constant):
            return self.constant(node)
        if isinstance(node, ast.Name):
            return self.name(node)
        if isinstance(node, ast.UnaryOp):
            return self.unary(node, depth)
        if isinstance(node, ast.BinOp):
            return self.binary(node, depth)
        if isinstance(node, ast.Call):
            return self.call(node, depth)
        problem = _REFUSED.get(type(node), f"{type(node).__name__} expression")
        raise self.refuse(f"{problem} is not allowed", node)

    def constant(self, node: ast.Constant) -> Expr:
        v = node.value
        if isinstance(v, str):
            raise self.refuse("strings are not allowed", node)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.refuse("only real numbers are allowed as constants", node)
        try:
            x = float(v)
        except OverflowError:
            raise self.refuse("number too large", node) from None
        if not math.isfinite(x):
            raise self.refuse("number too large", node)
        return Expr("num", x)

    def name(self, node: ast.Name) -> Expr:
        name = node.id
        if name.startswith("_"):
            raise self.refuse("names starting with '_' are not allowed", node)
        if name in self.variables:
            return Expr("var", name=name)
        if name in self.constants:
            return Expr("num", float(self.constants[name]))
        if name in FUNCTIONS:
            raise self.refuse("a function must be called, e.g. sin(x)", node)
        declared = ", ".join(sorted(self.variables | set(self.constants)))
        raise self.refuse(f"undeclared name (declared: {declared})", node)

    def unary(self, node: ast.UnaryOp, depth: int) -> Expr:
        if not isinstance(node.op, (ast.UAdd, ast.USub)):
            raise self.refuse("operator not allowed (allowed: + - * / **)", node)
        operand = self.node(node.operand, depth + 1)
        if isinstance(node.op, ast.UAdd):
            return operand
        return self.fold(Expr("sum", terms=((-1, operand),)), node)

    def binary(self, node: ast.BinOp, depth: int) -> Expr:
        op = type(node.op)
        if op not in _OPERATORS:
            raise self.refuse("operator not allowed (allowed: + - * / **)", node)
        if op is ast.Pow:
            base = self.node(node.left, depth + 1)
            exponent = self.node(node.right, depth + 1)
            if exponent.kind != "num":
                raise self.refuse("the exponent must be a constant", node.right)
            if abs(exponent.value) > MAX_EXPONENT:
                raise self.refuse(f"exponent too large (|exponent| <= {MAX_EXPONENT})", node.right)
            return self.fold(Expr("pow", exponent.value, terms=((1, base),)), node)
        # A left-nested chain of + - (or of * /) is one level: flatten it without recursion.
        group = (ast.Add, ast.Sub) if op in (ast.Add, ast.Sub) else (ast.Mult, ast.Div)
        chain, left = [], node
        while isinstance(left, ast.BinOp) and isinstance(left.op, group):
            chain.append(left)
            left = left.left
        terms = [(1, self.node(left, depth + 1))]
        for link in reversed(chain):
            sign = 1 if isinstance(link.op, (ast.Add, ast.Mult)) else -1
            terms.append((sign, self.node(link.right, depth + 1)))
        kind = "sum" if group[0] is ast.Add else "prod"
        if kind == "prod" and any(s < 0 and t == Expr("num", 0.0) for s, t in terms):
            raise self.refuse("division by zero", node)
        return self.fold(Expr(kind, terms=tuple(terms)), node)

    def call(self, node: ast.Call, depth: int) -> Expr:
        func = node.func
        if not isinstance(func, ast.Name):
            self.node(func, depth + 1)  # refuses attribute access, lambdas, ...
            raise self.refuse("only the listed functions may be called", func)
        if func.id not in FUNCTIONS:
            allowed = ", ".join(FUNCTIONS)
            raise self.refuse(f"call of a function that is not allowed (allowed: {allowed})", func)
        if node.keywords:
            raise self.refuse("keyword arguments are not allowed", node.keywords[0])
        for arg in node.args:
            if isinstance(arg, ast.Starred):
                raise self.refuse("starred arguments are not allowed", arg)
        if len(node.args) != FUNCTIONS[func.id]:
            raise self.refuse(f"{func.id} takes {FUNCTIONS[func.id]} argument(s)", node)
        args = tuple((1, self.node(a, depth + 1)) for a in node.args)
        return self.fold(Expr("call", name=func.id, terms=args), node)

    def fold(self, e: Expr, node) -> Expr:
        """Evaluate a sub-expression of constants in floating point; it must be finite."""
        if any(t.kind != "num" for _, t in e.terms):
            return e
        values = [t.value for _, t in e.terms]
        try:
            if e.kind == "sum":
                x = math.fsum(s * t.value for s, t in e.terms)
            elif e.kind == "prod":
                x = 1.0
                for s, t in e.terms:
                    x = x * t.value if s > 0 else x / t.value
            elif e.kind == "pow":
                x = math.pow(values[0], e.value)
            else:
                x = float(_MATH[e.name](*values))
        except ZeroDivisionError:
            raise self.refuse("division by zero", node) from None
        except (ValueError, OverflowError):
            raise self.refuse("constant sub-expression is not a finite real number", node) from None
        if not math.isfinite(x):
            raise self.refuse("constant sub-expression is not a finite real number", node)
        return Expr("num", x)


def _check_text(text: str) -> None:
    if not text.strip():
        raise ExpressionError("empty expression")
    if len(text) > MAX_LENGTH:
        raise ExpressionError(
            f"expression too long ({len(text)} characters; at most {MAX_LENGTH})",
            text[MAX_LENGTH : MAX_LENGTH + 10],
            column=MAX_LENGTH + 1,
        )
    for i, ch in enumerate(text):
        if not (" " <= ch <= "~" or ch in "\t\n\r"):
            raise ExpressionError("character not allowed", ch, i + 1)
    opened = []  # positions of the brackets still open
    for i, ch in enumerate(text):
        if ch in "([{":
            opened.append(i)
            if len(opened) > MAX_DEPTH:
                problem = f"brackets nested deeper than {MAX_DEPTH} levels"
                raise ExpressionError(problem, ch, i + 1)
        elif ch in ")]}":
            if not opened:
                raise ExpressionError("unmatched closing bracket", ch, i + 1)
            opened.pop()
    if opened:
        raise ExpressionError("bracket never closed", text[opened[-1]], opened[-1] + 1)


def _syntax_error(text: str, e: SyntaxError) -> ExpressionError:
    """Position in the user's text (the parser saw it inside one pair of brackets)."""
    col = min(max((e.offset or 1) - 1, 1), len(text))
    token = text[col - 1 : col + 9].split(" ")[0] if e.lineno in (None, 1) else ""
    return ExpressionError(f"syntax error ({e.msg})", token, col)
