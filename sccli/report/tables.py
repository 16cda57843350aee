"""Tables that fit: one description of a table gives a rich table, a stacked view or CSV.

A :class:`Sheet` holds raw values per cell and, per :class:`Column`, how to show them. At any
console width no number is split and no word is broken: number cells never wrap, headers wrap
only between words, and when the table is wider than the console even so, each row is shown
as its own small ``header  value`` block instead (:meth:`Sheet.render`). :meth:`Sheet.csv`
writes the raw values at full precision.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from rich import box
from rich.console import Console, Group
from rich.markup import escape
from rich.table import Table
from rich.text import Text


def display_name(scenario: str, mechanism: str) -> str:
    """``five_bar_paper`` or ``delta_line (delta_williams)``: the scenario, and its mechanism
    when that has a name of its own (not an inline one, not the scenario's name)."""
    return scenario if mechanism in (scenario, "inline") else f"{scenario} ({mechanism})"


def num(x, digits: int = 4) -> str:
    """A compact number: ``digits`` significant digits, ``0`` for zero, no ``-0``.

    A missing value (NaN, or None: a null of the JSON) shows as ``-``.

    >>> num(-0.100432), num(-2.220446e-16), num(0.0), num(1523.7672), num(float("nan"))
    ('-0.1004', '-2.22e-16', '0', '1524', '-')
    >>> num(None)
    '-'
    """
    if x is None:
        return "-"
    x = float(x)
    if np.isnan(x):
        return "-"
    return "0" if x == 0 else f"{x:.{digits}g}"


def vector_lines(values, digits: int = 4) -> str:
    """One compact number per line (a vector in one cell, never split)."""
    return "\n".join(num(v, digits) for v in np.atleast_1d(values))


@dataclass(frozen=True)
class Column:
    """One column: ``header``; ``show`` turns a raw cell into text (default :func:`num` for
    numbers, ``str`` otherwise); ``prose`` columns may wrap between words; ``csv`` names the
    CSV column(s) (default: the header)."""

    header: str
    show: Callable | None = None
    justify: str = "right"
    prose: bool = False
    csv: str | None = None
    #: Narrowest a prose column is made before the table is stacked.
    min_width: int = 20

    def text(self, value) -> str:
        if self.show is not None:
            return self.show(value)
        if isinstance(value, (float, np.floating)):
            return num(value)
        return str(value)


@dataclass
class Sheet:
    """A table: ``title``, ``columns``, ``rows`` of raw values, an optional ``caption`` and
    a rich style per row."""

    title: str
    columns: list[Column]
    rows: list[list] = field(default_factory=list)
    caption: str = ""
    styles: list = field(default_factory=list)
    #: Narrow spacing (two spaces between columns, no rule under the header): matrices.
    compact: bool = False

    def add(self, *cells, style: str | None = None) -> None:
        self.rows.append(list(cells))
        self.styles.append(style)

    # -- text -------------------------------------------------------------------
    def table(self) -> Table:
        """The rich table (columns sized to their content, numbers unbroken)."""
        t = Table(box=None if self.compact else box.SIMPLE_HEAD, pad_edge=False,
                  show_edge=False)  # fmt: skip
        cells = [[c.text(v) for c, v in zip(self.columns, row, strict=True)] for row in self.rows]
        for i, c in enumerate(self.columns):
            # numbers keep their width (the header wraps between words instead)
            longest = max((len(x) for row in cells for x in row[i].split("\n")), default=1)
            if c.prose:
                t.add_column(escape(c.header), justify=c.justify, overflow="fold", ratio=1,
                             min_width=c.min_width)  # fmt: skip
            else:
                t.add_column(escape(c.header), justify=c.justify, no_wrap=False,
                             width=max(longest, _word(c.header)))  # fmt: skip
        for row, style in zip(cells, self.styles, strict=True):
            t.add_row(*map(escape, row), style=style)
        return t

    def render(self, width: int):
        """Title, table and caption if the table fits in ``width`` columns, else one block per
        row. Title and caption wrap between words at the console's width."""
        table = self.table()
        if self.rows and self.min_width(table) > width:
            return self.stacked()
        title = [Text(self.title, style="italic")] if self.title else []
        caption = [Text(self.caption)] if self.caption else []
        return Group(*title, table, *caption)

    def min_width(self, table: Table) -> int:
        """The narrowest the table can be: fixed number columns, prose at its minimum."""
        gap = 2 if self.compact else 3
        widths = [c.width if c.width is not None else c.min_width for c in table.columns]
        return sum(widths) + gap * (len(widths) - 1)

    def stacked(self):
        """Each row as a ``header  value`` block (for consoles narrower than the table)."""
        label = max(len(c.header) for c in self.columns)
        parts = [Text(self.title, style="italic")] if self.title else []
        for row, style in zip(self.rows, self.styles, strict=True):
            grid = Table.grid(padding=(0, 2))
            grid.add_column(no_wrap=True, min_width=label)
            grid.add_column(overflow="fold")
            for c, v in zip(self.columns, row, strict=True):
                grid.add_row(c.header, Text(c.text(v).replace("\n", "  "), style=style or ""))
            parts += [grid, Text("")]
        if self.caption:
            parts.append(Text(self.caption))
        return Group(*parts)

    def csv(self) -> str:
        """CSV text: a header row, then the raw values (floats at full precision; a vector as
        one column per element, named ``csv`` + ``_1``...)."""
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        sizes = [_size(row[i] for row in self.rows) for i in range(len(self.columns))]
        head = []
        for c, n in zip(self.columns, sizes, strict=True):
            name = c.csv or c.header
            head += [name] if n is None else [f"{name}_{k + 1}" for k in range(n)]
        w.writerow(head)
        for row in self.rows:
            out = []
            for v, n in zip(row, sizes, strict=True):
                out += [_csv(v)] if n is None else [_csv(x) for x in np.atleast_1d(v)]
            w.writerow(out)
        return buf.getvalue()


def _word(text: str) -> int:
    return max((len(w) for w in text.split()), default=0)


def _size(values) -> int | None:
    """The common length of vector cells (arrays; None for scalar columns)."""
    lengths = {len(v) for v in values if isinstance(v, np.ndarray)}
    return max(lengths) if lengths else None


def _csv(v) -> str:
    if isinstance(v, (bool, np.bool_)):
        return str(bool(v)).lower()
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, (np.integer,)):
        return str(int(v))
    if isinstance(v, (list, tuple)):
        return " ".join(map(str, v))
    return "" if v is None else str(v)


def print_fitted(console: Console, sheet: Sheet) -> None:
    """Print ``sheet`` at the console's width."""
    console.print(sheet.render(console.width))
