"""``scp track`` and ``scp compare``: simulate SC tracking, and compare with the usual methods."""

import math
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
    err,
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
from sccli.motion.integrate import INTEGRATORS, steps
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
Format = Annotated[str, format_option()]
Trajectory = Annotated[
    str,
    typer.Option(
        "--trajectory",
        help="Trajectory file format: csv (trajectory.csv) or npz (trajectory.npz, numpy"
        " arrays; smaller and faster for long runs).",
    ),
]
#: Runs whose samples must all be held in memory (``--plot``, ``compare``, ``animate``, the
#: adaptive integrator, ``run.branch``) are refused above this estimate; ``track`` streams.
MEMORY_BUDGET = 2 * 1024**3
#: Samples from which ``track`` notes that ``--trajectory npz`` holds the same arrays in
#: less space (a million five-bar rows are 218 MB of CSV text, 104 MB of npz; the compiled
#: formatter writes the text about as fast as the npz, beside the run).
LONG_CSV = 1_000_000


class Tee:
    """A sink that hands each chunk of samples to several sinks."""

    def __init__(self, *sinks):
        self.sinks = sinks

    def write(self, samples) -> None:
        for sink in self.sinks:
            sink.write(samples)


def check_memory(run, n: int, why: str, copies: int = 1) -> None:
    """Refuse (a usage error) a run whose samples held in memory would exceed
    :data:`MEMORY_BUDGET`; the message gives the estimate and what to do instead."""
    from sccli.motion.track import memory_estimate

    need = copies * memory_estimate(run, n)
    if need > MEMORY_BUDGET:
        raise SpecError(
            f"{why} holds the whole run in memory: {run.duration:g} s at {run.rate:g} Hz would"
            f" need about {need / 1024**3:.1f} GiB (limit {MEMORY_BUDGET / 1024**3:.0f} GiB);"
            " shorten run.duration, lower run.rate, or run `scp track` without --plot and with"
            " the rk4 integrator, which streams its samples"
        )


def _load(scenario: str, sets: list[str], **run):
    """Scenario with the run options applied as ``--set run.<name>=...``."""
    from sccli.api import with_run

    return with_run(scenario, sets or [], **run)


def torque_limits(text: str | None, n: int):
    """``--max-torque``: one positive number or ``n`` of them; None when not given."""
    if text is None:
        return None
    import numpy as np
    import yaml

    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        value = text
    values = value if isinstance(value, list) else [value]
    ok = all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in values)
    if not ok or len(values) not in (1, n) or not all(0 < x < math.inf for x in values):
        raise SpecError(
            f"--max-torque: expected a positive number or {n} of them (one per actuator),"
            f" got {text!r}"
        )
    return np.broadcast_to(np.array(values, dtype=float), (n,))


