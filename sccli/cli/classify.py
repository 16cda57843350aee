"""``scp classify``: every singularity along the path, located and classified."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from sccli.cli.common import (
    EXIT_CHECK,
    EXIT_COMPUTE,
    PlotFormatOption,
    PlotOption,
    ScenarioArg,
    SetOption,
    check_plot_format,
    default_output_dir,
    echo_raw,
    err,
    fail,
    out,
    out_path,
    output_dir,
    user_errors,
    writing,
)
from sccli.spec import SpecError, load_scenario
from sccli.spec.fields import Field

FORMATS = ("table", "json", "csv")
#: Tokens accepted by --fail-on: kinds, relations, and their near- variants.
FAIL_TOKENS = ("S1", "S2", "S3", "S4", "A", "B")
_CLI = "command line"
#: The files ``scp classify --out`` writes.
CLASSIFY_FILES = ("events.csv", "classify.json")


def classify(
    scenario: ScenarioArg,
    direction: Annotated[
        str,
        typer.Option(
            "--direction",
            help="+1: start towards increasing s; -1: decreasing; both. "
            "Default: the scenario's classify.direction, else the way `scp track` moves"
            " first (the sign of b nu_0 at the start).",
        ),
    ] = "",
    tol: Annotated[
        float, typer.Option("--tol", help="Singular below this scale-free measure [1e-6].")
    ] = None,
    near_tol: Annotated[
        float,
        typer.Option("--near-tol", help="Near-singular between --tol and this [0.1]."),
    ] = None,
    max_arc: Annotated[
        float,
        typer.Option(
            "--max-arc",
            help="Largest arc length traced per direction [100]; arc length counts the "
            "output link's travel along the path and each arm tip's travel on its arc.",
        ),
    ] = None,
    fmt: Annotated[
        str, typer.Option("--format", "-f", help="Output format: table, json or csv.")
    ] = "table",
    out_dir: Annotated[
        Path,
        typer.Option(
            "--out",
            metavar="DIR",
            parser=out_path,
            help="Also write DIR/events.csv and DIR/classify.json (and, with --plot, the figures).",
        ),
    ] = None,
    fail_on: Annotated[
        str,
        typer.Option(
            "--fail-on",
            metavar="KINDS",
            help="Exit 1 if an event of these kinds is found, e.g. S3,S4 or B. Kinds S1-S4, "
            "relations A/B; near-events count only when named, e.g. near-S2.",
        ),
    ] = "",
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="Print only the summary.")] = False,
    plot: PlotOption = False,
    plot_format: PlotFormatOption = "png",
    sets: SetOption = None,
) -> None:
    """List every singularity along the path-induced curve: kind, velocity relation, place."""
    from sccli.curve.classify import Settings
    from sccli.curve.classify import classify as run
    from sccli.report import events as report
    from sccli.report.files import to_json, write_set

    with user_errors():
        if fmt not in FORMATS:
            raise SpecError(f"--format: expected one of {', '.join(FORMATS)}, got {fmt!r}")
        wanted = _fail_tokens(fail_on)
        plot_format = check_plot_format(plot_format, plot)
        sc_ = load_scenario(scenario, sets or [])
        settings = Settings(**_settings(sc_, direction, tol, near_tol, max_arc))
        folder = Path(out_dir) if out_dir is not None else default_output_dir(sc_.name)
        if out_dir is not None or plot:
            output_dir(folder, files=CLASSIFY_FILES if out_dir is not None else ())
    result = run(sc_.mechanism, sc_.path, sc_.q0, settings)
    data = report.document(result, sc_.name, sc_.mechanism.name, sc_.path.describe())
    with writing(folder):
        if out_dir is not None:
            csv_name, json_name = CLASSIFY_FILES
            write_set({folder / csv_name: report.events_csv(result),
                       folder / json_name: to_json(data)})  # fmt: skip
        if plot:
            from sccli.report.figures_classify import plot_classify

            figures = plot_classify(sc_.mechanism, sc_.path, result, folder, plot_format)
            if fmt == "table" and not quiet:
                written = ", ".join(str(f.path) for f in figures.values())
                out.print(f"wrote {escape(written)}", soft_wrap=True)
    summary = report.summary_line(result)
    if quiet:
        out.print(summary, soft_wrap=True)
    elif fmt == "json":
        echo_raw(to_json(data))
    elif fmt == "csv":
        out.file.write(report.events_csv(result))
    else:
        title = escape(f"{sc_.name}: singularities along the path ({sc_.mechanism.name})")
        out.print(f"{sc_.path.describe()}; {result.start_note}", soft_wrap=True)
        out.print(report.render_table(result, title, out.width))
        out.print(summary, soft_wrap=True)
    if not result.success:
        fail(EXIT_COMPUTE, f"the trace could not be completed: {result.message}")
    hits = [e for e in result.events if _matches(e, wanted)]
    if hits:
        labels = ", ".join(sorted({e.label for e in hits}))
        err.print(f"--fail-on {fail_on}: found {len(hits)} event(s): {labels}", soft_wrap=True)
        raise typer.Exit(EXIT_CHECK)


def _fail_tokens(text: str) -> set[str]:
    """``"S3,S4,near-S2"`` -> ``{"S3", "S4", "near-S2"}``; unknown tokens are usage errors."""
    tokens = set()
    for raw in filter(None, (t.strip() for t in text.replace(" ", ",").split(","))):
        near = raw.lower().startswith("near-")
        base = raw[5:].upper() if near else raw.upper()
        if base not in FAIL_TOKENS:
            raise SpecError(
                f"--fail-on: unknown kind {raw!r}; expected S1, S2, S3, S4, A or B,"
                " optionally as near-S2 etc."
            )
        tokens.add(f"near-{base}" if near else base)
    return tokens


def _matches(event, wanted: set[str]) -> bool:
    prefix = "near-" if event.near else ""
    return f"{prefix}{event.kind}" in wanted or f"{prefix}{event.relation}" in wanted


def _settings(sc_, direction: str, tol, near_tol, max_arc) -> dict:
    """The scenario's ``classify:`` block, overridden by the command-line options."""
    from sccli.spec.classify import direction as read_direction

    values = dict(sc_.classify_options)
    if direction:
        values["direction"] = read_direction(Field(direction, "--direction", _CLI))
    for name, value in (("--tol", tol), ("--near-tol", near_tol), ("--max-arc", max_arc)):
        if value is not None:
            values[name[2:].replace("-", "_")] = Field(value, name, _CLI).positive()
    if values["near_tol"] < values["tol"]:
        raise SpecError(
            f"{_CLI}: --near-tol: near_tol ({values['near_tol']:g}) must not be below"
            f" tol ({values['tol']:g})"
        )
    return values
