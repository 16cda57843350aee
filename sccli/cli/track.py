"""``scp track`` and ``scp compare``: simulate SC tracking, and compare with the usual methods."""

from __future__ import annotations

import math
import time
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
    check_plot_format,
    echo_raw,
    err,
    fail,
    out,
    output_dir,
    user_errors,
)
from sccli.motion.integrate import INTEGRATORS
from sccli.report.files import to_json
from sccli.spec import SpecError, load_scenario

Duration = Annotated[float, typer.Option("--duration", help="Seconds (run.duration).")]
Gain = Annotated[
    str, typer.Option("--gain", help="Lambda: a number or one per chain, e.g. [10,20] (run.gain).")
]
Rate = Annotated[float, typer.Option("--rate", help="Control rate in Hz (run.rate).")]
Integrator = Annotated[
    str, typer.Option("--integrator", help=f"One of: {', '.join(INTEGRATORS)} (run.integrator).")
]
Format = Annotated[str, typer.Option("--format", "-f", help="Output format: table or json.")]
Trajectory = Annotated[
    str,
    typer.Option(
        "--trajectory",
        help="Trajectory file format: csv (trajectory.csv) or npz (trajectory.npz, numpy"
        " arrays; smaller and faster for long runs).",
    ),
]
#: Runs whose samples must all be held in memory (``--plot``, ``compare``, ``animate``, the
#: adaptive integrator) are refused above this estimate; plain ``track`` runs stream.
MEMORY_BUDGET = 2 * 1024**3


class LazyProgress:
    """A ``progress(fraction)`` callback that shows a bar only once a run takes over 1 s."""

    def __init__(self, label: str, delay: float = 1.0):
        self.label, self.delay, self.start = label, delay, time.perf_counter()
        self.bar = self.task = None

    def __call__(self, fraction: float) -> None:
        if self.bar is None:
            if time.perf_counter() - self.start < self.delay or not err.is_terminal:
                return
            from rich.progress import Progress

            self.bar = Progress(console=err, transient=True)
            self.bar.start()
            self.task = self.bar.add_task(self.label, total=1.0)
        self.bar.update(self.task, completed=fraction)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def _load(scenario: str, sets: list[str], **run):
    """Scenario and validated run settings, with the run options applied as ``--set``s."""
    sets = list(sets or [])
    if run.get("b") is not None:
        first = load_scenario(scenario, sets)
        key = "run.b.value" if isinstance(first.run.value.get("b"), dict) else "run.b"
        sets.append(f"{key}={run.pop('b')!r}")
    sets += [f"run.{k}={v}" for k, v in run.items() if v is not None]
    sc_ = load_scenario(scenario, sets)
    return sc_, sc_.track_settings, sc_.tolerances


class Tee:
    """A sink that hands each chunk to several sinks."""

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


