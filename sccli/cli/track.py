"""``scp track`` and ``scp compare``: simulate SC tracking, and compare with the usual methods."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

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
    fail,
    format_option,
    out,
    out_path,
    output_dir,
    quiet_option,
    user_errors,
    verbose_option,
    wrote,
)
from sccli.cli.progress import LazyProgress
from sccli.motion.integrate import INTEGRATORS
from sccli.report.files import to_json
from sccli.spec import SpecError

Duration = Annotated[float, typer.Option("--duration", help="Seconds (run.duration).")]
Gain = Annotated[
    str, typer.Option("--gain", help="Lambda: a number or one per chain, e.g. [10,20] (run.gain).")
]
Rate = Annotated[float, typer.Option("--rate", help="Control rate in Hz (run.rate).")]
Integrator = Annotated[
    str, typer.Option("--integrator", help=f"One of: {', '.join(INTEGRATORS)} (run.integrator).")
]
#: The files ``scp track`` writes into its folder.
TRACK_FILES = ("trajectory.csv", "summary.json")
Format = Annotated[str, format_option()]


def _load(scenario: str, sets: list[str], **run):
    """Scenario with the run options applied as ``--set run.<name>=...``."""
    from sccli.api import with_run

    return with_run(scenario, sets or [], **run)


def track(
    scenario: ScenarioArg,
    duration: Duration = None,
    b: Annotated[
        float, typer.Option("--b", help="Scale factor b of nu (run.b, or run.b.value).")
    ] = None,
    gain: Gain = None,
    rate: Rate = None,
    integrator: Integrator = None,
    out_dir: Annotated[
        Path,
        typer.Option(
            "--out",
            "-o",
            metavar="DIR",
            parser=out_path,
            help="Output folder [default: ./scp-out/<scenario name>, the name made one safe"
            " folder name].",
        ),
    ] = None,
    max_error: Annotated[
        float,
        typer.Option("--max-error", help="Exit 1 when max |eta| after the transient exceeds X."),
    ] = None,
    fmt: Format = "table",
    quiet: Annotated[bool, quiet_option()] = False,
    verbose: Annotated[
        bool, verbose_option("Also print the settings and each singular point's note.")
    ] = False,
    plot: PlotOption = False,
    plot_format: PlotFormatOption = "png",
    sets: SetOption = None,
) -> None:
    """Simulate SC tracking (paper eq. 19) and write the trajectory.

    Writes trajectory.csv and summary.json under --out (with --plot, also the figures);
    prints the run's figures and the singular points passed (-f csv: those as CSV)."""
    from sccli.api import run_track
    from sccli.report.figures_track import plot_track
    from sccli.report.trajectory import passages_sheet, track_line, track_tables, write_track

    with user_errors():
        check_format(fmt)
        plot_format = check_plot_format(plot_format, plot)
        if max_error is not None and not max_error > 0:
            raise SpecError(f"--max-error: expected a positive number, got {max_error:g}")
        sc_ = _load(
            scenario, sets, duration=duration, b=b, gain=gain, rate=rate, integrator=integrator
        )
        run = sc_.track_settings
        folder = output_dir(out_dir or default_folder(sc_.name), files=TRACK_FILES)
    with LazyProgress(f"tracking {sc_.name}", after="finding the singular points") as progress:
        tracking = run_track(sc_, progress)
        result, summary = tracking.result, tracking.to_dict()
        try:
            progress.stage(f"writing {folder / 'trajectory.csv'}")
            paths = write_track(folder, result, summary)
            if plot:
                progress.stage(f"drawing the figures into {folder}")
                paths += [f.path for f in plot_track(sc_.mechanism, sc_.path, result, folder,
                                                     plot_format).values()]  # fmt: skip
        except OSError as e:
            progress.close()
            fail(EXIT_COMPUTE, f"cannot write to {folder}: {e.strerror or e}")
    if fmt == "json":
        echo_raw(to_json(summary))
    elif fmt == "csv":
        echo_raw(passages_sheet(summary["events"], notes=True).csv())
    elif quiet:
        out.print(track_line(summary), markup=False)
    else:
        out.print(track_tables(summary, out.width, verbose))
    if not quiet:
        wrote(paths)
    if not result.success:
        fail(EXIT_COMPUTE, f"tracking {result.status}: {result.message}")
    if max_error is not None:
        after = result.max_eta_after_transient
        if after is None:
            fail(EXIT_CHECK, f"--max-error cannot be checked: {result.after_transient_reason}"
                             " (lower run.transient)")  # fmt: skip
        if after > max_error:
            fail(
                EXIT_CHECK,
                f"max |eta| after the transient ({run.transient:g} s) is"
                f" {after:.3g} > --max-error {max_error:g}",
            )


def compare(
    scenario: ScenarioArg,
    duration: Duration = None,
    gain: Gain = None,
    rate: Rate = None,
    integrator: Integrator = None,
    joint_speed_limit: Annotated[
        float,
        typer.Option("--joint-speed-limit", help="Joint speed limit (rad/s); exceeding stops."),
    ] = 10.0,
    path_tol: Annotated[
        float, typer.Option("--path-tol", help="|eta| above this (once on the path) = path left.")
    ] = 1e-4,
    damping: Annotated[float, typer.Option("--damping", help="DLS maximum damping mu_0.")] = 0.1,
    damping_region: Annotated[
        float,
        typer.Option("--damping-region", help="DLS damps where sigma_min(J_theta) is below this."),
    ] = 0.1,
    ramp: Annotated[
        float, typer.Option("--ramp", help="Seconds of the baselines' quintic start ramp.")
    ] = 1.0,
    fmt: Format = "table",
    quiet: Annotated[bool, quiet_option("Print one line per method.")] = False,
    verbose: Annotated[bool, verbose_option("Also print how each failing method failed.")] = False,
    sets: SetOption = None,
) -> None:
    """Compare SC with resolved-rate and damped-least-squares tracking.

    All three track the same path with the same duration, rate, gain and integrator; the
    baselines follow the time law a user would command (see the table's caption).
    """
    from sccli.api import compare_limits, run_compare
    from sccli.report.trajectory import compare_sheet

    with user_errors():
        check_format(fmt)
        sc_ = _load(scenario, sets, duration=duration, gain=gain, rate=rate, integrator=integrator)
        limits = compare_limits(
            sc_, "--", joint_speed_limit=joint_speed_limit, path_tol=path_tol, damping=damping,
            damping_region=damping_region, ramp=ramp,
        )  # fmt: skip
    with LazyProgress(f"comparing on {sc_.name}", after="assessing the runs") as progress:
        comparison = run_compare(sc_, limits, progress)
    data = comparison.to_dict()
    sheet = compare_sheet(data)
    if fmt == "json":
        echo_raw(to_json(data))
    elif fmt == "csv":
        echo_raw(sheet.csv())
    elif quiet:
        for row in sheet.rows:
            out.print(f"{row[0]}: passed S1 {'yes' if row[4] else 'no'}; failure {row[5]}",
                      markup=False)  # fmt: skip
    else:
        out.print(sheet.render(out.width))
    if verbose and fmt == "table":
        for row in data["methods"]:
            if row["failure"] is not None:
                out.print(f"{row['method']}: {row['failure']['detail']}", markup=False)
    sc_run = comparison.runs[0]
    if not sc_run.success:
        fail(EXIT_COMPUTE, f"SC tracking {sc_run.status}: {sc_run.message}")
