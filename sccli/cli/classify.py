"""``scp classify``: every singularity along the path, located and classified."""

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
    check_format,
    check_plot_format,
    default_folder,
    echo_raw,
    err,
    fail,
    format_option,
    out,
    out_path,
    output_dir,
    quiet_option,
    titled,
    user_errors,
    verbose_option,
    writing,
    wrote,
)
from sccli.spec import SpecError, load_scenario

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
    fmt: Annotated[str, format_option()] = "table",
    out_dir: Annotated[
        Path,
        typer.Option(
            "--out",
            "-o",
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
            help="Exit 1 if an event of these kinds is found, e.g. S3,S4 or B. Kinds S1-S4 and "
            "P (platform singularity), relations A/B; near-events count only when named, "
            "e.g. near-S2, near-P.",
        ),
    ] = "",
    quiet: Annotated[bool, quiet_option()] = False,
    verbose: Annotated[
        bool, verbose_option("Also print each event's test and its scale-free measures.")
    ] = False,
    branches: Annotated[
        bool,
        typer.Option(
            "--branches",
            help="Continue past every Type B point (S3/S4) along every branch and report the "
            "branch graph (JSON schema sccli.classify/2 with a branches section).",
        ),
    ] = False,
    max_points: Annotated[
        int,
        typer.Option(
            "--max-branch-points", help="With --branches: at most this many Type B points [8]."
        ),
    ] = 8,
    plot: PlotOption = False,
    plot_format: PlotFormatOption = "png",
    sets: SetOption = None,
) -> None:
    """Every singularity along the path: kind, relation and place.

    Traces the curve eta(q) = 0 that the path induces in (s, theta) space, from the start
    until it closes, leaves path.s_range, stalls at a Type B point or reaches --max-arc, and
    locates and classifies every event on it (S1-S4, near-events between --tol and
    --near-tol).
    """
    from sccli.api import classify_settings, run_classify
    from sccli.report import events as report
    from sccli.report.files import to_json, write_set

    with user_errors():
        check_format(fmt)
        wanted = fail_tokens(fail_on)
        plot_format = check_plot_format(plot_format, plot)
        sc_ = load_scenario(scenario, sets or [])
        settings = classify_settings(sc_, _CLI, "--", direction=direction, tol=tol,
                                     near_tol=near_tol, max_arc=max_arc)  # fmt: skip
        if max_points < 1:
            raise SpecError(f"--max-branch-points: expected a positive integer, got {max_points}")
        folder = Path(out_dir) if out_dir is not None else default_folder(sc_.name)
        if out_dir is not None or plot:
            output_dir(folder, files=CLASSIFY_FILES if out_dir is not None else ())
    found = run_classify(sc_, settings)
    result, data = found.result, found.to_dict()
    graph = None
    if branches:
        from sccli.branches.graph import branch_graph
        from sccli.report.branches import add_to_document

        graph = branch_graph(sc_.mechanism, sc_.path, result, settings, max_points)
        data = add_to_document(data, graph)
    written = []
    with writing(folder):
        if out_dir is not None:
            csv_name, json_name = CLASSIFY_FILES
            files = {folder / csv_name: report.events_csv(result),
                     folder / json_name: to_json(data)}  # fmt: skip
            write_set(files)
            written += list(files)
        if plot:
            from sccli.report.figures_classify import plot_classify

            figures = plot_classify(sc_.mechanism, sc_.path, result, folder, plot_format, graph)
            written += [f.path for f in figures.values()]
    summary = report.summary_line(result)
    if quiet:
        out.print(summary, soft_wrap=True)
    elif fmt == "json":
        echo_raw(to_json(data))
    elif fmt == "csv":
        out.file.write(report.events_csv(result))
    else:
        title = f"{titled(sc_)}: singularities along the path"
        out.print(f"{sc_.path.describe()}; {result.start_note}", markup=False)
        out.print(report.render_table(result, title, out.width))
        if verbose:
            for i, e in enumerate(result.events, start=1):
                values = ", ".join(f"{k} {v:.3g}" for k, v in e.measures.items())
                out.print(f"{i:>3}. {e.label} found by {e.test}; measures {values}", markup=False)
        out.print(summary, markup=False)
        if graph is not None:
            from sccli.report.branches import render_edges, render_points

            out.print(render_points(graph, out.width))
            out.print(render_edges(graph, out.width))
            out.print(f"Branch graph {graph.status}: {graph.message}", markup=False)
    if written and not quiet:
        wrote(written)
    if graph is not None and graph.status == "failed":
        fail(EXIT_COMPUTE, f"the branch graph could not be completed: {graph.message}")
    if not result.success:
        fail(EXIT_COMPUTE, f"the trace could not be completed: {result.message}")
    hits = [e for e in result.events if matches(e, wanted)]
    if hits:
        labels = ", ".join(sorted({e.label for e in hits}))
        err.print(f"--fail-on {fail_on}: found {len(hits)} event(s): {labels}", soft_wrap=True)
        raise typer.Exit(EXIT_CHECK)