def _check_format(fmt: str) -> None:
    if fmt not in ("table", "json"):
        raise SpecError(f"--format: expected table or json, got {fmt!r}")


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
        Path, typer.Option("--out", help="Output folder [default: ./scp-out/<scenario>].")
    ] = None,
    max_error: Annotated[
        float,
        typer.Option("--max-error", help="Exit 1 when max |eta| after the transient exceeds X."),
    ] = None,
    fmt: Format = "table",
    trajectory: Trajectory = "csv",
    plot: PlotOption = False,
    plot_format: PlotFormatOption = "png",
    sets: SetOption = None,
) -> None:
    """Simulate singularity-consistent tracking (paper eq. 19) and write its trajectory.

    Writes trajectory.csv (or .npz) and summary.json under --out (with --plot, also the
    figures). The samples are written as the run goes, so a long run needs little memory."""
    from sccli.motion.integrate import STREAMED
    from sccli.motion.samples import Collect
    from sccli.motion.track import TrackResult, branching, track_stream
    from sccli.report.trajectory import TRAJECTORY_FORMATS, track_summary, track_tables, write_track

    with user_errors():
        _check_format(fmt)
        if trajectory not in TRAJECTORY_FORMATS:
            raise SpecError(f"--trajectory: expected csv or npz, got {trajectory!r}")
        plot_format = check_plot_format(plot_format, plot)
        if max_error is not None and not max_error > 0:
            raise SpecError(f"--max-error: expected a positive number, got {max_error:g}")
        sc_, run, (tol, near) = _load(
            scenario, sets, duration=duration, b=b, gain=gain, rate=rate, integrator=integrator
        )
        if plot or run.integrator not in STREAMED or branching(run):
            why = ("--plot" if plot else f"the {run.integrator} integrator"
                   if run.integrator not in STREAMED else "run.branch")  # fmt: skip
            check_memory(run, sc_.mechanism.n, why, copies=2 if plot else 1)  # figures: a copy
        folder = output_dir(out_dir or Path("scp-out") / sc_.name)
    progress = LazyProgress(f"tracking {sc_.name}")
    # the figures and the branch passages' summaries need every sample; other runs stream
    keep = Collect() if plot or branching(run) else None
    try:
        writer = TRAJECTORY_FORMATS[trajectory](folder, sc_.mechanism.n)
        sink = writer if keep is None else Tee(writer, keep)
        try:
            try:
                result = track_stream(sc_.mechanism, sc_.path, sc_.q0, run, sink, tol, near,
                                      progress)  # fmt: skip
            finally:
                progress.close()
            if keep is not None:
                result = TrackResult.join(result, keep.samples())
            summary = track_summary(result, sc_, run)
            paths = write_track(folder, writer, summary)
        except BaseException:
            writer.discard()
            raise
        if plot:
            from sccli.report.figures_track import plot_track

            paths += [f.path for f in plot_track(sc_.mechanism, sc_.path, result, folder,
                                                 plot_format).values()]  # fmt: skip
    except OSError as e:
        fail(EXIT_COMPUTE, f"cannot write to {folder}: {e.strerror or e}")
    if fmt == "json":
        echo_raw(to_json(summary))
    else:
        out.print(track_tables(summary))
        out.print(f"wrote {', '.join(map(str, paths))}")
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
    sets: SetOption = None,
) -> None:
    """Compare SC with resolved-rate and damped-least-squares tracking of the same path."""
    from sccli.motion.baselines import Limits
    from sccli.motion.compare import compare as run_compare
    from sccli.report.trajectory import compare_dict, compare_table

    options = {
        "--joint-speed-limit": joint_speed_limit,
        "--path-tol": path_tol,
        "--damping": damping,
        "--damping-region": damping_region,
    }
    with user_errors():
        _check_format(fmt)
        for name, value in options.items():
            if not 0 < value < math.inf:
                raise SpecError(f"{name}: expected a positive finite number, got {value:g}")
        if not 0 <= ramp < math.inf:
            raise SpecError(f"--ramp: expected a finite number >= 0, got {ramp:g}")
        sc_, run, (tol, near) = _load(
            scenario, sets, duration=duration, gain=gain, rate=rate, integrator=integrator
        )
        check_memory(run, sc_.mechanism.n, "scp compare", copies=3)
        if ramp >= run.duration:
            raise SpecError(
                f"--ramp: the start ramp ({ramp:g} s) must be shorter than the run"
                f" ({run.duration:g} s)"
            )
    limits = Limits(joint_speed_limit, path_tol, damping, damping_region, ramp)
    progress = LazyProgress(f"comparing on {sc_.name}")
    try:
        comparison = run_compare(sc_.mechanism, sc_.path, sc_.q0, run, limits, tol, near, progress)
    finally:
        progress.close()
    data = compare_dict(comparison, sc_)
    if fmt == "json":
        echo_raw(to_json(data))
    else:
        out.print(compare_table(data))
    sc_run = comparison.runs[0]
    if not sc_run.success:
        fail(EXIT_COMPUTE, f"SC tracking {sc_run.status}: {sc_run.message}")