def check_dynamics(scenario) -> None:
    """Torques need inertial data: the mechanism's ``dynamics`` or the scenario's ``payload``."""
    if scenario.dynamics is None:
        raise SpecError(
            f"{scenario.source}: --dynamics (run.dynamics): mechanism {scenario.mechanism.name!r}"
            " has no 'dynamics' block and the scenario no 'payload' block; give one of them"
        )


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
    trajectory: Trajectory = "csv",
    quiet: Annotated[bool, quiet_option()] = False,
    verbose: Annotated[
        bool, verbose_option("Also print the settings and each singular point's note.")
    ] = False,
    plot: PlotOption = False,
    plot_format: PlotFormatOption = "png",
    sets: SetOption = None,
    dynamics: Annotated[
        bool, typer.Option("--dynamics", help="Also compute the motor torques (run.dynamics).")
    ] = False,
    max_torque: Annotated[
        str,
        typer.Option(
            "--max-torque",
            help="Exit 1 when an actuator's |tau| exceeds X (one number, or one per actuator"
            " like [5,5]); implies --dynamics.",
        ),
    ] = None,
) -> None:
    """Simulate SC tracking (paper eq. 19) and write the trajectory.

    Writes trajectory.csv (or .npz) and summary.json under --out (with --plot, also the
    figures), the samples as the run goes; prints the run's figures and the singular points
    passed (-f csv: those as CSV)."""
    from sccli.api import Tracking, stream_track
    from sccli.motion.integrate import STREAMED
    from sccli.motion.samples import Collect
    from sccli.motion.track import TrackResult, branching
    from sccli.report.trajectory import (
        TRAJECTORY_FORMATS,
        passages_sheet,
        track_line,
        track_tables,
        write_track,
    )

    with user_errors():
        check_format(fmt)
        plot_format = check_plot_format(plot_format, plot)
        if max_error is not None and not max_error > 0:
            raise SpecError(f"--max-error: expected a positive number, got {max_error:g}")
        sc_ = _load(
            scenario, sets, duration=duration, b=b, gain=gain, rate=rate, integrator=integrator
        )
        run = sc_.track_settings
        limits = torque_limits(max_torque, sc_.mechanism.n)
        dynamics = dynamics or run.dynamics or limits is not None
        if dynamics:
            from sccli.report import torques as tor

            check_dynamics(sc_)
        if trajectory not in TRAJECTORY_FORMATS:
            raise SpecError(f"--trajectory: expected csv or npz, got {trajectory!r}")
        whole = {"--plot": plot, "--dynamics": dynamics, "run.branch": branching(run),
                 f"the {run.integrator} integrator": run.integrator not in STREAMED}  # fmt: skip
        if any(whole.values()):
            why = next(k for k, v in whole.items() if v)
            check_memory(run, sc_.mechanism.n, why, copies=2 if plot or dynamics else 1)
        files = (TRAJECTORY_FORMATS[trajectory].name, "summary.json")
        folder = output_dir(out_dir or default_folder(sc_.name), files=files)
    # the figures, the torques and the branch passages' summaries need every sample (the
    # torques are written with them, after the run); other runs stream
    keep = Collect() if plot or dynamics or branching(run) else None
    torques = None
    with LazyProgress(f"tracking {sc_.name}", after="finding the singular points") as progress:
        try:
            extra = tor.torque_columns(sc_.mechanism.n) if dynamics else ()
            rows = steps(run.duration, run.rate)[0] + 1  # the samples, if the run completes
            writer = TRAJECTORY_FORMATS[trajectory](folder, sc_.mechanism.n, extra, rows)
            try:
                sink = keep if dynamics else writer if keep is None else Tee(writer, keep)
                tracking = stream_track(sc_, sink, progress)
                result = tracking.result
                if keep is not None:
                    result = TrackResult.join(result, keep.samples())
                    tracking = Tracking(tracking.scenario, tracking.settings, result)
                summary = tracking.to_dict()
                if dynamics:
                    progress.stage("computing the motor torques")
                    torques, verdicts, summary["dynamics"] = tor.compute(
                        sc_, run, result, sc_.tolerances[0]
                    )
                    writer.write(result, tor.torque_data(torques))
                progress.stage(f"writing {folder / writer.name}")
                paths = write_track(folder, writer, summary)
            except BaseException:
                writer.discard()
                raise
            if plot:
                from sccli.report.figures_track import plot_track

                progress.stage(f"drawing the figures into {folder}")
                paths += [f.path for f in plot_track(sc_.mechanism, sc_.path, result, folder,
                                                     plot_format).values()]  # fmt: skip
                if torques is not None:
                    from sccli.report.figures_torque import plot_torques

                    made = plot_torques(sc_.mechanism, sc_.path, result, torques, verdicts,
                                        folder / f"torques.{plot_format}", plot_format)  # fmt: skip
                    paths.append(made.path)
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
        if torques is not None:
            out.print(tor.torque_table(summary["dynamics"]))
            if summary["dynamics"]["events"]:
                out.print(tor.verdict_table(summary["dynamics"]))
    if not quiet:
        wrote(paths)
        if trajectory == "csv" and summary["samples"] >= LONG_CSV:
            size = paths[0].stat().st_size / 1e6
            err.print(f"note: {summary['samples']:,} samples as CSV text are {size:.3g} MB;"
                      " --trajectory npz holds the same arrays in about half the space and"
                      " loads faster (numpy.load)", soft_wrap=True, markup=False)  # fmt: skip
    if not result.success:
        fail(EXIT_COMPUTE, f"tracking {result.status}: {result.message}")
    if limits is not None and (why := tor.over_limit(summary["dynamics"], limits)):
        fail(EXIT_CHECK, why)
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
        check_memory(sc_.track_settings, sc_.mechanism.n, "scp compare", copies=3)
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
