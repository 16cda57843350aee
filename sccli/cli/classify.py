"""``scp classify``: every singularity along the path, located and classified."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from sccli.check.gates import fail_tokens, matches
from sccli.cli.common import (
    EXIT_CHECK,
    EXIT_COMPUTE,
    PlotFormatOption,
    PlotOption,
    ScenarioArg,
    SetOption,
    check_plot_format,
    echo_raw,
    err,
    fail,
    out,
    output_dir,
    user_errors,
)
from sccli.spec import SpecError, load_scenario

FORMATS = ("table", "json", "csv")
_CLI = "command line"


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
    from sccli.api import classify_settings, run_classify
    from sccli.report import events as report
    from sccli.report.files import to_json, write_set

    with user_errors():
        if fmt not in FORMATS:
            raise SpecError(f"--format: expected one of {', '.join(FORMATS)}, got {fmt!r}")
        wanted = fail_tokens(fail_on)
        plot_format = check_plot_format(plot_format, plot)
        sc_ = load_scenario(scenario, sets or [])
        settings = classify_settings(sc_, _CLI, "--", direction=direction, tol=tol,
                                     near_tol=near_tol, max_arc=max_arc)  # fmt: skip
        folder = Path(out_dir) if out_dir is not None else Path("scp-out") / sc_.name
        if out_dir is not None or plot:
            output_dir(folder)
    found = run_classify(sc_, settings)
    result, data = found.result, found.to_dict()
    if out_dir is not None:
        write_set({folder / "events.csv": report.events_csv(result),
                   folder / "classify.json": to_json(data)})  # fmt: skip
    if plot:
        from sccli.report.figures_classify import plot_classify

        figures = plot_classify(sc_.mechanism, sc_.path, result, folder, plot_format)
        if fmt == "table" and not quiet:
            out.print(f"wrote {', '.join(str(f.path) for f in figures.values())}", soft_wrap=True)
    summary = report.summary_line(result)
    if quiet:
        out.print(summary, soft_wrap=True)
    elif fmt == "json":
        echo_raw(to_json(data))
    elif fmt == "csv":
        out.file.write(report.events_csv(result))
    else:
        title = f"{sc_.name}: singularities along the path ({sc_.mechanism.name})"
        out.print(f"{sc_.path.describe()}; {result.start_note}", soft_wrap=True)
        out.print(report.render_table(result, title, out.width))
        out.print(summary, soft_wrap=True)
    if not result.success:
        fail(EXIT_COMPUTE, f"the trace could not be completed: {result.message}")
    hits = [e for e in result.events if matches(e, wanted)]
    if hits:
        labels = ", ".join(sorted({e.label for e in hits}))
        err.print(f"--fail-on {fail_on}: found {len(hits)} event(s): {labels}", soft_wrap=True)
        raise typer.Exit(EXIT_CHECK)
