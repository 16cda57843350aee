"""``scp sweep``: classify or track every case of a family of scenarios, resumably, on Dask."""

import dataclasses
import time
from contextlib import ExitStack
from pathlib import Path
from typing import Annotated

import typer

from sccli.cli.common import (
    EXIT_CHECK,
    EXIT_COMPUTE,
    EXIT_USAGE,
    PlotFormatOption,
    SetOption,
    check_plot_format,
    echo_raw,
    err,
    fail,
    out,
    output_dir,
    user_errors,
)
from sccli.spec import SpecError

#: Cases listed by --fail-on and on the terminal.
SHOWN = 5
#: Classifications --locate typically adds (for the choice of kernels): a few changes of
#: about 30 evaluations each.
LOCATE_WORK = 200


def sweep(
    sweep_file: Annotated[
        str,
        typer.Argument(
            metavar="SWEEP", help="A sweep YAML file (scenario:, vary:, run:).", show_default=False
        ),
    ],
    out_dir: Annotated[
        Path,
        typer.Option(
            "--out",
            "-o",
            metavar="DIR",
            help="Output folder: sweep.csv, events.csv, sweep.json, atlas figure and the"
            " checkpoint [default: ./scp-out/<sweep name>].",
        ),
    ] = None,
    scheduler: Annotated[
        str,
        typer.Option(
            "--scheduler",
            metavar="ADDRESS",
            help="Run on the Dask cluster at this address, e.g. tcp://10.0.0.5:8786"
            " [default: $DASK_SCHEDULER_ADDRESS, else this machine].",
        ),
    ] = None,
    engine: Annotated[
        str,
        typer.Option(
            "--engine",
            help="Without --scheduler: auto (a local cluster unless the work is a few"
            " seconds), local (always a local Dask cluster) or sync (this process).",
        ),
    ] = "auto",
    workers: Annotated[
        int, typer.Option("--workers", help="Worker processes of the local cluster [cores].")
    ] = None,
    chunk: Annotated[
        int, typer.Option("--chunk", help="Cases per task [automatic, at most 64].")
    ] = None,
    fail_on: Annotated[
        str,
        typer.Option(
            "--fail-on",
            metavar="KINDS",
            help="Exit 1 if any case meets these kinds (as classify --fail-on: S1-S4,"
            " A, B, near-S2 ...), or 'failed' for any case that is not ok.",
        ),
    ] = "",
    locate: Annotated[
        bool,
        typer.Option(
            "--locate",
            help="One numeric parameter: locate each value where the results change"
            " (bisection / minimisation on the parameter).",
        ),
    ] = False,
    xtol: Annotated[float, typer.Option("--xtol", help="Parameter tolerance of --locate.")] = 1e-9,
    restart: Annotated[
        bool, typer.Option("--restart", help="Discard the checkpoint of an earlier run in DIR.")
    ] = False,
    dry_run: Annotated[
        bool, typer.Option("--dry-run", help="Check the sweep and list its cases; compute nothing.")
    ] = False,
    plot: Annotated[
        bool, typer.Option("--plot/--no-plot", help="Write the atlas figure into DIR.")
    ] = True,
    plot_format: PlotFormatOption = "png",
    fmt: Annotated[
        str, typer.Option("--format", "-f", help="Output format: table or json.")
    ] = "table",
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="Print only the summary.")] = False,
    sweep_sets: Annotated[
        list[str],
        typer.Option(
            "--sweep-set",
            metavar="KEY=VALUE",
            help="Override a field of the sweep file, e.g. --sweep-set"
            " vary.path.angle.num=19. Repeatable.",
        ),
    ] = None,
    sets: SetOption = None,
) -> None:
    """Classify or track every case of a family of scenarios: an atlas.

    Writes one row per case (sweep.csv), every event (events.csv), a summary (sweep.json) and
    an atlas figure; finished cases are checkpointed, so re-running the command continues."""
    from sccli.sweep import engine as engines
    from sccli.sweep.cases import Cases

    stack = ExitStack()  # holds the checkpoint (opened, locked) from the checks to the end
    with user_errors():
        if fmt not in ("table", "json"):
            raise SpecError(f"--format: expected table or json, got {fmt!r}")
        if engine not in engines.MODES:
            raise SpecError(f"--engine: expected one of {', '.join(engines.MODES)}, got {engine!r}")
        for name, value in (("--workers", workers), ("--chunk", chunk)):
            if value is not None and value < 1:
                raise SpecError(f"{name}: expected a positive integer, got {value}")
        if not xtol > 0:
            raise SpecError(f"--xtol: expected a positive number, got {xtol:g}")
        wanted, fail_failed = _fail_tokens(fail_on)
        plot_format = check_plot_format(plot_format, True)
        spec = _load(sweep_file, sets or [], sweep_sets or [])
        cases = Cases(spec)
        probe = _probe(spec, cases)
        if locate:
            _check_locatable(spec)
        if dry_run:
            return _dry_run(spec, cases, scheduler, engine, workers)
        folder = output_dir(out_dir or Path("scp-out") / spec.name)
        job = _job(spec, probe, len(cases) + (LOCATE_WORK if locate else 0))
        checkpoint = stack.enter_context(_checkpoint(spec, job, folder, restart))
        job = dataclasses.replace(job, kernels=checkpoint.kernels)  # a resume keeps its bits
    choice = engines.Choice(engine, scheduler, workers, chunk)
    with stack:
        started = time.perf_counter()
        resumed = len(checkpoint.rows)
        todo = [c for c in cases if c.index not in checkpoint.rows]
        report = _execute(job, todo, choice, checkpoint, len(cases), resumed, folder)
        wall = time.perf_counter() - started
        rows = checkpoint.ordered()
    located = time.perf_counter()
    changes = _locate(spec, job, rows, probe, xtol) if locate else []
    located = time.perf_counter() - located
    computed = len(rows) - resumed
    timing = {
        "wall_s": wall,
        "computed": computed,
        "resumed": resumed,
        "cases_per_s": computed / wall if computed and wall > 0 else None,
        "engine": report.engine,
        "workers": report.workers,
        "chunk": report.chunk,
        "kernels": job.kernels,
        "locate_s": located if locate else None,
        "locate_evaluations": sum(c.evaluations for c in changes),
    }
    if not computed:
        timing["cases_per_s_reason"] = "no case was computed by this run (all from the checkpoint)"
    if not locate:
        timing["locate_s_reason"] = "no --locate"
    hits = _hits(rows, wanted, fail_failed)
    fail_doc = {"kinds": fail_on, "cases": len(hits), "listed": [r["case"] for r, _ in hits[:20]]}
    from sccli.report.sweep import document

    data = document(spec, rows, timing, changes, fail_doc)
    paths = _write(spec, rows, data, changes, folder, plot, plot_format, probe)
    _show(spec, rows, data, changes, paths, "quiet" if quiet and fmt == "table" else fmt)
    if report.lost or len(rows) < len(cases):
        lost = len(cases) - len(rows)
        first = "; ".join(f"cases from {i} ({n}): {m}" for i, n, m in report.lost[:SHOWN])
        fail(EXIT_COMPUTE, f"{lost} of {len(cases)} cases could not be computed ({first});"
             " run the same command again to retry them")  # fmt: skip
    if hits:
        listed = "; ".join(_case_text(spec, r, why) for r, why in hits[:SHOWN])
        more = f" (and {len(hits) - SHOWN} more)" if len(hits) > SHOWN else ""
        err.print(f"--fail-on {fail_on}: {len(hits)} case(s) met it: {listed}{more}",
                  soft_wrap=True)  # fmt: skip
        raise typer.Exit(EXIT_CHECK)


