"""``scp scenarios`` and ``scp mechanisms``: what is built in."""

import json
import re
from typing import Annotated

import typer

from sccli.cli.common import (
    check_format,
    echo_raw,
    format_option,
    out,
    quiet_option,
    user_errors,
    verbose_option,
)
from sccli.spec import SpecError, build_mechanism, known_mechanisms, known_scenarios
from sccli.spec.fields import Field
from sccli.spec.library import library_path
from sccli.spec.scenario import scenario_file

QuietNames = Annotated[bool, quiet_option("Print only the names, one per line.")]


def scenarios(
    name: Annotated[
        str, typer.Argument(help="Print this built-in scenario's YAML (to copy and edit).")
    ] = "",
    fmt: Annotated[str, format_option()] = "table",
    quiet: QuietNames = False,
) -> None:
    """List the built-in scenarios, or print one as YAML."""
    from sccli.report.tables import Column, Sheet
    from sccli.spec.yamlio import read_text, read_yaml

    with user_errors():
        check_format(fmt)
        if name:
            _yaml(read_text(scenario_file(name)))
            return
        columns = [
            Column("name", justify="left"),
            Column("description", justify="left", prose=True),
        ]
        sheet = Sheet("built-in scenarios", columns)
        for s in known_scenarios():
            doc = read_yaml(scenario_file(s)) or {}
            sheet.add(s, str(doc.get("description", "")))
        _listing(sheet, fmt, quiet)


def mechanisms(
    name: Annotated[
        str, typer.Argument(help="Print this library mechanism's entry as YAML, with its notes.")
    ] = "",
    fmt: Annotated[str, format_option()] = "table",
    quiet: QuietNames = False,
    verbose: Annotated[bool, verbose_option("Also list where each geometry comes from.")] = False,
) -> None:
    """List the mechanism library, or print one entry as YAML."""
    from sccli.report.tables import Column, Sheet

    with user_errors():
        check_format(fmt)
        if name:
            _yaml(library_text(name))
            return
        columns = [Column("name", justify="left"), Column("type", justify="left"), Column("n"),
                   Column("platform", justify="left"),
                   Column("description", justify="left", prose=True)]  # fmt: skip
        if verbose:
            columns.append(Column("source", justify="left", prose=True))
        sheet = Sheet(f"mechanism library ({library_path().name})", columns)
        for key in known_mechanisms():
            m = build_mechanism(Field(key, "mechanism", "library"))
            row = [key, m.kind, m.n, m.platform.name, m.description]
            sheet.add(*row, *([m.source] if verbose else []))
        _listing(sheet, fmt, quiet)


def library_text(name: str) -> str:
    """The entry ``name`` of ``mechanisms.yaml`` as written there, with the comment lines
    just above it (its notes and provenance)."""
    lines = library_path().read_text(encoding="utf-8").splitlines(keepends=True)
    key = re.compile(rf"^{re.escape(name)}\s*:")
    starts = [i for i, line in enumerate(lines) if key.match(line)]
    if name not in known_mechanisms() or not starts:
        raise SpecError(f"unknown mechanism {name!r}; known: {', '.join(known_mechanisms())}")
    first = last = starts[0]
    while first > 0 and lines[first - 1].startswith("#"):
        first -= 1
    last += 1
    while last < len(lines) and not re.match(r"^[A-Za-z_#]", lines[last]):
        last += 1
    return "".join(lines[first:last]).rstrip() + "\n"


def _yaml(text: str) -> None:
    """YAML text: highlighted on a terminal, else exactly (``> my.yaml`` is a usable copy)."""
    if out.is_terminal:
        from rich.syntax import Syntax

        out.print(Syntax(text, "yaml"))
    else:
        echo_raw(text)


def _listing(sheet, fmt: str, quiet: bool) -> None:
    if quiet:
        echo_raw("".join(f"{row[0]}\n" for row in sheet.rows))
    elif fmt == "json":
        keys = [c.header for c in sheet.columns]
        echo_raw(json.dumps([dict(zip(keys, row, strict=True)) for row in sheet.rows], indent=2)
                 + "\n")  # fmt: skip
    elif fmt == "csv":
        echo_raw(sheet.csv())
    else:
        out.print(sheet.render(out.width))
