"""``scp track`` and ``scp compare``: simulate SC tracking, and compare with the usual methods."""

from __future__ import annotations

import math
import time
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
#: The files ``scp track`` writes into its folder.
TRACK_FILES = ("trajectory.csv", "summary.json")
Format = Annotated[str, typer.Option("--format", "-f", help="Output format: table or json.")]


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
        Path,
        typer.Option(
            "--out",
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
    plot: PlotOption = False,
    plot_format: PlotFormatOption = "png",
    sets: SetOption = None,
) -> None:
    """Simulate singularity-consistent tracking (paper eq. 19) and write its trajectory.

    Writes trajectory.csv and summary.json under --out (with --plot, also the figures)."""
    from sccli.motion.track import track as run_track
    from sccli.report.figures_track import plot_track
    from sccli.report.trajectory import track_summary, track_tables, write_track

    with user_errors():
        _check_format(fmt)
        plot_format = check_plot_format(plot_format, plot)
        if max_error is not None and not max_error > 0:
            raise SpecError(f"--max-error: expected a positive number, got {max_error:g}")
        sc_, run, (tol, near) = _load(
            scenario, sets, duration=duration, b=b, gain=gain, rate=rate, integrator=integrator
        )
        folder = output_dir(out_dir or default_output_dir(sc_.name), files=TRACK_FILES)
    progress = LazyProgress(f"tracking {sc_.name}")
    try:
        result = run_track(sc_.mechanism, sc_.path, sc_.q0, run, tol, near, progress)
    finally:
        progress.close()
    summary = track_summary(result, sc_, run)
    with writing(folder):
        paths = write_track(folder, result, summary)
        if plot:
            paths += [f.path for f in plot_track(sc_.mechanism, sc_.path, result, folder,
                                                 plot_format).values()]  # fmt: skip
    if fmt == "json":
        echo_raw(to_json(summary))
    else:
        out.print(track_tables(summary))
        out.print(f"wrote {escape(', '.join(map(str, paths)))}")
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