def _load(sweep_file, sets, sweep_sets):
    from sccli.sweep.spec import load_sweep

    return load_sweep(sweep_file, sets, sweep_sets)


def _job(spec, probe, work: int):
    """The sweep's job; ``work`` counts the classifications (or runs) it will make."""
    from sccli.sweep.work import Job, ScenarioSource, kernel_mode

    kernels = kernel_mode(spec.run, probe, work)
    return Job(ScenarioSource.of(spec.scenario), spec.sets, spec.run, tuple(spec.columns), kernels)


def _probe(spec, cases):
    """Build the first, middle and last case here: a sweep whose every probe fails the same
    way, or fails on a field that does not exist, is bad input (exit 2) before any work."""
    from sccli.spec.variants import load_variants

    picks = sorted({0, len(cases) // 2, len(cases) - 1})
    built = load_variants(spec.scenario, [cases[i].sets for i in picks], spec.sets)
    errors = [b for b in built if isinstance(b, SpecError)]
    for e in errors:
        if "unknown field" in str(e) or "--set" in str(e):
            raise SpecError(f"{spec.source}: vary: {e}")
    if len(errors) == len(built) and len({str(e) for e in errors}) == 1:
        raise SpecError(f"{spec.source}: every case is invalid: {errors[0]}")
    return next((b for b in built if not isinstance(b, SpecError)), None)


def _check_locatable(spec) -> None:
    from sccli.report.figures_sweep import axis_values

    v = spec.variables
    if len(v) != 1 or v[0].random or axis_values(v[0].values) is None:
        raise SpecError(
            f"--locate: needs exactly one varied parameter with numeric grid or list values;"
            f" {spec.source} varies {', '.join(x.key for x in v)}"
        )


def _checkpoint(spec, job, folder, restart):
    from sccli import __version__
    from sccli.sweep.checkpoint import Checkpoint, fingerprint

    key = fingerprint(spec.document, list(spec.sets), spec.scenario, job.source.text,
                      spec.run, __version__)  # fmt: skip
    return Checkpoint(folder, key, spec.size, restart, job.kernels)


def _dry_run(spec, cases, scheduler, engine, workers):
    import os

    from sccli.sweep.engine import cores

    address = scheduler or os.environ.get("DASK_SCHEDULER_ADDRESS")
    where = address or f"{engine} on this machine ({workers or cores()} workers at most)"
    out.print(f"{spec.source}: {len(cases)} cases of {spec.scenario} ({spec.run}); engine {where}",
              soft_wrap=True)  # fmt: skip
    for v in spec.variables:
        out.print(f"  {v.column}: {v.describe()}", soft_wrap=True)
    for i in sorted({0, len(cases) - 1}):
        out.print(f"  case {i}: --set " + " --set ".join(cases[i].sets), soft_wrap=True)


def _execute(job, todo, choice, checkpoint, total, resumed, folder):
    from sccli.cli.sweep_progress import SweepProgress
    from sccli.sweep.engine import EngineError, execute

    progress = SweepProgress(total, resumed, err)

    def done(rows):
        checkpoint.add(rows)
        progress.rows(rows)

    try:
        return execute(job, todo, choice, done, progress.tick)
    except EngineError as e:
        code = EXIT_USAGE if "cannot reach" in str(e) else EXIT_COMPUTE
        fail(code, f"{e} ({len(checkpoint.rows)} of {total} cases done are kept in {folder})")
    except (KeyboardInterrupt, SystemExit):
        done_ = len(checkpoint.rows)
        err.print(
            f"interrupted: {done_} of {total} cases are done and kept in {checkpoint.path};"
            " run the same command again to go on",
            soft_wrap=True,
        )
        raise
    finally:
        progress.close()


def _locate(spec, job, rows, probe, xtol):
    from dataclasses import replace

    from sccli.report.figures_sweep import axis_unit, axis_values
    from sccli.sweep.cases import Case, assignment
    from sccli.sweep.changes import locate_changes
    from sccli.sweep.rows import MEASURES
    from sccli.sweep.work import run_chunk

    var = spec.variables[0]
    xs = axis_values([r[var.column] for r in rows])
    order = sorted(range(len(rows)), key=lambda i: xs[i])

    # list values like '120deg' are on a degree axis: set the bisected values the same way
    unit = var.unit or axis_unit(var.values)
    setter = replace(var, unit=unit)

    def evaluate(x):
        return run_chunk(job, [Case(-1, (x,), (assignment(setter, x),))])[0]

    tol, near = probe.tolerances if probe is not None else (None, None)
    measures = [f"min_{m}" for m in MEASURES] if spec.run == "classify" else []
    return locate_changes([xs[i] for i in order], [rows[i] for i in order], evaluate, xtol,
                          tol, near, measures)  # fmt: skip


def _write(spec, rows, data, changes, folder, plot, fmt, probe):
    from sccli.report import sweep as report
    from sccli.report.files import to_json, write_set
    from sccli.sweep.rows import columns

    names = spec.columns
    files = {folder / "sweep.csv": report.sweep_csv(rows, columns(names, spec.run)),
             folder / "events.csv": report.events_csv(rows, names, spec.run),
             folder / "sweep.json": to_json(data)}  # fmt: skip
    try:
        write_set(files)
        paths = list(files)
        if plot:
            from sccli.report.figures_sweep import plot_sweep

            tolerances = probe.tolerances if probe is not None else None
            kw = {"tolerances": tolerances} if tolerances else {}
            paths += plot_sweep(spec, rows, folder, fmt, changes, **kw)
    except OSError as e:
        fail(EXIT_COMPUTE, f"cannot write to {folder}: {e.strerror or e}")
    return paths


def _show(spec, rows, data, changes, paths, fmt):
    from sccli.report import sweep as report
    from sccli.report.files import to_json

    timing = data["timing"]
    if fmt == "json":
        echo_raw(to_json(data))
        return
    if fmt == "quiet":
        return out.print(report.summary_line(data), soft_wrap=True)
    out.print(report.summary_table(data))
    if changes:
        out.print(report.changes_table(changes, spec.columns[0]))
    bad = report.failures(rows)
    for r in bad[:SHOWN]:
        out.print(_case_text(spec, r, f"{r['status']} {r['result']}: {r['message']}"),
                  soft_wrap=True)  # fmt: skip
    if len(bad) > SHOWN:
        out.print(f"... and {len(bad) - SHOWN} more failed cases (sweep.json lists them)")
    rate = timing["cases_per_s"]
    out.print(f"{timing['computed']} cases computed in {timing['wall_s']:.2f} s"
              + (f" ({rate:.1f} cases/s)" if rate else "")
              + f" on {timing['engine']}, {timing['resumed']} from the checkpoint;"
              f" wrote {', '.join(map(str, paths))}", soft_wrap=True)  # fmt: skip


def _fail_tokens(text: str):
    from sccli.check.gates import fail_tokens as kinds

    parts = [t.strip() for t in text.replace(" ", ",").split(",") if t.strip()]
    failed = any(t.lower() == "failed" for t in parts)
    return kinds(",".join(t for t in parts if t.lower() != "failed")), failed


def _hits(rows, wanted: set, failed: bool) -> list:
    out = []
    for r in rows:
        if failed and r["status"] != "ok":
            out.append((r, f"{r['status']} {r['result']}"))
            continue
        met = [e["label"] for e in r.get("events", []) if _matches(e, wanted)]
        if met:
            out.append((r, " ".join(dict.fromkeys(met))))
    return out


def _matches(e: dict, wanted) -> bool:
    from types import SimpleNamespace

    from sccli.check.gates import matches

    return matches(SimpleNamespace(**e), wanted)


def _case_text(spec, row, why: str) -> str:
    values = ", ".join(f"{n}={row.get(n)}" for n in spec.columns)
    return f"case {row['case']} ({values}): {why}"
