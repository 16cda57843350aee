"""``scp animate``: the mechanism moving along its path, as a GIF."""

import time
from pathlib import Path
from typing import Annotated

import typer

from sccli.cli.common import (
    EXIT_COMPUTE,
    EXIT_USAGE,
    ScenarioArg,
    SetOption,
    default_folder,
    err,
    fail,
    out_path,
    output_file,
    quiet_option,
    user_errors,
    verbose_option,
)
from sccli.cli.progress import LazyProgress
from sccli.report.style import drawable
from sccli.spec import SpecError, load_scenario

#: Most frames a GIF may have (a 15 fps GIF of this length runs over 11 minutes).
MAX_FRAMES = 10_000


def animate(
    scenario: ScenarioArg,
    out_file: Annotated[
        Path,
        typer.Option(
            "--out",
            "-o",
            metavar="FILE",
            parser=out_path,
            help="The GIF to write [default: ./scp-out/<scenario>/animation.gif].",
        ),
    ] = None,  # fmt: skip
    fps: Annotated[float, typer.Option("--fps", min=1, max=60, help="Frames per second.")] = 15.0,
    duration: Annotated[
        float,
        typer.Option(
            "--duration",
            help="Length of the GIF in seconds [default: the run's: it plays in simulated time].",
        ),
    ] = None,
    frames: Annotated[
        int,
        typer.Option(
            "--frames", min=2, max=MAX_FRAMES, help="Number of frames (overrides --duration)."
        ),
    ] = None,
    quiet: Annotated[bool, quiet_option("Print nothing but errors.")] = False,
    verbose: Annotated[
        bool, verbose_option("Also say how long simulating and drawing took.")
    ] = False,
    sets: SetOption = None,
) -> None:
    """Simulate the scenario's run and animate it as a GIF.

    The singular chain is highlighted while it passes a singularity and the event's
    kind is written on the frame; planar mechanisms are drawn in the plane, spatial
    ones in a 3-D view.
    """
    from sccli.api import run_track
    from sccli.cli.track import check_memory
    from sccli.report.animate import animate as render

    with user_errors():
        if out_file is not None and out_file.suffix.lower() != ".gif":
            raise SpecError(f"--out: {out_file}: expected a .gif file")
        if duration is not None and not 0 < duration * fps <= MAX_FRAMES:
            raise SpecError(
                f"--duration: expected a positive number of seconds giving at most"
                f" {MAX_FRAMES} frames at {fps:g} fps, got {duration:g}"
            )
        sc_ = load_scenario(scenario, sets or [])
        out_file = out_file or default_folder(sc_.name) / "animation.gif"
        output_file(out_file)
        if not drawable(sc_.mechanism):
            raise SpecError(
                f"{sc_.source}: mechanism: animate draws the legs, and a {sc_.mechanism.kind!r}"
                " mechanism has no leg geometry to draw (use scp track --plot for its histories)"
            )
        check_memory(sc_.track_settings, sc_.mechanism.n, "scp animate")
    began = time.perf_counter()
    with LazyProgress(f"simulating {sc_.name}", after="finding the singular points") as bar:
        result = run_track(sc_, bar).result
        if result.status == "failed" or len(result.t) < 2:
            bar.close()
            fail(EXIT_COMPUTE, f"tracking {result.status}: {result.message}")
        if result.status != "completed":
            err.print(f"warning: tracking {result.status}: {result.message}", soft_wrap=True)
        simulated = time.perf_counter()
        bar.stage(f"drawing and encoding {out_file.name}")
        try:
            anim = render(sc_.mechanism, sc_.path, result.t, result.q, out_file,
                          events=[e.to_dict() for e in result.events], fps=fps, frames=frames,
                          duration=duration, progress=bar.steps,
                          near_tol=sc_.tolerances[1])  # fmt: skip
        except OSError as e:
            bar.close()
            fail(EXIT_USAGE, f"--out: cannot write {out_file}: {e.strerror or e}")
    shown = sorted({label for label in anim.labels if label})
    run = float(result.t[-1] - result.t[0])
    pace = (
        "in simulated time"
        if abs(anim.speed - 1.0) < 1e-3
        else f"{run:g} s of motion in {anim.seconds:g} s, {anim.speed:.3g}x"
    )
    if not quiet:
        err.print(
            f"wrote {anim.path} ({anim.frames} frames, {anim.seconds:g} s: plays {pace};"
            f" {anim.size[0]} x {anim.size[1]} px; events shown: {', '.join(shown) or 'none'})",
            soft_wrap=True,
            markup=False,
        )
    if verbose:
        done = time.perf_counter()
        err.print(f"simulating {simulated - began:.2f} s, drawing and encoding"
                  f" {done - simulated:.2f} s")  # fmt: skip
