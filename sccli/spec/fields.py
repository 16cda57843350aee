"""Validated access to parsed YAML: every error names the file and the field path.

A :class:`Field` wraps one value of a parsed document together with where it came
from, so that ``Field(...)["path"]["angle"].angle()`` either returns a float in
radians or raises ``SpecError("scenario.yaml: path.angle: expected ...")``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any

import numpy as np

#: Largest accepted angle magnitude (rad): beyond it cos/sin lose their meaning in float64.
MAX_ANGLE = 1e6
#: Largest coordinate or length accepted (m): products of a dozen such numbers (the
#: cofactors of a 6-chain Jacobian) stay far inside the float64 range.
MAX_COORDINATE = 1e6
#: Smallest leg length accepted (m): the solvers' absolute tolerances (1e-9 and below)
#: must stay small against the mechanism.
MIN_LENGTH = 1e-6


class SpecError(ValueError):
    """Bad input in a mechanism or scenario description (the CLI exits with code 2)."""


_ANGLE = re.compile(
    r"^\s*(?P<sign>[-+])?\s*(?P<num>(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)?\s*(?P<pi>\*?\s*pi)?"
    r"\s*(/\s*(?P<den>\d+\.?\d*))?\s*(?P<unit>deg|rad)?\s*$"
)


def parse_angle(text: str) -> float:
    """Angle in radians from ``"135deg"``, ``"0.5rad"``, ``"3pi/4"``, ``"-pi/2"`` or ``"1.2"``.

    Raises ValueError for anything else (including ``"pi deg"``).
    """
    m = _ANGLE.match(text)
    if not m or not (m["num"] or m["pi"]) or (m["pi"] and m["unit"] == "deg"):
        raise ValueError(text)
    value = float(m["num"]) if m["num"] else 1.0
    if m["sign"] == "-":
        value = -value
    if m["pi"]:
        value *= math.pi
    if m["den"]:
        if float(m["den"]) == 0:
            raise ValueError(text)
        value /= float(m["den"])
    if m["unit"] == "deg":
        value = math.radians(value)
    return value


@dataclass(frozen=True)
class Field:
    """One value of a parsed document, with its file and dotted field path."""

    value: Any
    path: str = ""
    file: str = "<input>"

    def error(self, message: str) -> SpecError:
        where = f"{self.path}: " if self.path else ""
        return SpecError(f"{self.file}: {where}{message}")

    def _child(self, key) -> str:
        if isinstance(key, int):
            return f"{self.path}[{key}]"
        return f"{self.path}.{key}" if self.path else str(key)

    # containers -----------------------------------------------------------------
    def mapping(self, allowed: tuple[str, ...] | None = None) -> Field:
        """Require a mapping; with ``allowed``, refuse unknown keys (likely typos)."""
        if not isinstance(self.value, dict):
            raise self.error(f"expected a mapping, got {_show(self.value)}")
        if allowed is not None:
            unknown = [k for k in self.value if k not in allowed]
            if unknown:
                raise Field(None, self._child(unknown[0]), self.file).error(
                    f"unknown field; expected one of: {', '.join(allowed)}"
                )
        return self

    def has(self, key: str) -> bool:
        return isinstance(self.value, dict) and self.value.get(key) is not None

    def __getitem__(self, key) -> Field:
        if isinstance(key, int):
            return Field(self.value[key], self._child(key), self.file)
        self.mapping()
        if self.value.get(key) is None:
            raise Field(None, self._child(key), self.file).error("missing required field")
        return Field(self.value[key], self._child(key), self.file)

    def get(self, key: str, default: Any = None) -> Field:
        self.mapping()
        value = self.value.get(key)
        return Field(default if value is None else value, self._child(key), self.file)

    def items(self) -> list[Field]:
        """Elements of a list, each as a Field."""
        if not isinstance(self.value, list) or not self.value:
            raise self.error(f"expected a non-empty list, got {_show(self.value)}")
        return [self[i] for i in range(len(self.value))]

    # scalars ----------------------------------------------------------------------
    def number(self) -> float:
        v = self.value
        if isinstance(v, bool) or not isinstance(v, (int, float, str)):
            raise self.error(f"expected a number, got {_show(v)}")
        try:
            x = float(v)
        except ValueError:
            raise self.error(f"expected a number, got {_show(v)}") from None
        except OverflowError:  # an integer beyond the float range
            raise self.error(f"expected a finite number, got {_show(v)}") from None
        if not math.isfinite(x):
            raise self.error(f"expected a finite number, got {_show(v)}")
        return x

    def coordinate(self) -> float:
        """A coordinate of a point (m): a number of magnitude at most :data:`MAX_COORDINATE`."""
        x = self.number()
        if abs(x) > MAX_COORDINATE:
            raise self.error(
                f"expected a coordinate of magnitude at most {MAX_COORDINATE:g} m,"
                f" got {_show(self.value)}"
            )
        return x

    def length(self) -> float:
        """A leg length (m) between :data:`MIN_LENGTH` and :data:`MAX_COORDINATE`."""
        x = self.positive()
        if not MIN_LENGTH <= x <= MAX_COORDINATE:
            raise self.error(
                f"expected a length between {MIN_LENGTH:g} and {MAX_COORDINATE:g} m,"
                f" got {_show(self.value)}"
            )
        return x

    def positive(self) -> float:
        x = self.number()
        if x <= 0:
            raise self.error(f"expected a positive number, got {_show(self.value)}")
        return x

    def angle(self) -> float:
        """An angle in radians; strings may carry ``deg``/``rad`` or be fractions of pi."""
        if isinstance(self.value, str):
            try:
                value = parse_angle(self.value)
            except ValueError:
                raise self.error(
                    "expected a number or an angle like '135deg' or '3pi/4',"
                    f" got {_show(self.value)}"
                ) from None
        else:
            value = self.number()
        if not abs(value) <= MAX_ANGLE:
            raise self.error(
                f"expected a finite angle of at most {MAX_ANGLE:g} rad, got {_show(self.value)}"
            )
        return value

    def integer(self, minimum: int | None = None) -> int:
        v = self.value
        if isinstance(v, bool) or not isinstance(v, int):
            raise self.error(f"expected an integer, got {_show(v)}")
        if minimum is not None and v < minimum:
            raise self.error(f"expected an integer >= {minimum}, got {v}")
        return v

    def string(self) -> str:
        """A string of printable text (line breaks and tabs allowed): no control characters
        (a terminal would obey them), no lone surrogates (not encodable as UTF-8)."""
        if not isinstance(self.value, str):
            raise self.error(f"expected a string, got {_show(self.value)}")
        for i, ch in enumerate(self.value):
            if ch in "\t\n\r" or ch.isprintable():
                continue
            if "\ud800" <= ch <= "\udfff":
                problem = "a lone surrogate (not encodable as UTF-8)"
            else:
                problem = "a control character"
            raise self.error(f"expected printable text; character {i + 1} is {problem}: {ch!r}")
        return self.value

    def choice(self, options) -> str:
        v = self.value
        if not isinstance(v, str) or v not in options:
            raise self.error(f"expected one of {', '.join(map(str, options))}, got {_show(v)}")
        return v

    def sign(self) -> int:
        if self.value in (1, -1, "+", "-", "+1", "-1"):
            return -1 if str(self.value).startswith("-") else 1
        raise self.error(f"expected +1 or -1, got {_show(self.value)}")

    def boolean(self) -> bool:
        if not isinstance(self.value, bool):
            raise self.error(f"expected true or false, got {_show(self.value)}")
        return self.value

    # vectors ----------------------------------------------------------------------
    def vector(self, size: int | None = None, kind: str = "number") -> np.ndarray:
        """A list of numbers (or of angles, with ``kind="angle"``), optionally of a given size."""
        v = self.value
        if not isinstance(v, list):
            raise self.error(f"expected a list of {size or 'some'} numbers, got {_show(v)}")
        if size is not None and len(v) != size:
            raise self.error(f"expected {size} values, got {len(v)}")
        return np.array([getattr(self[i], kind)() for i in range(len(v))], dtype=float)

    def lengths(self, size: int | None = None) -> np.ndarray:
        """A length (see :meth:`length`) or a list of them."""
        if isinstance(self.value, list):
            return self.vector(size, kind="length")
        return np.full(size or 1, self.length())


def _show(value: Any) -> str:
    try:
        text = repr(value)
    except (ValueError, RecursionError):  # an integer of over 4300 digits, a deep list
        text = f"a {type(value).__name__} too large to show"
    return text if len(text) <= 60 else text[:57] + "..."
